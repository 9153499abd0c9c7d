# Error/Result and strf carry no rendering or image code: a small base library that the data
# half of study/ can link without pulling in OpenImageIO.
add_library(dc_base STATIC error.cpp strings.cpp)
target_include_directories(dc_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(dc_base PRIVATE depthcue_warnings)

dc_add_module(dc_volume
  DEPS dc_base glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB PkgConfig::OIIO Threads::Threads
  EXCLUDE error.cpp strings.cpp)
