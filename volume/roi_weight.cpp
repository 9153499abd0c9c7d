#include "volume/roi_weight.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::volume {

Result<void> checkRoi(const RoiParams& p) {
  for (int a = 0; a < 3; ++a)
    if (!std::isfinite(p.centre[a]) || std::abs(p.centre[a]) > 1e6)
      return badUsage("--roi: the centre must be three finite numbers (unit-cube coordinates)");
  if (!std::isfinite(p.r0) || p.r0 < 0.0 || p.r0 > 1e6)
    return badUsage(strf("--r0 %g: must lie in [0, 1e6] (fraction of the largest edge)", p.r0));
  if (!std::isfinite(p.a0) || p.a0 < 0.0 || p.a0 > 1e6)
    return badUsage(strf("--a0 %g: must lie in [0, 1e6] (fraction of the largest edge)", p.a0));
  if (!(p.l >= 0.0 && p.l <= 1.0)) return badUsage(strf("--l %g: must lie in [0, 1]", p.l));
  if (!(p.h >= 0.0 && p.h <= 1.0)) return badUsage(strf("--h %g: must lie in [0, 1]", p.h));
  if (p.l > p.h) return badUsage(strf("--l %g is above --h %g (need l <= h)", p.l, p.h));
  return {};
}

DoubleConeRoi::DoubleConeRoi(const glm::vec3& centre, const glm::vec3& axis, float r0, float a0,
                             float l, float h)
    : centre_(centre), axis_(axis), l_(l), h_(h), empty_(!(r0 > 0.0f) || !(a0 > 0.0f)) {
  if (!empty_) {
    invR0_ = 1.0f / r0;
    invA0_ = 1.0f / a0;
    // r ≤ r0·s and |a| ≤ a0·(1 − s) inside, so r² + a² ≤ max(r0, a0)².
    radius_ = std::max(r0, a0);
  }
}

DoubleConeRoi DoubleConeRoi::forCamera(const RoiParams& p, const Volume& volume,
                                       const Camera& camera) {
  const auto box = volume.worldBounds();
  const glm::dvec3 size = box[1] - box[0];
  const double edge = std::max({size.x, size.y, size.z});
  const glm::dvec3 c = box[0] + p.centre * size;
  const glm::dmat4 worldFromCamera = glm::inverse(camera.cameraFromWorld);
  const glm::dvec3 back = glm::dvec3(worldFromCamera * glm::dvec4(0, 0, 1, 0));
  glm::dvec3 axis = back;
  if (!camera.isOrthographic()) {
    const glm::dvec3 toEye = camera.eyeWorld() - c;
    const double len = glm::length(toEye);
    if (len > 1e-9 * std::max(edge, 1e-30)) axis = toEye / len;
  }
  const double backLen = glm::length(axis);
  axis = backLen > 0.0 ? axis / backLen : glm::dvec3(0, 0, 1);
  return DoubleConeRoi(glm::vec3(c), glm::vec3(axis), static_cast<float>(p.r0 * edge),
                       static_cast<float>(p.a0 * edge), static_cast<float>(p.l),
                       static_cast<float>(p.h));
}

PixelRect DoubleConeRoi::footprint(const Camera& camera) const {
  if (empty_) return {};
  return sphereFootprint(camera, glm::dvec3(centre_), static_cast<double>(radius_));
}

std::pair<int, int> DoubleConeRoi::span(const RaySamples& ray) const {
  if (empty_ || ray.count <= 0) return {0, 0};
  // The chord of the bounding sphere, then the samples around it.
  const glm::vec3 oc = ray.originWorld - centre_;
  const float b = glm::dot(oc, ray.dirWorld);
  const float disc = b * b - (glm::dot(oc, oc) - radius_ * radius_);
  if (!(disc > 0.0f)) return {0, 0};
  const float root = std::sqrt(disc);
  const float t0 = -b - root, t1 = -b + root;
  const auto index = [&](float t) {
    const float x = (t - ray.tEnter) / ray.dt - 0.5f;
    return static_cast<int>(std::clamp(x, -1.0f, static_cast<float>(ray.count)));
  };
  int lo = std::clamp(index(t0) - 1, 0, ray.count - 1);
  int hi = std::clamp(index(t1) + 1, 0, ray.count - 1);
  if (ray.sampleT(hi) < t0 || ray.sampleT(lo) > t1) return {0, 0};
  const auto f = [&](int k) { return distance(ray.world(k)); };
  // distance() is convex in t and t rises with k: ternary search for the minimum on [lo, hi].
  int a = lo, z = hi;
  while (z - a > 2) {
    const int m1 = a + (z - a) / 3, m2 = z - (z - a) / 3;
    if (f(m1) < f(m2)) {
      z = m2;
    } else {
      a = m1;
    }
  }
  int best = a;
  for (int k = a + 1; k <= z; ++k)
    if (f(k) < f(best)) best = k;
  if (!(f(best) < 1.0f)) return {0, 0};
  // The first inside sample in [lo, best] and the last in [best, hi] by bisection.
  int l = lo, r = best;  // f(r) < 1
  if (f(l) < 1.0f) {
    r = l;
  } else {
    while (r - l > 1) {
      const int m = (l + r) / 2;
      (f(m) < 1.0f ? r : l) = m;
    }
  }
  const int first = r;
  l = best;
  r = hi;  // f(l) < 1
  if (f(r) < 1.0f) {
    l = r;
  } else {
    while (r - l > 1) {
      const int m = (l + r) / 2;
      (f(m) < 1.0f ? l : r) = m;
    }
  }
  return {first, l + 1};
}

}  // namespace dc::volume
