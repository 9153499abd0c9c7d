// Depth cues applied per sample, so they work with every compositing mode (seed 004 §5.2.5):
// chromostereopsis (red near → violet far) and atmospheric depth (darker with depth). The
// near and far planes come from the volume's bounding box unless the settings give them.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "volume/camera.h"
#include "volume/render_settings.h"
#include "volume/volume.h"

namespace dc::volume {

// Camera-space depth (along −z) of a world point.
[[nodiscard]] double cameraDepth(const Camera& camera, const glm::dvec3& world);

// [near, far] camera-space depths of the cue: the nearest and farthest corner of the volume's
// cell box (near clamped to ≥ 0), each replaced by the settings' override when given. When
// far ≤ near the range is widened to [near, near + ε] so t stays defined.
[[nodiscard]] glm::dvec2 depthCueRange(const Camera& camera, const Volume& volume,
                                       const DepthCueSettings& cue);

// The cue in the form the inner loops use: a lookup over t in 1024 steps.
class DepthCueShader {
 public:
  DepthCueShader(const DepthCueSettings& cue, const glm::dvec2& range);
  [[nodiscard]] bool active() const { return cue_ != DepthCue::kNone; }
  // Scales the (premultiplied) colour of a sample at the given depth; opacity unchanged.
  [[nodiscard]] glm::vec4 apply(const glm::vec4& rgba, float depth) const {
    if (cue_ == DepthCue::kNone) return rgba;
    float x = (depth - near_) * scale_;
    x = x < 0.0f ? 0.0f : (x > kMax ? kMax : x);
    const glm::vec3 f = lut_[static_cast<int>(x + 0.5f)];
    return {glm::vec3(rgba) * f, rgba.a};
  }
  // The exact factor (no lookup) for t in [0, 1]: what apply() approximates.
  [[nodiscard]] glm::dvec3 factor(double t) const;

 private:
  static constexpr int kSize = 1024;
  static constexpr float kMax = kSize - 1;
  DepthCue cue_;
  double strength_;
  float near_ = 0, scale_ = 0;
  std::array<glm::vec3, kSize> lut_{};
};

}  // namespace dc::volume
