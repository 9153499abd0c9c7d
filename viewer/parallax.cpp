#include "viewer/parallax.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "volume/base/format.h"

namespace dc::viewer {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double offAxisScreenX(const glm::dvec3& p, double alpha, double d, double t) {
  if (std::isinf(p.z) && p.z > 0) return alpha * t / 2;
  const double w = d + p.z;
  if (!(w > 0)) return kNaN;
  return (p.x * d + alpha * p.z * t / 2) / w;  // seed 004 eq. 13
}

double offAxisScreenY(const glm::dvec3& p, double d) {
  if (std::isinf(p.z) && p.z > 0) return 0.0;
  const double w = d + p.z;
  if (!(w > 0)) return kNaN;
  return p.y * d / w;  // seed 004 eq. 14
}

double onAxisScreenX(const glm::dvec3& p, double alpha, double d, double t) {
  if (std::isinf(p.z) && p.z > 0) return alpha * t / 2;
  const double w = d + p.z;
  if (!(w > 0)) return kNaN;
  return d * (p.x - alpha * t / 2) / w + alpha * t / 2;  // seed 004 eq. 17
}

double offAxisParallax(double pz, double d, double t) {
  if (std::isinf(pz) && pz > 0) return t;  // the limit of eq. 15
  const double w = d + pz;
  if (!(w > 0)) return kNaN;
  return t * pz / w;  // seed 004 eq. 15
}

ToeInParallax toeInParallax(const glm::dvec3& p, double d, double phiRad, double convergenceZ) {
  const double s = std::sin(phiRad / 2), c = std::cos(phiRad / 2);
  const double r = convergenceZ + d;  // R_z in the seed's eye-centred frame
  const double z = p.z + d;
  const double b = z - r;
  const double a = b * c + r;
  const double den = a * a - p.x * p.x * s * s;
  if (!(z > 0) || !(a - std::abs(p.x) * s > 0)) return {kNaN, kNaN};
  return {2 * d * s * (p.x * p.x * c + a * b) / den,  // seed 004 eq. 11 (right − left)
          2 * d * p.x * p.y * s / den};               // seed 004 eq. 12
}

Result<double> toeInAngle(double t, double d, double convergenceZ) {
  const double radius = d + convergenceZ;
  if (!(radius > 0)) {
    return badInput("stereo camera", "the toe-in convergence point must lie in front of the eyes");
  }
  if (!(t >= 0) || t > 2 * radius) {
    return badInput("stereo camera",
                    strf("toe-in eyes %.3g mm apart cannot both orbit a convergence point "
                         "%.3g mm away",
                         t, radius));
  }
  return 2 * std::asin(t / (2 * radius));
}

double parallaxDeg(double parallaxMm, double d) {
  return 2 * std::atan(parallaxMm / (2 * d)) * 180.0 / std::numbers::pi;
}

Result<EyeSeparation> eyeSeparationForBudget(double zNear, double zFar, double d,
                                             double budgetDeg) {
  if (!(d > 0) || !std::isfinite(d))
    return badInput("stereo camera", "viewing distance must be > 0");
  if (!(budgetDeg > 0 && budgetDeg < 180)) {
    return badInput(
        "stereo camera",
        strf("a parallax budget of %g degrees cannot be met (it must lie in (0, 180))", budgetDeg));
  }
  if (std::isnan(zNear) || std::isnan(zFar) || zNear > zFar) {
    return badInput("stereo camera", "the scene's depth range is not a valid interval");
  }
  if (zNear <= -d) {
    return badInput("stereo camera",
                    strf("the scene reaches the viewer's eyes (nearest point %.4g mm in front of "
                         "a screen %.4g mm away): no eye separation meets the parallax budget",
                         -zNear, d));
  }
  const double tanHalf = std::tan(budgetDeg * std::numbers::pi / 360.0);
  double t = std::numeric_limits<double>::infinity();
  if (zFar > 0) {
    // seed 004 eq. 21; i → ∞ (a far plane at infinity) gives t = 2·d·tan(β/2).
    const double i = zFar / d;
    t = std::isinf(i) ? 2 * d * tanHalf : 2 * d * (i + 1) * tanHalf / i;
  }
  if (zNear < 0) {
    const double i = -zNear / d;  // crossed: |H_p| = t·i/(1 − i)
    t = std::min(t, 2 * d * (1 - i) * tanHalf / i);
  }
  if (std::isinf(t)) return EyeSeparation{0.028 * d, true};
  return EyeSeparation{t, false};
}

}  // namespace dc::viewer
