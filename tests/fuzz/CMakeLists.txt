# libFuzzer targets for the volume header parsers (configure with the `fuzz` preset: clang).
# The parsers are rebuilt here with fuzzer coverage and ASan/UBSan. The list is explicit (not
# a glob of volume/) so that other volume code, which the fuzzers never reach, need not
# build with clang 14; compat/ supplies the <expected> that clang 14 cannot take from GCC 12.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DEPTHCUE_FUZZ needs clang (use: cmake --preset fuzz)")
endif()

set(fuzz_sources byte_stream error gzip_writer header_fields metaimage_io nifti_io nrrd_io
                 raw_io slice_series strings volume volume_geometry vtkjs_io dicom_io)
list(TRANSFORM fuzz_sources PREPEND ${PROJECT_SOURCE_DIR}/volume/)
list(TRANSFORM fuzz_sources APPEND .cpp)
set(fuzz_flags -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)

add_library(dc_volume_fuzz STATIC ${fuzz_sources})
target_include_directories(dc_volume_fuzz SYSTEM BEFORE PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/compat)
target_include_directories(dc_volume_fuzz PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(dc_volume_fuzz PUBLIC ${fuzz_flags})
target_link_libraries(dc_volume_fuzz PUBLIC glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB
                                            Threads::Threads)

foreach(name nrrd_header nifti_header metaimage_header raw_sidecar vtkjs_index dicom_header
             volume_file)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE dc_volume_fuzz)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
