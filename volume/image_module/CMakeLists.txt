# The image module: OpenImageIO behind dlopen (volume/image_module_abi.h). Built into
# build/modules/, where volume/image.cpp looks for it first.
add_library(dc_image_oiio MODULE oiio_image_module.cpp)
target_link_libraries(dc_image_oiio PRIVATE PkgConfig::OIIO depthcue_warnings)
target_include_directories(dc_image_oiio PRIVATE ${PROJECT_BINARY_DIR}/include/dc_volume)
set_target_properties(dc_image_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY
                                                         ${DEPTHCUE_MODULE_DIR})
