// The protocol keys of the techniques with a second co-registered volume: seed 000's "dual"
// and seed 003's "visibility" in a volume system's "technique", and the data set's "second".
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "study/data/protocol.h"
#include "study/data/protocol_checker.h"

namespace dc::study {

// The technique object's keys that only dual or visibility use.
inline constexpr const char* kTwoVolumeTechniqueKeys[] = {
    "focus",      "window",   "roi_radii",     "visibility",
    "iterations", "exponent", "discard_below", "bins"};

// Reads "focus" (dual) and the visibility keys of technique object t at pointer tp; keys that
// s.name does not use are reported.
void readTwoVolumeTechnique(JsonChecker& c, const nlohmann::json& t, const std::string& tp,
                            TechniqueSetting& s);

// Reads a data set's "second" (resolved against baseDir; the file must exist).
void readSecondVolume(JsonChecker& c, const nlohmann::json& d, const std::string& dp,
                      const std::string& baseDir, DatasetSpec& out);

// A volume system whose technique needs the data set's second volume where it has none.
void checkSecondVolume(JsonChecker& c, const SystemSpec& system, const DatasetSpec& dataset,
                       const std::string& systemPointer);

// dual's and visibility's parameters as stored with each trial (trials.technique_params).
[[nodiscard]] nlohmann::json twoVolumeParams(const TechniqueSetting& s);

}  // namespace dc::study
