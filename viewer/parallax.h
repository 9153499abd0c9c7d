// Closed-form screen parallax of the three stereo camera models (seed 004 §4.2, eq. 8–21, as
// read in DESIGN.md). Display space throughout: millimetres, origin at the screen centre,
// x right, y up, z into the screen (P_z > 0 behind the screen plane), the eyes at z = −d.
// Parallax is right-eye position minus left-eye position, so uncrossed (behind the screen)
// parallax is positive and crossed (in front) negative.
#pragma once

#include <string>

#include <glm/glm.hpp>

#include "volume/base/result.h"

namespace dc::viewer {

// α of the seed: −1 left, +1 right; the centre eye (mono) has 0.
enum class Eye { kLeft, kRight, kCentre };
[[nodiscard]] constexpr double eyeSign(Eye e) {
  return e == Eye::kLeft ? -1.0 : (e == Eye::kRight ? 1.0 : 0.0);
}

// seed 004 eq. 13: the off-axis screen x of P for eye α. P_z = +inf gives α·t/2.
[[nodiscard]] double offAxisScreenX(const glm::dvec3& p, double alpha, double d, double t);
// seed 004 eq. 14: screen y (the same for both eyes: no vertical parallax).
[[nodiscard]] double offAxisScreenY(const glm::dvec3& p, double d);
// seed 004 eq. 17: the on-axis form, d·(P_x − α·t/2)/(d + P_z) + α·t/2 (equal to eq. 13).
[[nodiscard]] double onAxisScreenX(const glm::dvec3& p, double alpha, double d, double t);
// seed 004 eq. 15: H_p = t·P_z/(d + P_z); → t as P_z → ∞; NaN for points at or behind the eyes.
[[nodiscard]] double offAxisParallax(double pz, double d, double t);

// Toe-in (seed 004 eq. 8–12): each eye orbits R = (0, 0, R_z) (display space) by α·φ/2 and
// looks at R; its image plane lies at distance d. In the seed's frame (eye at the origin,
// z = P_z + d) with s = sin(φ/2), c = cos(φ/2), B = z − R, A = B·c + R:
//   V_p = 2·d·P_x·P_y·s/(A² − P_x²·s²)           (eq. 12)
//   H_p = 2·d·s·(P_x²·c + A·B)/(A² − P_x²·s²)     (eq. 11, sign for right − left)
struct ToeInParallax {
  double horizontalMm;
  double verticalMm;
};
[[nodiscard]] ToeInParallax toeInParallax(const glm::dvec3& p, double d, double phiRad,
                                          double convergenceZ);
// The toe angle φ whose eyes, on a circle of radius d + R_z about R, are t apart.
[[nodiscard]] Result<double> toeInAngle(double t, double d, double convergenceZ);

// The visual angle (degrees) of a screen parallax seen from distance d; signed like h.
[[nodiscard]] double parallaxDeg(double parallaxMm, double d);

// seed 004 eq. 19–21: the eye separation whose largest screen parallax over scene depths
// [zNear, zFar] equals the budget β: uncrossed t = 2·d·(i + 1)·tan(β/2)/i, i = zFar/d;
// crossed (zNear < 0) t = 2·d·(1 − i)·tan(β/2)/i, i = −zNear/d; the smaller wins. A scene
// flat on the screen plane has no parallax at any t: the fallback t = 0.028·d is returned.
// Errors: β outside (0°, 180°); the scene reaching the eyes (zNear ≤ −d); NaN depths.
struct EyeSeparation {
  double mm = 0;
  bool fallback = false;  // the 0.028·d rule was used
};
[[nodiscard]] Result<EyeSeparation> eyeSeparationForBudget(double zNear, double zFar, double d,
                                                           double budgetDeg);

}  // namespace dc::viewer
