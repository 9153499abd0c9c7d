# The GL texture-stack renderer, its offscreen OSMesa context and the GL loader.
#
# The loader is generated at build time by glad2 (Debian's python3-glad) into the build folder;
# it is never committed. Functions are resolved through the current context's own
# GetProcAddress (OSMesa here, GLFW in the viewer), so nothing links libGL: with -lGL before
# -lOSMesa, OSMesa's glGetString returns null.
find_program(DC_GLAD_PYTHON NAMES python3 HINTS /usr/bin NO_DEFAULT_PATH)
if(NOT DC_GLAD_PYTHON)
  find_program(DC_GLAD_PYTHON NAMES python3 REQUIRED)
endif()
execute_process(COMMAND ${DC_GLAD_PYTHON} -c "import glad" RESULT_VARIABLE dc_glad_missing
                OUTPUT_QUIET ERROR_QUIET)
if(dc_glad_missing)
  message(FATAL_ERROR "${DC_GLAD_PYTHON} cannot import glad: install Debian's python3-glad")
endif()

set(dc_glad_dir ${CMAKE_CURRENT_BINARY_DIR}/glad)
set(dc_glad_outputs ${dc_glad_dir}/include/glad/gl.h ${dc_glad_dir}/include/KHR/khrplatform.h
                    ${dc_glad_dir}/src/gl.c)
add_custom_command(
  OUTPUT ${dc_glad_outputs}
  COMMAND ${DC_GLAD_PYTHON} -m glad --api gl:core=4.5 --extensions GL_KHR_debug
          --out-path ${dc_glad_dir} --quiet --reproducible c
  COMMENT "Generating the glad2 GL 4.5 core loader"
  VERBATIM)
set_source_files_properties(${dc_glad_dir}/src/gl.c PROPERTIES COMPILE_OPTIONS "-w")

# OSMesa is loaded with dlopen on the first offscreen context: only its header is used here.
dc_add_module(dc_volume_gl DEPS dc_volume)
target_include_directories(dc_volume_gl PRIVATE ${OSMESA_INCLUDE_DIRS})
target_sources(dc_volume_gl PRIVATE ${dc_glad_outputs})
target_include_directories(dc_volume_gl PUBLIC ${dc_glad_dir}/include)
