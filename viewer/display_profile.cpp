#include "viewer/display_profile.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "volume/base/input_file.h"

namespace dc::viewer {
namespace {

using nlohmann::json;

// Screen sizes and viewing distances from 1 mm to 100 m, as in a protocol's display block.
constexpr double kMinMm = 1, kMaxMm = 1e5;

bool positiveFinite(const json& x) {
  return x.is_number() && std::isfinite(x.get<double>()) && x.get<double>() > 0;
}

bool inRange(const json& x, double lo, double hi) {
  return x.is_number() && x.get<double>() >= lo && x.get<double>() <= hi;
}

Result<std::array<double, 2>> pair(const json& j, const char* key, std::string_view file) {
  if (!j.contains(key)) return badInput(file, std::string("missing \"") + key + "\"");
  const json& v = j[key];
  if (!v.is_array() || v.size() != 2 || !positiveFinite(v[0]) || !positiveFinite(v[1])) {
    return badInput(file, std::string("\"") + key + "\" must be [width, height], both > 0");
  }
  return std::array<double, 2>{v[0].get<double>(), v[1].get<double>()};
}

Result<void> checkKeys(const json& j, std::string_view file) {
  static const std::vector<std::string> kKeys = {
      "name",       "screen_mm", "resolution_px", "viewing_distance_mm", "interpupillary_mm",
      "output_mode"};
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (std::find(kKeys.begin(), kKeys.end(), it.key()) == kKeys.end()) {
      return badInput(file, "unknown key \"" + it.key() +
                                "\" (expected name, screen_mm, resolution_px, "
                                "viewing_distance_mm, interpupillary_mm, output_mode)");
    }
  }
  return {};
}

Result<void> readOptional(const json& j, std::string_view file, DisplayProfile& p) {
  if (j.contains("name")) {
    if (!j["name"].is_string()) return badInput(file, "\"name\" must be a string");
    p.name = j["name"].get<std::string>();
  }
  if (j.contains("interpupillary_mm")) {
    const json& v = j["interpupillary_mm"];
    if (!positiveFinite(v) || v.get<double>() > 100) {
      return badInput(file, "\"interpupillary_mm\" must be a number in (0, 100]");
    }
    p.interpupillaryMm = v.get<double>();
  }
  if (j.contains("output_mode")) {
    const json& v = j["output_mode"];
    auto mode = v.is_string() ? parseOutputMode(v.get<std::string>()) : std::nullopt;
    if (!mode) return badInput(file, "\"output_mode\" must be one of " + outputModeList());
    p.defaultMode = *mode;
  }
  return {};
}

}  // namespace

EyeViewport eyeViewport(const DisplayProfile& p, OutputMode mode, int eyeWidthPx, int eyeHeightPx) {
  EyeViewport v;
  v.widthPx = p.widthPx;
  v.heightPx = p.heightPx;
  if (mode == OutputMode::kSideBySideFull) v.widthPx = std::max(1, p.widthPx / 2);
  if (mode == OutputMode::kTopBottom) v.heightPx = std::max(1, p.heightPx / 2);
  if (eyeWidthPx > 0) v.widthPx = eyeWidthPx;
  if (eyeHeightPx > 0) v.heightPx = eyeHeightPx;
  v.widthMm = v.widthPx * p.mmPerPixelX();
  v.heightMm = v.heightPx * p.mmPerPixelY();
  return v;
}

Result<DisplayProfile> displayProfileFromJson(std::string_view text, std::string_view file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // Also numbers past the double range (1e400), which the parser refuses.
    return badInput(file, std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) return badInput(file, "a display profile must be a JSON object");
  if (auto ok = checkKeys(j, file); !ok) return std::unexpected(ok.error());
  DisplayProfile p;
  p.name = file.empty() ? "custom" : std::string(file);
  auto mm = pair(j, "screen_mm", file);
  if (!mm) return std::unexpected(mm.error());
  for (double v : *mm) {
    if (!(v >= kMinMm && v <= kMaxMm))
      return badInput(file, "\"screen_mm\" must be millimetres in [1, 1e5]");
  }
  auto px = pair(j, "resolution_px", file);
  if (!px) return std::unexpected(px.error());
  for (double v : *px) {
    if (v != std::floor(v) || v > 65536) {
      return badInput(file, "\"resolution_px\" must be whole numbers up to 65536");
    }
  }
  if (!j.contains("viewing_distance_mm") || !inRange(j["viewing_distance_mm"], kMinMm, kMaxMm)) {
    return badInput(file, "\"viewing_distance_mm\" must be a number in [1, 1e5]");
  }
  p.screenWidthMm = (*mm)[0];
  p.screenHeightMm = (*mm)[1];
  p.widthPx = static_cast<int>((*px)[0]);
  p.heightPx = static_cast<int>((*px)[1]);
  p.viewingDistanceMm = j["viewing_distance_mm"].get<double>();
  if (auto ok = readOptional(j, file, p); !ok) return std::unexpected(ok.error());
  return p;
}

Result<DisplayProfile> loadDisplayProfile(const std::string& path) {
  // Through readTextFile: a device or a FIFO is bad input, never a read that blocks.
  auto text = readTextFile(path, std::uint64_t{16} << 20);
  if (!text) return std::unexpected(text.error());
  return displayProfileFromJson(*text, path);
}

std::string toJson(const DisplayProfile& p) {
  json j;
  j["name"] = p.name;
  j["screen_mm"] = {p.screenWidthMm, p.screenHeightMm};
  j["resolution_px"] = {p.widthPx, p.heightPx};
  j["viewing_distance_mm"] = p.viewingDistanceMm;
  j["interpupillary_mm"] = p.interpupillaryMm;
  j["output_mode"] = std::string(toString(p.defaultMode));
  return j.dump(2);
}

std::vector<std::string> builtinDisplayProfileNames() {
  return {"desktop", "3dtv", "stereoscope"};
}

Result<DisplayProfile> builtinDisplayProfile(std::string_view name) {
  // A 24-inch 16:9 monitor at arm's length, red-cyan glasses.
  if (name == "desktop") {
    return DisplayProfile{"desktop", 531.0, 299.0, 1920,
                          1080,      600.0, 63.0,  OutputMode::kAnaglyphDubois};
  }
  // A 55-inch 3D TV from the sofa; its half side-by-side input is stretched back per eye.
  if (name == "3dtv") {
    return DisplayProfile{"3dtv", 1210.0, 680.0, 1920,
                          1080,   2500.0, 63.0,  OutputMode::kSideBySideHalf};
  }
  // A Wheatstone-style mirror stereoscope: each eye sees one half of a 24-inch monitor at the
  // optical path length of the mirrors.
  if (name == "stereoscope") {
    return DisplayProfile{"stereoscope", 531.0, 299.0, 1920,
                          1080,          500.0, 63.0,  OutputMode::kSideBySideFull};
  }
  std::string names;
  for (const auto& n : builtinDisplayProfileNames()) names += (names.empty() ? "" : ", ") + n;
  return badInput(
      name, "no such built-in display profile (built-ins: " + names + "; or give a JSON file)");
}

Result<DisplayProfile> resolveDisplayProfile(const std::string& nameOrPath) {
  for (const auto& n : builtinDisplayProfileNames()) {
    if (n == nameOrPath) return builtinDisplayProfile(n);
  }
  if (nameOrPath.find('.') == std::string::npos && nameOrPath.find('/') == std::string::npos) {
    return builtinDisplayProfile(nameOrPath);
  }
  return loadDisplayProfile(nameOrPath);
}

}  // namespace dc::viewer
