dc_add_module(dc_volume
  DEPS dc_base glm::glm nlohmann_json::nlohmann_json ZLIB::ZLIB PkgConfig::OIIO Threads::Threads)
