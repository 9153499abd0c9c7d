// Seed 000's region of interest: a double cone around a centre C with its axis towards the
// eye, weight ω = clamp(1 − r/r0 − a/a0, 0, 1) (eq. 3) and ω' = l + (h − l)·ω (eq. 6). Plain
// functions on world positions, so the single-pass render, the two-stage supplemental pass
// and the later seeds' probes share them.
#pragma once

#include <utility>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/pixel_window.h"
#include "volume/raycaster.h"
#include "volume/volume.h"

namespace dc::volume {

// What a user sets: the centre in the unit cube of the volume's bounding box, r0 and a0 as
// fractions of the box's largest edge (so Table 1's r0 = a0 = 0.25 is a quarter of the cube).
struct RoiParams {
  glm::dvec3 centre{0.5, 0.5, 0.5};
  double r0 = 0.25, a0 = 0.25;
  double l = 0.0, h = 1.0;  // the range of ω' (eq. 6), 0 ≤ l ≤ h ≤ 1
  bool operator==(const RoiParams&) const = default;
};

// A bad parameter named by `what` ("--r0", a protocol key): finite, r0, a0 ≥ 0, 0 ≤ l ≤ h ≤ 1.
[[nodiscard]] Result<void> checkRoi(const RoiParams& p);

class DoubleConeRoi {
 public:
  // centre and the unit axis towards the eye in world units; r0 or a0 ≤ 0 is an empty region.
  DoubleConeRoi(const glm::vec3& centre, const glm::vec3& axis, float r0, float a0, float l,
                float h);
  // The region of `p` for one camera: the axis points at that camera's eye (each eye of a
  // stereo pair has its own), or against the view direction when the eye is at C or the
  // camera is orthographic.
  [[nodiscard]] static DoubleConeRoi forCamera(const RoiParams& p, const Volume& volume,
                                               const Camera& camera);

  // r/r0 + |a|/a0 (eq. 3 before the clamp): below 1 inside the region. Convex along any line.
  [[nodiscard]] float distance(const glm::vec3& world) const {
    if (empty_) return 2.0f;
    const glm::vec3 d = world - centre_;
    const float a = glm::dot(d, axis_);
    return glm::length(d - a * axis_) * invR0_ + std::abs(a) * invA0_;
  }
  [[nodiscard]] float omega(const glm::vec3& world) const {  // eq. 3
    return std::clamp(1.0f - distance(world), 0.0f, 1.0f);
  }
  [[nodiscard]] float omegaPrime(float omega) const { return l_ + (h_ - l_) * omega; }  // eq. 6
  [[nodiscard]] float low() const { return l_; }
  // Whether the region changes any sample: it is empty, or ω' is the constant l = h.
  [[nodiscard]] bool inert() const { return empty_ || l_ == h_; }

  // A sphere holding every point with ω > 0 (radius 0 for an empty region), and the pixels of
  // a camera whose rays can meet it (seed 000's supplemental pass casts only these).
  [[nodiscard]] const glm::vec3& centre() const { return centre_; }
  [[nodiscard]] float boundingRadius() const { return radius_; }
  [[nodiscard]] PixelRect footprint(const Camera& camera) const;

  // The samples [first, last) of a ray with ω > 0 (one stretch: the region is convex), or an
  // empty pair; exact for the sample positions of RaySamples::world.
  [[nodiscard]] std::pair<int, int> span(const RaySamples& ray) const;

 private:
  glm::vec3 centre_, axis_;
  float invR0_ = 0, invA0_ = 0, radius_ = 0;  // radius_: a sphere holding the double cone
  float l_, h_;
  bool empty_;
};

}  // namespace dc::volume
