// The LODOX-style slot scanner: a fan beam across the table, a linear scan along it, and a
// C-arm that rotates about a centre of rotation (seed 004 §5.3.2).
#pragma once

#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include "volume/base/result.h"

namespace dc::xray {

// Scanner frame (DESIGN "LODOX projection"): origin at the X-ray source at the centre of the
// scan, z from the source towards the detector, x across the fan, y along the scan. Lengths
// are millimetres here; projection works in detector pixels (see pixelFromMm).
struct ScannerGeometry {
  double sourceToDetectorMm = 1300.0;  // L_s
  double detectorWidthMm = 680.0;      // across the fan (x)
  double scanLengthMm = 1800.0;        // along the scan (y)
  double pixelPitchXMm = 0.06;         // detector pitch across the fan
  double pixelPitchYMm = 0.06;         // scan step along the table
  int widthPx = 11333;                 // image columns (u, across the fan)
  int heightPx = 30000;                // image rows (v, along the scan)
  double centreXOffMm = 0.0;           // centre of rotation C = (x_off, 0, z_off)
  double centreZOffMm = 800.0;
  double gantryMinDeg = 0.0;  // the C-arm's range of gantry angles
  double gantryMaxDeg = 90.0;

  // Statscan-like defaults: 680 mm fan across the table, 1800 mm scan, 60 µm pixels,
  // rotation 0–90°. Illustrative values, not a vendor specification.
  [[nodiscard]] static ScannerGeometry statscan() { return {}; }

  // Scanner-frame millimetres to pixel units: x and z in across-fan pixels (so that the
  // rotation about y keeps its angles), y in scan steps.
  [[nodiscard]] glm::dvec3 pixelFromMm(const glm::dvec3& mm) const {
    return {mm.x / pixelPitchXMm, mm.y / pixelPitchYMm, mm.z / pixelPitchXMm};
  }
  [[nodiscard]] glm::dvec3 mmFromPixel(const glm::dvec3& px) const {
    return {px.x * pixelPitchXMm, px.y * pixelPitchYMm, px.z * pixelPitchXMm};
  }
  [[nodiscard]] double sourceToDetectorPx() const { return sourceToDetectorMm / pixelPitchXMm; }
  [[nodiscard]] glm::dvec3 centreOfRotationMm() const { return {centreXOffMm, 0.0, centreZOffMm}; }
  // Image position (u, v) of the central ray at the centre of the scan; pixel i spans [i, i+1).
  [[nodiscard]] glm::dvec2 principalPointPx() const { return {0.5 * widthPx, 0.5 * heightPx}; }

  // The same scanner sampled along the scan at the across-fan pitch demagnified to the centre
  // of rotation (pitch_y = pitch_x·z_off/L_s; rows over the same scan length): a pixel is then
  // square in the object plane through C, so a sphere there comes out round, not stretched
  // L_s/z_off across the fan. The fan beam (L_s, C, pitch_x) and eq. 24–25 are unchanged.
  [[nodiscard]] ScannerGeometry squareAtCentre() const;
  // The same scanner with n×n detector pixels binned into one (a coarser, smaller image).
  [[nodiscard]] ScannerGeometry binned(int n) const;
  // Checks ranges and consistency; `what` names the source (a file) in the error.
  [[nodiscard]] Result<void> validate(const std::string& what) const;
};

// JSON keys (all optional, defaults from statscan()): source_to_detector_mm,
// detector_width_mm, scan_length_mm, pixel_pitch_mm (square pixels) or pixel_pitch_x_mm and
// pixel_pitch_y_mm, image_width_px, image_height_px, centre_of_rotation_mm [x_off, z_off],
// gantry_range_deg [min, max]. Ranges: distances and lengths in [1, 1e5] mm, pitches in
// [1e-3, 100] mm, resolutions whole numbers in [1, 2^20], |x_off| ≤ 1e5 mm, 0 < z_off <
// source_to_detector_mm, gantry angles within [-180, 180]. Given a pitch, the resolution follows
// from the detector width and scan length; given a resolution, the pitch follows; given both, they
// must agree. Unknown keys, wrong types and out-of-range values are bad input naming `what`.
[[nodiscard]] Result<ScannerGeometry> geometryFromJson(const nlohmann::json& j,
                                                       const std::string& what);
[[nodiscard]] Result<ScannerGeometry> loadGeometry(const std::string& path);
[[nodiscard]] nlohmann::json toJson(const ScannerGeometry& g);

}  // namespace dc::xray
