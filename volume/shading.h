// Blinn–Phong with a headlight, two-sided, on premultiplied colour (RenderSettings::phong).
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "volume/render_settings.h"

namespace dc {

struct PhongTerms {
  float ambient, diffuse, specular, shininess;
  float epsilon;  // gradient length below which a sample is left unshaded

  [[nodiscard]] static PhongTerms from(const PhongParams& p, double gradientScale) {
    return {static_cast<float>(p.ambient), static_cast<float>(p.diffuse),
            static_cast<float>(p.specular), static_cast<float>(p.shininess),
            static_cast<float>(p.gradientEpsilon * gradientScale)};
  }

  // c' = c·(ka + kd·|n·l|) + ks·|n·h|^s with h = l (light at the eye); α unchanged.
  // gradient: ∇f in world units; toEye: unit vector from the sample towards the eye.
  [[nodiscard]] glm::vec4 apply(const glm::vec4& rgba, const glm::vec3& gradient,
                                const glm::vec3& toEye) const {
    const float len = glm::length(gradient);
    if (!(len > epsilon)) return rgba;  // zero (or NaN) gradient: no normal, unshaded
    const float ndl = std::abs(glm::dot(gradient, toEye)) / len;
    const float spec = specular > 0.0f ? specular * std::pow(ndl, shininess) : 0.0f;
    return {glm::vec3(rgba) * (ambient + diffuse * ndl) + rgba.a * spec, rgba.a};
  }
};

}  // namespace dc
