# The data half of study/: protocols, storage, statistics, export. No rendering code: it
# links only dc_base (Error/Result, strf) besides std, Boost.Math, SQLite and nlohmann-json.
dc_add_module(dc_study_data
  DEPS dc_base SQLite::SQLite3 nlohmann_json::nlohmann_json Boost::boost Threads::Threads)
