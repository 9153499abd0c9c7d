# Integration and end-to-end tests: the depthcue executable driven as a user would.
file(GLOB integration_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(integration_tests)
  add_executable(integration_tests ${integration_tests} run_command.cpp json_schema.cpp)
  target_link_libraries(integration_tests PRIVATE dc_study_run GTest::gtest_main depthcue_warnings)
  target_compile_definitions(integration_tests PRIVATE
    DEPTHCUE_SHARED_DIR="${DEPTHCUE_SHARED_DIR}"
    DEPTHCUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEPTHCUE_EXE="$<TARGET_FILE:depthcue>")
  # tests/ may include anything: what dc_study_run links, plus its own "tests/..." headers.
  dc_module_include_root(integration_tests tests_include_root)
  target_include_directories(integration_tests PRIVATE ${tests_include_root})
  add_dependencies(integration_tests depthcue)
  # Its files share helper names (kExe, tmp, kVolumes...): one object per file.
  set_target_properties(integration_tests PROPERTIES UNITY_BUILD OFF)
  gtest_discover_tests(integration_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()

# The layering check of CI (.ci/check-layers) tried on small trees of its own.
add_test(NAME check_layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.sh)
set_tests_properties(check_layers PROPERTIES LABELS lint)
