# Shared build settings and the one helper every module uses.

add_library(depthcue_warnings INTERFACE)
target_compile_options(depthcue_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC takes a source that a unity batch includes for a header, where a class with a member of a
# file-local type is worth a warning; in a source file it is not (the one-file build agrees).
target_compile_options(
  depthcue_warnings
  INTERFACE $<$<AND:$<COMPILE_LANGUAGE:CXX>,$<BOOL:$<TARGET_PROPERTY:UNITY_BUILD>>>:-Wno-subobject-linkage>)

# Unity builds (CMAKE_UNITY_BUILD, on in the release and asan presets; -DCMAKE_UNITY_BUILD=OFF
# for one object per source) parse the heavy headers once per batch instead of once per file.
# A source with flags or properties of its own stays alone (SKIP_UNITY_BUILD_INCLUSION).
set(DEPTHCUE_UNITY_BATCH_SIZE 8 CACHE STRING "Sources per unity translation unit")
set(CMAKE_UNITY_BUILD_BATCH_SIZE ${DEPTHCUE_UNITY_BATCH_SIZE})

if(DEPTHCUE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# dc_module_include_root(NAME OUT_VAR) makes the include root of the current folder's target:
# build/include/NAME/<folder>/ holds a link to every header (*.h, *.hpp, *.inl) and subfolder
# of the source folder but the subfolders that are targets of their own (volume/ leaves out
# volume/base/ and volume/gl/). A target thus reaches, by path from the repository root
# ("volume/volume.h"), only its own headers and those of what it links. Stale links go on
# every configure; the glob makes a new file or folder re-run the configure step.
function(dc_module_include_root name out_var)
  file(RELATIVE_PATH folder ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  set(root ${PROJECT_BINARY_DIR}/include/${name})
  file(REMOVE_RECURSE ${root})
  file(MAKE_DIRECTORY ${root}/${folder})
  file(GLOB entries LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
  foreach(entry ${entries})
    if(IS_DIRECTORY ${entry})
      if(EXISTS ${entry}/CMakeLists.txt)
        continue()
      endif()
    elseif(NOT entry MATCHES "\\.(h|hpp|inl)$")
      continue()
    endif()
    get_filename_component(entry_name ${entry} NAME)
    file(CREATE_LINK ${entry} ${root}/${folder}/${entry_name} SYMBOLIC)
  endforeach()
  set(${out_var} ${root} PARENT_SCOPE)
endfunction()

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
  dc_module_include_root(${name} include_root)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE depthcue_warnings)
    # Headers are included by their path from the repository root: "volume/volume.h".
    target_include_directories(${name} PUBLIC ${include_root})
  else()
    # A module whose code is still to come: keep the target so the graph stays whole.
    add_library(${name} INTERFACE)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
    target_include_directories(${name} INTERFACE ${include_root})
  endif()
  if(DEPTHCUE_BUILD_TESTS AND tests)
    add_executable(${name}_tests ${tests})
    target_link_libraries(${name}_tests PRIVATE ${name} ${ARG_TEST_DEPS} GTest::gtest_main
                                                depthcue_warnings)
    target_compile_definitions(${name}_tests
                               PRIVATE DEPTHCUE_SHARED_DIR="${DEPTHCUE_SHARED_DIR}"
                                       DEPTHCUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    if(DEPTHCUE_SANITIZE)
      # A sanitized test binary takes up to seconds to start, so rather than one process per
      # test, GoogleTest's own sharding runs it as a few processes, one per three test files
      # (ctest -j2 stays balanced). A failing test is named in its shard's output.
      list(LENGTH tests test_files)
      math(EXPR shards "(${test_files} + 2) / 3")
      math(EXPR last "${shards} - 1")
      foreach(shard RANGE ${last})
        add_test(NAME ${name}_tests.shard${shard}of${shards} COMMAND ${name}_tests)
        set_tests_properties(
          ${name}_tests.shard${shard}of${shards}
          PROPERTIES LABELS unit ENVIRONMENT "GTEST_TOTAL_SHARDS=${shards};GTEST_SHARD_INDEX=${shard}")
      endforeach()
    else()
      gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
    endif()
    set_property(GLOBAL APPEND PROPERTY DEPTHCUE_UNIT_TEST_TARGETS ${name}_tests)
  endif()
endfunction()
