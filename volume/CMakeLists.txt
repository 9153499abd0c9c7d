dc_add_module(dc_volume
  DEPS dc_base glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB Threads::Threads)
target_link_libraries(dc_volume PRIVATE ${CMAKE_DL_LIBS} ${FREETYPE_LIBRARIES})
# FreeType's headers only where they are used: the other sources keep their flags.
set_source_files_properties(image_text.cpp PROPERTIES INCLUDE_DIRECTORIES
  "${FREETYPE_INCLUDE_DIRS}")
# OpenImageIO is loaded with dlopen from the image module (volume/image_module/).
target_compile_definitions(dc_volume PRIVATE DC_MODULE_DIR="${DEPTHCUE_MODULE_DIR}")
add_dependencies(dc_volume dc_image_oiio)
# The packet ray march gives the scalar march's bits: no FMA contraction where the scalar
# code multiplies and adds (its AVX2+FMA target comes from a pragma, never from the flags).
# Alone in a unity build as well: its target pragma must not reach other sources.
set_source_files_properties(ray_packet_avx2.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                                                           SKIP_UNITY_BUILD_INCLUSION ON)
