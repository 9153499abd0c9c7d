// The LODOX projection (seed 004 eq. 24–25, DESIGN "LODOX projection"): project a point at a
// gantry angle, back-project a pixel to its ray, triangulate a point from several views.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "xray/scanner_geometry.h"

namespace dc::xray {

// Where a point lands at one gantry angle. r is relative to the central ray at the centre of
// the scan (eq. 24–25), pixel is the image position (u right, v down; pixel i spans [i, i+1)).
struct Projection {
  glm::dvec2 rPx;      // (r_x, r_y) in detector pixels
  glm::dvec2 pixel;    // (u, v) = principal point + r
  double depthPx = 0;  // P'_z: distance from the source along z in the rotated frame
  bool inImage = false;
};

// A point in the scanner frame (mm) at gantry angle thetaDeg. Points at or behind the source
// (P'_z ≤ 0, or so close that r_x would overflow) are bad input.
[[nodiscard]] Result<Projection> projectPoint(const ScannerGeometry& g, double thetaDeg,
                                              const glm::dvec3& pointMm);

// P' = T(C)·R_y(−θ)·T(−C)·P in the scanner frame's pixel units (DESIGN; seed 004 eq. 24).
[[nodiscard]] glm::dvec3 rotatedFromScannerPx(const ScannerGeometry& g, double thetaDeg,
                                              const glm::dvec3& pointPx);
[[nodiscard]] glm::dvec3 scannerFromRotatedPx(const ScannerGeometry& g, double thetaDeg,
                                              const glm::dvec3& rotatedPx);

// The X-ray through an image position: from the source (at that scan line) towards the
// detector, in scanner millimetres; direction has unit length.
struct FanRay {
  glm::dvec3 originMm;
  glm::dvec3 directionMm;
};
[[nodiscard]] FanRay backProject(const ScannerGeometry& g, double thetaDeg,
                                 const glm::dvec2& pixel);

// One image position of a feature, seen at one gantry angle.
struct View {
  double thetaDeg = 0;
  glm::dvec2 pixel;  // (u, v)
};

struct Triangulation {
  glm::dvec3 pointMm;
  glm::dvec3 pointPx;
  double residualPx = 0;       // RMS of the fan-ray distances (x–z) and the r_y spread
  double residualXzPx = 0;     // RMS distance from the point to each fan ray in the x–z plane
  double residualYPx = 0;      // RMS deviation of r_y from its mean
  double conditionNumber = 0;  // of the x–z system with unit-normal rows; error ≈ cond · noise
};

// Condition numbers above this are refused as a (nearly) singular stereo pair.
inline constexpr double kMaxTriangulationCondition = 1e8;

// Least squares over two or more views: each view's fan ray is a line in the x–z plane,
// y comes from r_y (parallel along the scan). Refuses fewer than two views, views that all
// share one gantry angle (their rays meet only at the source), a singular system, and a
// solution at or behind the source of any view.
[[nodiscard]] Result<Triangulation> triangulate(const ScannerGeometry& g,
                                                std::span<const View> views);

// For the viewer: a 3D cursor or marker position (scanner mm) in both images of a stereo pair.
struct PairProjection {
  std::array<Projection, 2> views;
  double parallaxPx = 0;  // u_right − u_left (no vertical parallax: r_y is parallel)
};
[[nodiscard]] Result<PairProjection> projectToPair(const ScannerGeometry& g, double leftThetaDeg,
                                                   double rightThetaDeg, const glm::dvec3& pointMm);

}  // namespace dc::xray
