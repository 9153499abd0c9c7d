#include "xray/scanner_geometry.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/base/input_file.h"

namespace dc::xray {
namespace {

// Largest image we accept from a geometry file (a corrupt file must not allocate terabytes).
constexpr double kMaxImageSidePx = 1 << 20;
// Ranges of a geometry file's fields: distances and lengths from 1 mm to 100 m, pixels from
// 1 µm to 10 cm, the centre of rotation within 100 m of the central ray.
constexpr double kMinLengthMm = 1, kMaxLengthMm = 1e5;
constexpr double kMinPitchMm = 1e-3, kMaxPitchMm = 100;

// The number at `key`, when present, in [lo, hi]; the error names the file and the field.
Result<std::optional<double>> number(const nlohmann::json& j, const char* key, double lo, double hi,
                                     const std::string& what) {
  auto it = j.find(key);
  if (it == j.end()) return std::optional<double>{};
  if (!it->is_number()) return badInput(what, strf("\"%s\" must be a number", key));
  double v = it->get<double>();
  if (!std::isfinite(v)) return badInput(what, strf("\"%s\" must be finite", key));
  if (!(v >= lo && v <= hi))
    return badInput(what, strf("\"%s\" must be in [%.15g, %.15g] (it is %g)", key, lo, hi, v));
  return std::optional<double>{v};
}

Result<std::optional<glm::dvec2>> pair(const nlohmann::json& j, const char* key,
                                       const std::string& what) {
  auto it = j.find(key);
  if (it == j.end()) return std::optional<glm::dvec2>{};
  if (!it->is_array() || it->size() != 2 || !(*it)[0].is_number() || !(*it)[1].is_number())
    return badInput(what, strf("\"%s\" must be an array of two numbers", key));
  glm::dvec2 v((*it)[0].get<double>(), (*it)[1].get<double>());
  if (!std::isfinite(v.x) || !std::isfinite(v.y))
    return badInput(what, strf("\"%s\" must be finite", key));
  return std::optional<glm::dvec2>{v};
}

// One axis of the detector: a length, a pitch and a pixel count, any two of which decide
// the third (the seed: width and resolution give the pixel size).
Result<void> resolveAxis(double lengthMm, std::optional<double> pitch, std::optional<double> px,
                         double& pitchOut, int& pxOut, const char* axis, const std::string& what) {
  if (pitch && !(*pitch > 0)) return badInput(what, strf("%s pixel pitch must be positive", axis));
  if (px && !(*px >= 1 && *px <= kMaxImageSidePx && std::floor(*px) == *px))
    return badInput(what, strf("%s resolution must be a whole number in [1, 2^20]", axis));
  if (pitch && px) {
    if (std::abs(*pitch * *px - lengthMm) > *pitch)
      return badInput(what, strf("%s: %g px × %g mm does not match the %g mm detector", axis, *px,
                                 *pitch, lengthMm));
    pitchOut = *pitch;
    pxOut = static_cast<int>(*px);
  } else if (px) {
    pxOut = static_cast<int>(*px);
    pitchOut = lengthMm / *px;
  } else {
    if (pitch) pitchOut = *pitch;
    double n = std::round(lengthMm / pitchOut);
    if (!(n >= 1 && n <= kMaxImageSidePx))
      return badInput(what, strf("%s: %g mm at %g mm pitch gives an image side out of range", axis,
                                 lengthMm, pitchOut));
    pxOut = static_cast<int>(n);
  }
  return {};
}

}  // namespace

ScannerGeometry ScannerGeometry::squareAtCentre() const {
  ScannerGeometry g = *this;
  g.pixelPitchYMm = pixelPitchXMm * centreZOffMm / sourceToDetectorMm;
  g.heightPx = std::max(1, static_cast<int>(std::lround(scanLengthMm / g.pixelPitchYMm)));
  return g;
}

ScannerGeometry ScannerGeometry::binned(int n) const {
  ScannerGeometry g = *this;
  if (n <= 1) return g;
  g.pixelPitchXMm *= n;
  g.pixelPitchYMm *= n;
  g.widthPx = std::max(1, widthPx / n);
  g.heightPx = std::max(1, heightPx / n);
  return g;
}

Result<void> ScannerGeometry::validate(const std::string& what) const {
  if (!(sourceToDetectorMm > 0)) return badInput(what, "source_to_detector_mm must be positive");
  if (!(detectorWidthMm > 0)) return badInput(what, "detector_width_mm must be positive");
  if (!(scanLengthMm > 0)) return badInput(what, "scan_length_mm must be positive");
  if (!(pixelPitchXMm > 0 && pixelPitchYMm > 0))
    return badInput(what, "pixel pitch must be positive");
  if (widthPx < 1 || heightPx < 1) return badInput(what, "image resolution must be positive");
  if (!(centreZOffMm > 0 && centreZOffMm < sourceToDetectorMm))
    return badInput(what,
                    "the centre of rotation must lie between source and detector "
                    "(0 < z_off < source_to_detector_mm)");
  if (!(gantryMinDeg <= gantryMaxDeg && gantryMinDeg >= -180 && gantryMaxDeg <= 180))
    return badInput(what, "gantry_range_deg must be [min, max] within [-180, 180]");
  return {};
}

Result<ScannerGeometry> geometryFromJson(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) return badInput(what, "a scanner geometry must be a JSON object");
  static const std::set<std::string> kKeys{
      "source_to_detector_mm", "detector_width_mm", "scan_length_mm", "pixel_pitch_mm",
      "pixel_pitch_x_mm",      "pixel_pitch_y_mm",  "image_width_px", "image_height_px",
      "centre_of_rotation_mm", "gantry_range_deg",  "comment"};
  for (const auto& [key, value] : j.items()) {
    if (kKeys.contains(key)) continue;
    std::string known;
    for (const auto& k : kKeys) known += (known.empty() ? "" : ", ") + k;
    return badInput(what, strf("unknown key \"%s\" (known: %s)", key.c_str(), known.c_str()));
  }
  ScannerGeometry g = ScannerGeometry::statscan();
  auto sd = number(j, "source_to_detector_mm", kMinLengthMm, kMaxLengthMm, what);
  auto dw = number(j, "detector_width_mm", kMinLengthMm, kMaxLengthMm, what);
  auto sl = number(j, "scan_length_mm", kMinLengthMm, kMaxLengthMm, what);
  auto pp = number(j, "pixel_pitch_mm", kMinPitchMm, kMaxPitchMm, what);
  auto ppx = number(j, "pixel_pitch_x_mm", kMinPitchMm, kMaxPitchMm, what);
  auto ppy = number(j, "pixel_pitch_y_mm", kMinPitchMm, kMaxPitchMm, what);
  auto wpx = number(j, "image_width_px", 1, kMaxImageSidePx, what);
  auto hpx = number(j, "image_height_px", 1, kMaxImageSidePx, what);
  auto cor = pair(j, "centre_of_rotation_mm", what);
  auto gr = pair(j, "gantry_range_deg", what);
  for (const auto* r : {&sd, &dw, &sl, &pp, &ppx, &ppy, &wpx, &hpx})
    if (!*r) return std::unexpected(r->error());
  if (!cor) return std::unexpected(cor.error());
  if (!gr) return std::unexpected(gr.error());
  if (*cor && !(std::abs((*cor)->x) <= kMaxLengthMm))
    return badInput(
        what, strf("\"centre_of_rotation_mm\" x_off must be in [-1e5, 1e5] (it is %g)", (*cor)->x));
  if (*pp && (*ppx || *ppy))
    return badInput(what, "give pixel_pitch_mm or pixel_pitch_x_mm/pixel_pitch_y_mm, not both");
  if (*sd) g.sourceToDetectorMm = **sd;
  if (*dw) g.detectorWidthMm = **dw;
  if (*sl) g.scanLengthMm = **sl;
  if (*cor) std::tie(g.centreXOffMm, g.centreZOffMm) = std::pair((*cor)->x, (*cor)->y);
  if (*gr) std::tie(g.gantryMinDeg, g.gantryMaxDeg) = std::pair((*gr)->x, (*gr)->y);
  if (!(g.detectorWidthMm > 0)) return badInput(what, "detector_width_mm must be positive");
  if (!(g.scanLengthMm > 0)) return badInput(what, "scan_length_mm must be positive");
  std::optional<double> pitchX = *pp ? *pp : *ppx, pitchY = *pp ? *pp : *ppy;
  if (auto r = resolveAxis(g.detectorWidthMm, pitchX, *wpx, g.pixelPitchXMm, g.widthPx,
                           "across the fan", what);
      !r)
    return std::unexpected(r.error());
  if (auto r = resolveAxis(g.scanLengthMm, pitchY, *hpx, g.pixelPitchYMm, g.heightPx,
                           "along the scan", what);
      !r)
    return std::unexpected(r.error());
  if (auto r = g.validate(what); !r) return std::unexpected(r.error());
  return g;
}

Result<ScannerGeometry> loadGeometry(const std::string& path) {
  // Through readTextFile: a device or a FIFO is bad input, never a read that blocks.
  auto text = readTextFile(path, std::uint64_t{16} << 20);
  if (!text) return std::unexpected(text.error());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    // Also numbers past the double range (1e400), which the parser refuses.
    return badInput(path, std::string("not valid JSON: ") + e.what());
  }
  return geometryFromJson(j, path);
}

nlohmann::json toJson(const ScannerGeometry& g) {
  return {{"source_to_detector_mm", g.sourceToDetectorMm},
          {"detector_width_mm", g.detectorWidthMm},
          {"scan_length_mm", g.scanLengthMm},
          {"pixel_pitch_x_mm", g.pixelPitchXMm},
          {"pixel_pitch_y_mm", g.pixelPitchYMm},
          {"image_width_px", g.widthPx},
          {"image_height_px", g.heightPx},
          {"centre_of_rotation_mm", {g.centreXOffMm, g.centreZOffMm}},
          {"gantry_range_deg", {g.gantryMinDeg, g.gantryMaxDeg}}};
}

}  // namespace dc::xray
