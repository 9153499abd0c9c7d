#include "xray/stereo_plan.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>

#include <boost/math/tools/toms748_solve.hpp>

#include "volume/base/format.h"
#include "xray/lodox_projection.h"

namespace dc::xray {
namespace {

constexpr int kGrid = 41;  // samples per side of the region's x–z rectangle
constexpr double kBracketStepDeg = 0.25;

Result<void> checkRegion(const BoundingRegion& r) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(r.loMm[a]) || !std::isfinite(r.hiMm[a]) || !(r.loMm[a] <= r.hiMm[a]))
      return badInput("plan", "the bounding region must be a finite box with lo ≤ hi");
  }
  return {};
}

}  // namespace

double ParallaxBudget::imagePx() const {
  if (kind == Kind::kImagePx) return value;
  const double screenMm = 2.0 * viewingDistanceMm * std::tan(0.5 * value * std::numbers::pi / 180);
  return screenMm / screenPixelMm / screenPxPerImagePx;
}

ParallaxBudget ParallaxBudget::onScreen(double degrees, double viewingDistanceMm,
                                        double screenPixelMm) {
  ParallaxBudget b;
  b.kind = Kind::kDegrees;
  b.value = degrees;
  b.viewingDistanceMm = viewingDistanceMm;
  b.screenPixelMm = screenPixelMm;
  return b;
}

std::string StereoPlan::summary() const {
  return strf("%.3f° / %.3f°, largest parallax %.1f of %.1f px%s%s", firstThetaDeg, secondThetaDeg,
              maxParallaxPx, targetPx, met ? "" : "; ", met ? "" : message.c_str());
}

Result<double> maxParallaxPx(const ScannerGeometry& g, double firstThetaDeg, double secondThetaDeg,
                             const BoundingRegion& region) {
  double best = 0;
  const double y = 0.5 * (region.loMm.y + region.hiMm.y);  // parallax does not depend on y
  for (int i = 0; i < kGrid; ++i) {
    const double x = region.loMm.x + (region.hiMm.x - region.loMm.x) * i / (kGrid - 1);
    for (int k = 0; k < kGrid; ++k) {
      const double z = region.loMm.z + (region.hiMm.z - region.loMm.z) * k / (kGrid - 1);
      auto a = projectPoint(g, firstThetaDeg, {x, y, z});
      if (!a) return std::unexpected(a.error());
      auto b = projectPoint(g, secondThetaDeg, {x, y, z});
      if (!b) return std::unexpected(b.error());
      best = std::max(best, std::abs(b->pixel.x - a->pixel.x));
    }
  }
  return best;
}

namespace {

// Walks from θ₁ in one direction in small steps until the parallax reaches the target, then
// refines the bracket with TOMS 748. nullopt when the gantry's range ends first; `best`
// keeps the largest parallax seen and its angle.
Result<std::optional<double>> searchDirection(const ScannerGeometry& g, double theta1,
                                              const BoundingRegion& region, double target, int dir,
                                              glm::dvec2& best) {
  const double limit = dir > 0 ? g.gantryMaxDeg - theta1 : theta1 - g.gantryMinDeg;
  // f(δ) = largest parallax at θ₁ + dir·δ minus the budget; f(0) = −budget < 0.
  Result<void> failure{};
  auto f = [&](double delta) {
    auto p = maxParallaxPx(g, theta1, theta1 + dir * delta, region);
    if (!p) {
      failure = std::unexpected(p.error());
      return 0.0;
    }
    return *p - target;
  };
  double lo = 0, flo = -target;
  for (double hi = std::min(kBracketStepDeg, limit); lo < limit;
       hi = std::min(hi + kBracketStepDeg, limit)) {
    const double fhi = f(hi);
    if (!failure) return std::unexpected(failure.error());
    if (fhi + target > best.x) best = {fhi + target, theta1 + dir * hi};
    if (fhi >= 0) {
      std::uintmax_t iterations = 100;
      auto root = boost::math::tools::toms748_solve(
          f, lo, hi, flo, fhi, boost::math::tools::eps_tolerance<double>(40), iterations);
      if (!failure) return std::unexpected(failure.error());
      return std::optional<double>(fhi == 0 ? hi : 0.5 * (root.first + root.second));
    }
    lo = hi, flo = fhi;
  }
  return std::optional<double>{};
}

}  // namespace

Result<StereoPlan> planStereoPair(const ScannerGeometry& g, double firstThetaDeg,
                                  const BoundingRegion& region, const ParallaxBudget& budget,
                                  int direction) {
  if (auto ok = checkRegion(region); !ok) return std::unexpected(ok.error());
  if (!(firstThetaDeg >= g.gantryMinDeg && firstThetaDeg <= g.gantryMaxDeg))
    return badInput("plan", strf("the first angle %g° is outside the gantry's range [%g, %g]°",
                                 firstThetaDeg, g.gantryMinDeg, g.gantryMaxDeg));
  const double target = budget.imagePx();
  if (!(target > 0) || !std::isfinite(target))
    return badInput("plan", "the parallax budget must be a positive, finite amount");
  StereoPlan plan;
  plan.firstThetaDeg = firstThetaDeg;
  plan.targetPx = target;
  glm::dvec2 best(0.0, firstThetaDeg);  // (parallax, angle)
  for (int dir : {+1, -1}) {
    if (direction != 0 && dir != direction) continue;
    auto delta = searchDirection(g, firstThetaDeg, region, target, dir, best);
    if (!delta) return std::unexpected(delta.error());
    if (!*delta) continue;
    plan.met = true;
    plan.secondThetaDeg = firstThetaDeg + dir * **delta;
    plan.stereoAngleDeg = dir * **delta;
    auto px = maxParallaxPx(g, firstThetaDeg, plan.secondThetaDeg, region);
    if (!px) return std::unexpected(px.error());
    plan.maxParallaxPx = *px;
    return plan;
  }
  plan.secondThetaDeg = best.y;
  plan.stereoAngleDeg = best.y - firstThetaDeg;
  plan.maxParallaxPx = best.x;
  plan.message = strf(
      "no gantry angle within [%g, %g]° gives %.4g px of parallax over the "
      "region from %g°; the most reachable is %.4g px at %g°",
      g.gantryMinDeg, g.gantryMaxDeg, target, firstThetaDeg, plan.maxParallaxPx, best.y);
  return plan;
}

}  // namespace dc::xray
