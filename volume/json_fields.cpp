#include "volume/json_fields.h"

#include <cmath>

#include "volume/base/format.h"

namespace dc::volume {

const nlohmann::json& jsonField(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  if (!j.is_object()) return kNull;
  auto it = j.find(key);
  return it == j.end() ? kNull : *it;
}

Result<std::vector<double>> jsonNumberArray(const nlohmann::json& v, const std::string& what,
                                            std::size_t n, const std::string& path) {
  if (!v.is_array() || v.size() != n)
    return badInput(path, strf("%s must be an array of %zu numbers", what.c_str(), n));
  std::vector<double> out;
  for (const nlohmann::json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      return badInput(path, strf("%s must hold finite numbers", what.c_str()));
    out.push_back(x.get<double>());
  }
  return out;
}

}  // namespace dc::volume
