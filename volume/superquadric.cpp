#include "volume/superquadric.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dc::volume {

float pNorm2(float a, float b, float p) {
  a = std::abs(a);
  b = std::abs(b);
  const float m = std::max(a, b);
  if (!(m > 0.0f) || !std::isfinite(m)) return m;  // 0, or inf/NaN passed on
  const float lo = std::min(a, b) / m;             // in [0, 1]: its power cannot overflow
  if (p == 2.0f) return m * std::sqrt(1.0f + lo * lo);
  if (p == 1.0f) return m * (1.0f + lo);
  // (1 + lo^p)^(1/p) lies in [1, 2^(1/p)]; lo^p may underflow to 0, which is its limit.
  return m * std::pow(1.0f + std::pow(lo, p), 1.0f / p);
}

float pqNorm(const glm::vec3& probe, float p, float q) {
  return pNorm2(pNorm2(probe.x, probe.y, p), probe.z, q);  // seed 001 eq. 6–7
}

Superquadric::Superquadric(const glm::dvec3& centre, const glm::dmat3& rotation,
                           const glm::dvec3& halfAxes, double p, double q)
    : centre_(centre),
      centreD_(centre),
      halfAxes_(halfAxes),
      rotation_(rotation),
      p_(static_cast<float>(p)),
      q_(static_cast<float>(q)) {
  // probe = S⁻¹·Rᵀ·(world − C)
  const glm::dmat3 inverseScale(glm::dvec3(1.0 / halfAxes.x, 0, 0),
                                glm::dvec3(0, 1.0 / halfAxes.y, 0),
                                glm::dvec3(0, 0, 1.0 / halfAxes.z));
  probeFromWorldLinear_ = glm::mat3(inverseScale * glm::transpose(rotation));
}

double Superquadric::largestHalfAxis() const {
  return std::max({halfAxes_.x, halfAxes_.y, halfAxes_.z});
}

std::optional<ProbeChord> Superquadric::chord(const glm::vec3& o, const glm::vec3& d,
                                              float level) const {
  // The slab test against the probe's box clamps the search.
  constexpr float kInf = std::numeric_limits<float>::infinity();
  float t0 = -kInf, t1 = kInf;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (std::abs(o[a]) > level) return std::nullopt;
      continue;
    }
    const float u = (-level - o[a]) / d[a], v = (level - o[a]) / d[a];
    t0 = std::max(t0, std::min(u, v));
    t1 = std::min(t1, std::max(u, v));
  }
  if (!(t0 <= t1) || !std::isfinite(t0) || !std::isfinite(t1)) return std::nullopt;
  if (p_ == 2.0f && q_ == 2.0f) {
    // An ellipsoid (a sphere in the probe's frame): |o + t·d|² = level² in closed form, in
    // double, with the root formula that does not cancel.
    const glm::dvec3 od(o), dd(d);
    const double a = glm::dot(dd, dd), b = glm::dot(od, dd), c = glm::dot(od, od);
    const double lv = static_cast<double>(level);
    const double tMin = -b / a;
    const double m2 = std::max(0.0, c - b * b / a);
    const double disc = b * b - a * (c - lv * lv);
    if (!(disc >= 0.0) || !std::isfinite(tMin)) return std::nullopt;
    const double qr = -(b + std::copysign(std::sqrt(disc), b));
    double tA = qr / a, tB = qr != 0.0 ? (c - lv * lv) / qr : tMin;
    if (tA > tB) std::swap(tA, tB);
    return ProbeChord{static_cast<float>(tA), static_cast<float>(tB), static_cast<float>(tMin),
                      static_cast<float>(std::sqrt(m2))};
  }
  const auto f = [&](float t) { return norm(o + t * d); };
  // Golden-section search for the minimum of the convex norm on [t0, t1].
  constexpr float kPhi = 0.618033988749895f;
  float a = t0, b = t1;
  float x1 = b - kPhi * (b - a), x2 = a + kPhi * (b - a);
  float f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 40 && b - a > 1e-6f * (t1 - t0); ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kPhi * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kPhi * (b - a);
      f2 = f(x2);
    }
  }
  float tMin = 0.5f * (a + b), mMin = f(tMin);
  for (const float t : {t0, t1}) {
    if (const float m = f(t); m < mMin) {
      mMin = m;
      tMin = t;
    }
  }
  if (!(mMin <= level)) return std::nullopt;
  // Bisection for the crossings on either side of the minimum.
  const auto crossing = [&](float inside, float outside) {
    if (f(outside) <= level) return outside;
    for (int i = 0; i < 40 && std::abs(outside - inside) > 1e-6f * (t1 - t0); ++i) {
      const float m = 0.5f * (inside + outside);
      (f(m) <= level ? inside : outside) = m;
    }
    return inside;
  };
  return ProbeChord{crossing(tMin, t0), crossing(tMin, t1), tMin, mMin};
}

std::array<glm::dvec3, 8> Superquadric::boxCornersWorld() const {
  std::array<glm::dvec3, 8> c;
  for (int i = 0; i < 8; ++i) {
    const glm::dvec3 s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    c[i] = centreD_ + rotation_ * (s * halfAxes_);
  }
  return c;
}

glm::ivec4 Superquadric::screenFootprint(const Camera& camera) const {
  const glm::ivec4 whole(0, 0, camera.width, camera.height);
  const glm::dmat4& proj = camera.clipFromCamera;
  const double nearDist = camera.isOrthographic() ? -std::numeric_limits<double>::infinity()
                                                  : proj[3][2] / (proj[2][2] - 1.0);
  glm::dvec2 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::dvec3& w : boxCornersWorld()) {
    const glm::dvec3 px = camera.pixelFromWorld(w);
    if (!(px.z > nearDist) || !std::isfinite(px.x) || !std::isfinite(px.y)) return whole;
    lo = glm::min(lo, glm::dvec2(px));
    hi = glm::max(hi, glm::dvec2(px));
  }
  const auto clampX = [&](double x) {
    return static_cast<int>(std::clamp(x, 0.0, static_cast<double>(camera.width)));
  };
  const auto clampY = [&](double y) {
    return static_cast<int>(std::clamp(y, 0.0, static_cast<double>(camera.height)));
  };
  glm::ivec4 r(clampX(std::floor(lo.x) - 1.0), clampY(std::floor(lo.y) - 1.0),
               clampX(std::ceil(hi.x) + 1.0), clampY(std::ceil(hi.y) + 1.0));
  if (r.x >= r.z || r.y >= r.w) return {0, 0, 0, 0};
  return r;
}

}  // namespace dc::volume
