# The data half of study/: protocols, storage, statistics, export. No rendering code.
# dc_volume only for dc::Error and dc::strf (volume/error.h, volume/strings.h).
dc_add_module(dc_study_data DEPS dc_volume SQLite::SQLite3 nlohmann_json::nlohmann_json Boost::boost)
