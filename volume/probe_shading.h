// Seed 001's focal probe as plain data and functions of one sample, shared by the scalar march
// (through FocalProbe's hooks) and the packet march (which evaluates it in its lanes): the
// per-sample constants of the focus and context styles (eq. 1–2, 5, 10–15) and, per ray, the
// ray in the probe's frame, its chord through the probe, its h (eq. 16) and the first sample
// left after clipping (§3.5). FocalProbe (volume/focal_probe.h) makes them.
#pragma once

#include <functional>

#include <glm/glm.hpp>

#include "volume/raycaster.h"

namespace dc::volume {

// The constants of one sample's focus and context styles.
struct ProbeStyle {
  float gradientMax = 0.0f;  // the volume's largest |∇v| (eq. 1's normaliser)
  float epsilon = 0.0f;      // gradient length below which a sample has no normal
  float gradientLow = 0.015f, gradientHigh = 0.95f;    // g_l, g_h (eq. 1)
  float silhouetteLow = 0.7f, silhouetteHigh = 0.95f;  // s_l, s_h (eq. 11)
  float toon = 3.0f;                                   // a (eq. 14)
  float ambient = 0.0f, diffuse = 0.0f;                // Phong k_a, k_d
  // PhongTerms::spec (k_s·x^shininess on [0, 1], linear between entries): the same specular
  // term as the built-in Phong outside the probe. Must outlive the style.
  const float* spec = nullptr;
};

// One sample inside the probe (eq. 10), as FocalProbe::shadeSample documents it.
[[nodiscard]] glm::vec4 shadeProbeSample(const ProbeStyle& style, const glm::vec4& rgba,
                                         const glm::vec3& gradient, const glm::vec3& smoothNormal,
                                         const glm::vec3& toEye, float d, float h);

// A ray as the probe sees it. Rays that miss the probe (or meet it only outside their stretch
// in the volume) keep tOut < tIn, so no sample is in the probe's chord.
struct ProbeRay {
  glm::vec3 origin{0.0f}, dir{0.0f};  // in the probe's frame: o + t·d at the ray's t
  float tIn = 0.0f, tOut = -1.0f;     // the chord through the probe (‖·‖pq ≤ 1)
  float h = 1.0f;                     // eq. 16's view-dependent transparency of the ray
  int first = 0;                      // the first sample taken (those in front are clipped)
};

// Hooks whose `probe` is set carry this probe's `samples` and `shade` too (the scalar march
// runs those); a packet march evaluates the same per sample from these fields.
struct NativeProbe {
  std::function<ProbeRay(const RaySamples&)> ray;
  // One sample of `ray` at voxel position `voxel`, parameter t, gradient (physical units per
  // world unit) and unit vector to the eye: the probe's styles inside it, the built-in Phong
  // outside. The scalar fallback of a packet's lanes.
  std::function<void(const ProbeRay& ray, const glm::vec3& voxel, float t,
                     const glm::vec3& gradient, const glm::vec3& toEye, glm::vec4& rgba)>
      shade;
  float p = 2.0f, q = 2.0f;           // eq. 6–7
  float rho = 0.55f, expBeta = 0.0f;  // eq. 8–9: plateau, e^β
  ProbeStyle style;
  glm::mat3 normalToWorld{1.0f};  // voxel-space differences to world directions (eq. 13's n̂)
};

}  // namespace dc::volume
