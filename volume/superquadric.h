// Seed 001's probe shape (eq. 6–7): the pq-norm ‖P‖pq = ‖(‖(x, y)‖p, z)‖q of a point in the
// probe's own frame, so the probe is translated, rotated and scaled by that frame. Evaluated
// in scaled form (each norm divides by its largest term first), so p and q from 1 to several
// hundred neither overflow nor underflow, at the origin as far outside.
#pragma once

#include <array>
#include <optional>

#include <glm/glm.hpp>

#include "volume/camera.h"

namespace dc::volume {

// ‖(a, b)‖p = (|a|^p + |b|^p)^(1/p) as m·((|a|/m)^p + (|b|/m)^p)^(1/p), m = max(|a|, |b|).
[[nodiscard]] float pNorm2(float a, float b, float p);
// eq. 6: the pq-norm of a point in the probe's frame (the unit probe is ‖P‖pq ≤ 1).
[[nodiscard]] float pqNorm(const glm::vec3& probe, float p, float q);

// Where a line meets the probe: o + t·d for t in [tIn, tOut], the norm smallest (mMin) at tMin.
struct ProbeChord {
  float tIn, tOut, tMin, mMin;
};

class Superquadric {
 public:
  // centre in world units; rotation turns the probe's axes into the world's; halfAxes > 0 in
  // world units; p, q ≥ 1.
  Superquadric(const glm::dvec3& centre, const glm::dmat3& rotation, const glm::dvec3& halfAxes,
               double p, double q);

  [[nodiscard]] glm::vec3 probeFromWorld(const glm::vec3& world) const {
    return probeFromWorldLinear_ * (world - centre_);
  }
  [[nodiscard]] glm::vec3 probeFromWorldDir(const glm::vec3& dir) const {
    return probeFromWorldLinear_ * dir;
  }
  [[nodiscard]] float norm(const glm::vec3& probe) const { return pqNorm(probe, p_, q_); }
  [[nodiscard]] float distance(const glm::vec3& world) const { return norm(probeFromWorld(world)); }
  // The stretch of the line o + t·d (probe frame) with ‖·‖pq ≤ level, nothing when it misses.
  // The norm is convex along any line, so the stretch is one interval.
  [[nodiscard]] std::optional<ProbeChord> chord(const glm::vec3& o, const glm::vec3& d,
                                                float level = 1.0f) const;

  [[nodiscard]] glm::vec3 centre() const { return centre_; }
  // The box |x|, |y|, |z| ≤ 1 of the probe frame holds the probe (|x| ≤ ‖P‖pq for p, q ≥ 1).
  [[nodiscard]] std::array<glm::dvec3, 8> boxCornersWorld() const;
  // A sphere holding the probe (radius of the box's circumscribed sphere).
  [[nodiscard]] double boundingRadius() const { return glm::length(halfAxes_); }
  [[nodiscard]] double largestHalfAxis() const;

  // The pixels (x0, y0, x1, y1), x1 and y1 exclusive, clamped to the image, outside which a
  // render of this probe through `camera` equals the render without it: the projected box,
  // one pixel wider each side; the whole image when the box reaches behind the near plane.
  // Empty (x0 == x1) when the box projects outside the image.
  [[nodiscard]] glm::ivec4 screenFootprint(const Camera& camera) const;

 private:
  glm::vec3 centre_;
  glm::mat3 probeFromWorldLinear_;
  glm::dvec3 centreD_, halfAxes_;
  glm::dmat3 rotation_;
  float p_, q_;
};

}  // namespace dc::volume
