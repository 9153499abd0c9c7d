// Blinn–Phong with a headlight, two-sided, on premultiplied colour (RenderSettings::phong).
#pragma once

#include <array>
#include <cmath>

#include <glm/glm.hpp>

#include "volume/render_settings.h"

namespace dc::volume {

struct PhongTerms {
  float ambient, diffuse, specular, shininess;
  float epsilon;  // gradient length below which a sample is left unshaded
  static constexpr int kLut = 512;
  std::array<float, kLut + 2> spec{};  // specular·x^shininess on [0, 1], linear between

  [[nodiscard]] static PhongTerms from(const PhongParams& p, double gradientScale) {
    PhongTerms t{static_cast<float>(p.ambient), static_cast<float>(p.diffuse),
                 static_cast<float>(p.specular), static_cast<float>(p.shininess),
                 static_cast<float>(p.gradientEpsilon * gradientScale)};
    for (int i = 0; i <= kLut; ++i)
      t.spec[i] =
          static_cast<float>(p.specular * std::pow(static_cast<double>(i) / kLut, p.shininess));
    t.spec[kLut + 1] = t.spec[kLut];
    return t;
  }

  // c' = c·(ka + kd·|n·l|) + ks·|n·h|^s with h = l (light at the eye); α unchanged.
  // gradient: ∇f in world units; toEye: unit vector from the sample towards the eye.
  [[nodiscard]] glm::vec4 apply(const glm::vec4& rgba, const glm::vec3& gradient,
                                const glm::vec3& toEye) const {
    const float len = glm::length(gradient);
    // Zero, NaN or infinite gradient (a non-finite voxel in the stencil): no normal, unshaded.
    if (!(len > epsilon) || !std::isfinite(len)) return rgba;
    const float ndl = std::abs(glm::dot(gradient, toEye)) / len;
    const float x = std::min(ndl, 1.0f) * kLut;
    const int i = static_cast<int>(x);
    const float s = spec[i] + (spec[i + 1] - spec[i]) * (x - static_cast<float>(i));
    return {glm::vec3(rgba) * (ambient + diffuse * ndl) + rgba.a * s, rgba.a};
  }
};

}  // namespace dc::volume
