// Reading fields of JSON headers (raw sidecars, vtk.js indexes) without nlohmann's undefined
// behaviour on a missing key of a const object, and arrays of finite numbers with one error
// wording for every reader.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "volume/base/result.h"

namespace dc::volume {

// j[key], or a null value when j is not an object or has no such key.
[[nodiscard]] const nlohmann::json& jsonField(const nlohmann::json& j, const char* key);

// v as exactly n finite numbers; `what` names it in the error (e.g. "\"spacing\"").
[[nodiscard]] Result<std::vector<double>> jsonNumberArray(const nlohmann::json& v,
                                                          const std::string& what, std::size_t n,
                                                          const std::string& path);

}  // namespace dc::volume
