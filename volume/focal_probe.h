// Seed 001's context-preserving focal probe on the CPU ray caster's hooks: a superquadric
// probe (eq. 6–7, volume/superquadric.h), the focus fraction d_i with plateau ρ and Schlick's
// rational g_β (eq. 8–9, DESIGN.md's reading), the focus style (gradient weight eq. 1–2,
// silhouette darkening eq. 11–12, relief/toon shading with the locally adjusted light
// eq. 13–14), the context style (Phong λ eq. 5, view-dependent transparency h eq. 15–16 as
// DESIGN.md reads it) blended by eq. 10, and the samples in front of the probe clipped.
// Outside the probe the render is shaded DVR, so only the probe's screen footprint changes.
#pragma once

#include <memory>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/probe_shading.h"
#include "volume/raycaster.h"
#include "volume/render_settings.h"
#include "volume/shading.h"
#include "volume/superquadric.h"
#include "volume/volume.h"

namespace dc::volume {

// What a user sets; defaults are the paper's (§4).
struct ProbeParams {
  glm::dvec3 centre{0.5, 0.5, 0.5};   // in the unit cube of the volume's bounding box
  glm::dvec3 size{0.25, 0.25, 0.25};  // half-axes as fractions of the box's largest edge
  glm::dvec3 rotationDeg{0, 0, 0};    // about the world's x, then y, then z axis
  double p = 2.0, q = 2.0;            // eq. 6–7 (2, 2: a sphere)
  double rho = 0.55, beta = -2.0;     // eq. 8–9: focus plateau, transition
  double gradientLow = 0.015, gradientHigh = 0.95;    // g_l, g_h (eq. 1)
  double silhouetteLow = 0.7, silhouetteHigh = 0.95;  // s_l, s_h (eq. 11)
  double toon = 3.0;                                  // a (eq. 14)
  bool operator==(const ProbeParams&) const = default;
};
// Ranges, bad ones named by their command-line options.
[[nodiscard]] Result<void> checkProbe(const ProbeParams& p);

// eq. 2, with a ≥ b a step at a.
[[nodiscard]] double smoothstep(double t, double a, double b);
// eq. 9 as DESIGN.md reads it: g_β(t) = t/(e^β·(1 − t) + t); g(0) = 0, g(1) = 1, β = 0 linear.
[[nodiscard]] double schlickGain(double t, double beta);
// eq. 8: d_i of a sample at pq-norm `norm` (1 on the plateau, 0 outside the probe).
[[nodiscard]] double focusFraction(double norm, double rho, double beta);
// eq. 16 (DESIGN.md): h of a ray whose smallest pq-norm is m, rising from 0 on rays through
// the focus (m ≤ ρ) to 1 at the probe's rim (m = 1), with the cone angles of a sphere of
// angular radius asin(k) seen from the eye (k = radius/distance; 0 for a parallel camera, 1
// with the eye inside the probe).
[[nodiscard]] double viewTransparency(double m, double rho, double k);

struct ProbeSampler;  // the smoothed normal's stencil, typed on the stored voxels

class FocalProbe {
 public:
  // The volume must outlive the probe; scans it once for the largest gradient magnitude.
  FocalProbe(const Volume& volume, const ProbeParams& p);
  // The same volume's probe with other parameters (moved, turned, scaled), reusing `other`'s
  // gradient scan and sampler: cheap enough to make per move.
  FocalProbe(const FocalProbe& other, const ProbeParams& p);

  [[nodiscard]] const ProbeParams& params() const { return p_; }
  [[nodiscard]] const Superquadric& shape() const { return shape_; }
  [[nodiscard]] double gradientMax() const { return gradientMax_; }

  // Hooks of a shaded DVR render through `camera` (each eye of a stereo pair its own) on a
  // RayCaster over the volume; settings must have shading on. They carry the probe natively
  // too (SampleHooks::probe), so the packet march renders it where the CPU has AVX2.
  [[nodiscard]] SampleHooks hooks(const Camera& camera, const RenderSettings& settings) const;
  // Pixels outside this rectangle (x0, y0, x1, y1) equal the plain shaded render's.
  [[nodiscard]] glm::ivec4 screenFootprint(const Camera& camera) const {
    return shape_.screenFootprint(camera);
  }

  // One sample inside the probe (eq. 10): the transfer function's premultiplied RGBA
  // (step-corrected), the gradient, the smoothed normal n̂ (any length), the unit vector
  // towards the eye, d_i and the ray's h. Opacity factors act on extinction, 1 − (1 − α)^f,
  // so the result does not depend on the step.
  [[nodiscard]] glm::vec4 shadeSample(const glm::vec4& rgba, const glm::vec3& gradient,
                                      const glm::vec3& smoothNormal, const glm::vec3& toEye,
                                      float d, float h, const RenderSettings& settings) const;

 private:
  [[nodiscard]] ProbeStyle style(const RenderSettings& settings, const PhongTerms& phong) const;

  const Volume& volume_;
  ProbeParams p_;
  Superquadric shape_;
  double gradientMax_ = 0.0;
  glm::mat3 normalToWorld_;  // voxel-space differences to world directions
  std::shared_ptr<const ProbeSampler> sampler_;
};

}  // namespace dc::volume
