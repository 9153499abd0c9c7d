# Running studies (needs the viewer) and the depthcue executable with its subcommands.
dc_add_module(dc_study_run DEPS dc_viewer dc_study_data CLI11::CLI11)

# depthcue bench: one file per benchmark in bench/, in the same library (registerBenches).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
list(FILTER bench_sources EXCLUDE REGEX "_test\\.cpp$")
target_sources(dc_study_run PRIVATE ${bench_sources})
# The benches find ../shared/data beside the source tree wherever they are run from.
set_source_files_properties(bench/bench.cpp PROPERTIES
  COMPILE_DEFINITIONS DEPTHCUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
file(GLOB bench_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_test.cpp)
if(TARGET dc_study_run_tests)
  target_sources(dc_study_run_tests PRIVATE ${bench_tests})
endif()

# The protocols the executable carries (depthcue demo), from the shipped files.
set(protocol_files ${PROJECT_SOURCE_DIR}/protocols/replication.json
                   ${PROJECT_SOURCE_DIR}/protocols/demo.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${protocol_files})
file(READ ${PROJECT_SOURCE_DIR}/protocols/replication.json DC_REPLICATION_JSON)
file(READ ${PROJECT_SOURCE_DIR}/protocols/demo.json DC_DEMO_JSON)
configure_file(builtin_protocol.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_protocol.cpp @ONLY)
target_sources(dc_study_run PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_protocol.cpp)

add_executable(depthcue depthcue_main.cpp)
target_link_libraries(depthcue PRIVATE dc_study_run depthcue_warnings)
set_target_properties(depthcue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
