# Shared build settings and the one helper every module uses.

add_library(depthcue_warnings INTERFACE)
target_compile_options(depthcue_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(DEPTHCUE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# dc_add_module(NAME DEPS... [EXCLUDE files...]) builds library NAME from the *.cpp files of the
# current folder (not *_test.cpp, *_fuzz.cpp or *_main.cpp) and, when tests are on,
# a test binary NAME_tests from its *_test.cpp files. Globbing keeps the file lists
# from being hand-kept; CONFIGURE_DEPENDS picks up new files on the next build.
function(dc_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;TEST_DEPS;EXCLUDE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  file(GLOB tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  list(FILTER sources EXCLUDE REGEX "(_test|_fuzz|_main)\\.cpp$")
  foreach(excluded ${ARG_EXCLUDE})
    list(REMOVE_ITEM sources ${CMAKE_CURRENT_SOURCE_DIR}/${excluded})
  endforeach()
  if(sources)
    add_library(${name} STATIC ${sources})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE depthcue_warnings)
    # Headers are included by their path from the repository root: "volume/volume.h".
    target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  else()
    # A module whose code is still to come: keep the target so the graph stays whole.
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
    target_include_directories(${name} INTERFACE ${PROJECT_SOURCE_DIR})
  endif()
  if(DEPTHCUE_BUILD_TESTS AND tests)
    add_executable(${name}_tests ${tests})
    target_link_libraries(${name}_tests PRIVATE ${name} ${ARG_TEST_DEPS} GTest::gtest_main
                                                depthcue_warnings)
    target_compile_definitions(${name}_tests
                               PRIVATE DEPTHCUE_SHARED_DIR="${DEPTHCUE_SHARED_DIR}"
                                       DEPTHCUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
    set_property(GLOBAL APPEND PROPERTY DEPTHCUE_UNIT_TEST_TARGETS ${name}_tests)
  endif()
endfunction()
