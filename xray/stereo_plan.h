// Stereo-pair planning (seed 004 §5.3.2, "Capturing stereo pairs"): from the first scan
// angle, the object's bounding region and a parallax budget, find the second scan angle.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "xray/scanner_geometry.h"

namespace dc::xray {

// An axis-aligned box in the scanner frame (mm) that holds the object.
struct BoundingRegion {
  glm::dvec3 loMm;
  glm::dvec3 hiMm;
};

// The largest parallax the pair may show, in radiograph pixels or as a visual angle on a
// display (DESIGN: β = 1.5° by default; distance and pixel size from a display profile).
struct ParallaxBudget {
  enum class Kind { kImagePx, kDegrees };
  Kind kind = Kind::kDegrees;
  double value = 1.5;
  double viewingDistanceMm = 700.0;  // eye to screen
  double screenPixelMm = 0.28;       // physical size of one screen pixel
  double screenPxPerImagePx = 1.0;   // display zoom of the radiograph
  // The budget as a parallax in radiograph pixels: 2·d·tan(β/2) on screen, over the zoom.
  [[nodiscard]] double imagePx() const;
  // β degrees on a display, the radiograph shown one image pixel per screen pixel.
  [[nodiscard]] static ParallaxBudget onScreen(double degrees, double viewingDistanceMm,
                                               double screenPixelMm);
};

struct StereoPlan {
  bool met = false;  // a second angle within the gantry's range meets the budget
  double firstThetaDeg = 0;
  double secondThetaDeg = 0;  // when !met: the reachable angle with the most parallax
  double stereoAngleDeg = 0;  // second − first
  double maxParallaxPx = 0;   // the largest |u₂ − u₁| over the region at secondThetaDeg
  double targetPx = 0;
  std::string message;  // why not, when !met

  // "0.000° / 18.732°, largest parallax 56.8 of 56.8 px" (and why not, when !met).
  [[nodiscard]] std::string summary() const;
};

// max over the region of |u(θ₂) − u(θ₁)|: parallax depends on x and z only (r_y is
// parallel), so a grid over the region's x–z rectangle is searched.
[[nodiscard]] Result<double> maxParallaxPx(const ScannerGeometry& g, double firstThetaDeg,
                                           double secondThetaDeg, const BoundingRegion& region);

// Brackets the smallest rotation (direction +1, −1, or 0 for whichever side reaches it
// first, trying + before −) at which the largest parallax reaches the budget, then refines
// it with TOMS 748. Bad input: a region reaching the source, a first angle outside the
// gantry's range, a budget that is not positive.
[[nodiscard]] Result<StereoPlan> planStereoPair(const ScannerGeometry& g, double firstThetaDeg,
                                                const BoundingRegion& region,
                                                const ParallaxBudget& budget, int direction = 0);

}  // namespace dc::xray
