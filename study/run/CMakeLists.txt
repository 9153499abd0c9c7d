# Running studies (needs the viewer) and the depthcue executable with its subcommands.
dc_add_module(dc_study_run DEPS dc_viewer dc_study_data CLI11::CLI11)
add_executable(depthcue depthcue_main.cpp)
target_link_libraries(depthcue PRIVATE dc_study_run depthcue_warnings)
set_target_properties(depthcue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
