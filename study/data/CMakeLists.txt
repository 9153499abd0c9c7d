# The data half of study/: protocols, storage, statistics, export. No rendering code.
# Error/Result and strf live in volume/ but carry no rendering code: compile just those two
# files into a small base library so the data half links without OpenImageIO.
add_library(dc_base STATIC ${PROJECT_SOURCE_DIR}/volume/error.cpp
                           ${PROJECT_SOURCE_DIR}/volume/strings.cpp)
target_include_directories(dc_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dc_base PRIVATE depthcue_warnings)
dc_add_module(dc_study_data
  DEPS dc_base SQLite::SQLite3 nlohmann_json::nlohmann_json Boost::boost Threads::Threads)
