cmake_minimum_required(VERSION 3.25)
project(DepthCue VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DEPTHCUE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DEPTHCUE_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(DEPTHCUE_BUILD_TESTS "Build the test binaries" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(DepthCue)

# Where the shared reference data lives (CI has it beside the checkout).
set(DEPTHCUE_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Shared data folder")

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(glm REQUIRED)
find_package(Boost 1.74 REQUIRED)
# pkg-config rather than OpenImageIO's CMake config, which drags in Imath's Python targets.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(GLFW REQUIRED IMPORTED_TARGET glfw3)

if(DEPTHCUE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(volume)
add_subdirectory(volume/gl)
add_subdirectory(xray)
add_subdirectory(viewer)
add_subdirectory(study/data)
add_subdirectory(study/run)
if(DEPTHCUE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
