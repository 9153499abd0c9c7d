# The data half of study/: protocols, storage, statistics, export. No rendering code.
dc_add_module(dc_study_data DEPS SQLite::SQLite3 nlohmann_json::nlohmann_json Boost::boost)
