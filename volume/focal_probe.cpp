#include "volume/focal_probe.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "volume/base/format.h"
#include "volume/base/parallel_for.h"
#include "volume/probe_shading.h"
#include "volume/sampler.h"
#include "volume/shading.h"

namespace dc::volume {
namespace {

glm::dmat3 rotationFromDeg(const glm::dvec3& deg) {
  const glm::dvec3 r = glm::radians(deg);
  const double cx = std::cos(r.x), sx = std::sin(r.x), cy = std::cos(r.y), sy = std::sin(r.y);
  const double cz = std::cos(r.z), sz = std::sin(r.z);
  const glm::dmat3 rx(1, 0, 0, 0, cx, sx, 0, -sx, cx);  // columns
  const glm::dmat3 ry(cy, 0, -sy, 0, 1, 0, sy, 0, cy);
  const glm::dmat3 rz(cz, sz, 0, -sz, cz, 0, 0, 0, 1);
  return rz * ry * rx;
}

Superquadric shapeFor(const Volume& v, const ProbeParams& p) {
  const auto box = v.worldBounds();
  const glm::dvec3 extent = box[1] - box[0];
  const double edge = std::max({extent.x, extent.y, extent.z, 1e-30});
  return Superquadric(box[0] + p.centre * extent, rotationFromDeg(p.rotationDeg), p.size * edge,
                      p.p, p.q);
}

// 1 − (1 − α)^f: an opacity factor on extinction, so that it composes with the step.
float scaleOpacity(float a, float f) {
  if (!(a > 0.0f)) return 0.0f;
  if (a >= 1.0f) return f > 0.0f ? 1.0f : 0.0f;
  return -std::expm1(f * std::log1p(-a));
}

// The largest |∇v| (physical value per world unit) by central differences on a lattice of at
// most ~2²¹ interior voxels (the exact maximum is one noisy voxel's; the lattice keeps the scan
// short on 500³ grids).
double largestGradient(const Volume& v, const glm::dmat3& toWorld) {
  const Dims& n = v.dims();
  if (n[0] < 3 && n[1] < 3 && n[2] < 3) return 0.0;
  const double count = static_cast<double>(v.voxelCount());
  const auto stride =
      static_cast<std::int64_t>(std::max(1.0, std::ceil(std::cbrt(count / 2097152.0))));
  double best = 0.0;
  const auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k, int a, int s) {
    std::int64_t c[3] = {i, j, k};
    c[a] = std::clamp<std::int64_t>(c[a] + s, 0, n[a] - 1);
    return v.valueAt(c[0], c[1], c[2]);
  };
  for (std::int64_t k = 0; k < n[2]; k += stride)
    for (std::int64_t j = 0; j < n[1]; j += stride)
      for (std::int64_t i = 0; i < n[0]; i += stride) {
        glm::dvec3 g(0.0);
        for (int a = 0; a < 3; ++a)
          if (n[a] >= 3) g[a] = 0.5 * (at(i, j, k, a, 1) - at(i, j, k, a, -1));
        const double len = glm::length(toWorld * g);
        if (std::isfinite(len)) best = std::max(best, len);
      }
  return best;
}

}  // namespace

struct ProbeSampler {
  virtual ~ProbeSampler() = default;
  // Central differences two voxels each way: the smoothed normal n̂ of eq. 13, in voxel space.
  [[nodiscard]] virtual glm::vec3 smoothNormal(const glm::vec3& voxel) const = 0;
};

namespace {
template <class T>
struct TypedSampler final : ProbeSampler {
  explicit TypedSampler(const Volume& v) : s(v) {}
  glm::vec3 smoothNormal(const glm::vec3& p) const override {
    constexpr float kReach = 2.0f;
    return {s.sample(p + glm::vec3(kReach, 0, 0)) - s.sample(p - glm::vec3(kReach, 0, 0)),
            s.sample(p + glm::vec3(0, kReach, 0)) - s.sample(p - glm::vec3(0, kReach, 0)),
            s.sample(p + glm::vec3(0, 0, kReach)) - s.sample(p - glm::vec3(0, 0, kReach))};
  }
  VoxelSampler<T> s;
};

std::shared_ptr<const ProbeSampler> makeSampler(const Volume& v) {
  switch (v.type()) {
    case ScalarType::kU8:
      return std::make_shared<TypedSampler<std::uint8_t>>(v);
    case ScalarType::kI16:
      return std::make_shared<TypedSampler<std::int16_t>>(v);
    case ScalarType::kU16:
      return std::make_shared<TypedSampler<std::uint16_t>>(v);
    case ScalarType::kF32:
      break;
  }
  return std::make_shared<TypedSampler<float>>(v);
}
}  // namespace

Result<void> checkProbe(const ProbeParams& p) {
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(p.centre[a]) || std::abs(p.centre[a]) > 10.0)
      return badUsage(
          "--probe-centre: each coordinate must lie in [-10, 10] (unit-cube coordinates)");
    if (!(p.size[a] >= 1e-6 && p.size[a] <= 100.0))
      return badUsage(strf(
          "--probe-size %g: must lie in [1e-6, 100] (fraction of the largest edge)", p.size[a]));
    if (!(std::abs(p.rotationDeg[a]) <= 360.0))
      return badUsage(
          strf("--probe-rotation %g: must lie in [-360, 360] degrees", p.rotationDeg[a]));
  }
  if (!(p.p >= 1.0 && p.p <= 1000.0)) return badUsage(strf("--p %g: must lie in [1, 1000]", p.p));
  if (!(p.q >= 1.0 && p.q <= 1000.0)) return badUsage(strf("--q %g: must lie in [1, 1000]", p.q));
  if (!(p.rho >= 0.0 && p.rho <= 1.0)) return badUsage(strf("--rho %g: must lie in [0, 1]", p.rho));
  if (!(p.beta >= -100.0 && p.beta <= 100.0))
    return badUsage(strf("--beta %g: must lie in [-100, 100]", p.beta));
  const auto pair = [](const char* what, double lo, double hi) -> Result<void> {
    if (!(lo >= 0.0 && hi <= 1.0 && lo < hi))
      return badUsage(strf("%s %g,%g: need 0 <= low < high <= 1", what, lo, hi));
    return {};
  };
  if (auto ok = pair("--probe-gradient", p.gradientLow, p.gradientHigh); !ok) return ok;
  if (auto ok = pair("--probe-silhouette", p.silhouetteLow, p.silhouetteHigh); !ok) return ok;
  if (!(p.toon >= 0.0 && p.toon <= 100.0))
    return badUsage(strf("--probe-toon %g: must lie in [0, 100]", p.toon));
  return {};
}

double smoothstep(double t, double a, double b) {
  if (!(b > a)) return t >= a ? 1.0 : 0.0;
  const double x = std::clamp((t - a) / (b - a), 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);  // seed 001 eq. 2
}

double schlickGain(double t, double beta) {
  t = std::clamp(t, 0.0, 1.0);
  // seed 001 eq. 9 (DESIGN.md): e^β with β ∈ [−100, 100] is finite and positive.
  return t / (std::exp(beta) * (1.0 - t) + t);
}

double focusFraction(double norm, double rho, double beta) {
  if (!(norm <= 1.0)) return 0.0;  // outside the probe (or NaN)
  if (norm <= rho) return 1.0;     // the plateau (ρ = 1: the whole probe)
  return 1.0 - schlickGain((norm - rho) / (1.0 - rho), beta);  // eq. 8; ρ < norm ≤ 1
}

double viewTransparency(double m, double rho, double k) {
  if (!(m > rho)) return 0.0;
  if (!(m < 1.0)) return 1.0;
  k = std::clamp(k, 0.0, 1.0);
  // (cos φ_f − cos θ)/(cos φ_f − cos φ_o) with sin θ = m·k, sin φ_f = ρ·k, sin φ_o = k, written
  // without the cancelling difference of cosines (k → 0 is the parallel camera's limit).
  const double a = std::sqrt(1.0 - rho * rho * k * k), b = std::sqrt(1.0 - m * m * k * k);
  const double c = std::sqrt(1.0 - k * k);
  return std::clamp((m * m - rho * rho) / (1.0 - rho * rho) * (a + c) / (a + b), 0.0, 1.0);
}

FocalProbe::FocalProbe(const Volume& volume, const ProbeParams& p)
    : volume_(volume), p_(p), shape_(shapeFor(volume, p)), sampler_(makeSampler(volume)) {
  const glm::dmat3 toWorld = glm::transpose(glm::inverse(glm::dmat3(volume.worldFromVoxel())));
  normalToWorld_ = glm::mat3(toWorld);
  gradientMax_ = largestGradient(volume, toWorld);
}

FocalProbe::FocalProbe(const FocalProbe& other, const ProbeParams& p)
    : volume_(other.volume_),
      p_(p),
      shape_(shapeFor(other.volume_, p)),
      gradientMax_(other.gradientMax_),
      normalToWorld_(other.normalToWorld_),
      sampler_(other.sampler_) {}

glm::vec4 shadeProbeSample(const ProbeStyle& st, const glm::vec4& rgba, const glm::vec3& gradient,
                           const glm::vec3& smoothNormal, const glm::vec3& toEye, float d,
                           float h) {
  const float alpha = rgba.a;
  if (!(alpha > 0.0f)) return glm::vec4(0.0f);
  const glm::vec3 colour = glm::vec3(rgba) / alpha;
  const float ka = st.ambient, kd = st.diffuse;
  const float len = glm::length(gradient);
  float lambda = 1.0f, diffuse = 1.0f, spec = 0.0f, s = 0.0f, r = 1.0f;
  if (len > st.epsilon && std::isfinite(len)) {  // no normal: unshaded, no silhouette (never NaN)
    const glm::vec3 g = gradient / len;
    const float gl = glm::dot(g, toEye);
    const float ndl = std::min(std::abs(gl), 1.0f);
    // PhongTerms::apply's specular term, so that the probe's rim meets the plain Phong outside.
    const float x = ndl * static_cast<float>(PhongTerms::kLut);
    const int i = static_cast<int>(x);
    spec = st.spec[i] + (st.spec[i + 1] - st.spec[i]) * (x - static_cast<float>(i));
    diffuse = ka + kd * ndl;
    lambda = diffuse + spec;  // eq. 5 with the headlight
    const double w = st.gradientMax > 0.0f
                         ? smoothstep(len / st.gradientMax, st.gradientLow, st.gradientHigh)
                         : 0.0;  // eq. 1
    s = static_cast<float>(w *
                           smoothstep(1.0 - ndl, st.silhouetteLow, st.silhouetteHigh));  // eq. 11
    // eq. 13–14: the light turned perpendicular to the smoothed normal; two-sided, so the
    // gradient faces the eye.
    const glm::vec3 gf = gl < 0.0f ? -g : g;
    float relief = 0.0f;
    const float nLen = glm::length(smoothNormal);
    if (nLen > 0.0f && std::isfinite(nLen)) {
      const glm::vec3 n = smoothNormal / nLen;
      const glm::vec3 lStar = toEye - n * glm::dot(n, toEye);
      const float lLen = glm::length(lStar);
      if (lLen > 1e-6f) relief = std::clamp(glm::dot(lStar / lLen, gf), 0.0f, 1.0f);
    }
    r = ka + kd * (ndl + st.toon * relief);
  }
  // eq. 12 (focus) and eq. 15 (context), colours straight and clamped to [0, 1].
  const glm::vec3 cFocus = glm::clamp((1.0f - s) * r * colour, 0.0f, 1.0f);
  const float aFocus = scaleOpacity(alpha, r);
  const glm::vec3 cContext = glm::clamp(colour * diffuse + spec, 0.0f, 1.0f);
  const float aContext = scaleOpacity(alpha, h * s * lambda);
  const float a = d * aFocus + (1.0f - d) * aContext;  // eq. 10
  const glm::vec3 c = d * cFocus + (1.0f - d) * cContext;
  return {c * a, a};
}

ProbeStyle FocalProbe::style(const RenderSettings& settings, const PhongTerms& phong) const {
  ProbeStyle st;
  st.gradientMax = static_cast<float>(gradientMax_);
  st.epsilon = static_cast<float>(settings.phong.gradientEpsilon) *
               static_cast<float>(std::max(gradientMax_, 1e-30));
  st.gradientLow = static_cast<float>(p_.gradientLow);
  st.gradientHigh = static_cast<float>(p_.gradientHigh);
  st.silhouetteLow = static_cast<float>(p_.silhouetteLow);
  st.silhouetteHigh = static_cast<float>(p_.silhouetteHigh);
  st.toon = static_cast<float>(p_.toon);
  st.ambient = static_cast<float>(settings.phong.ambient);
  st.diffuse = static_cast<float>(settings.phong.diffuse);
  st.spec = phong.spec.data();
  return st;
}

glm::vec4 FocalProbe::shadeSample(const glm::vec4& rgba, const glm::vec3& gradient,
                                  const glm::vec3& smoothNormal, const glm::vec3& toEye, float d,
                                  float h, const RenderSettings& settings) const {
  const PhongTerms phong = PhongTerms::from(settings.phong, 1.0);
  return shadeProbeSample(style(settings, phong), rgba, gradient, smoothNormal, toEye, d, h);
}

namespace {
// The probe's per-ray and per-sample state for both marches, and the Phong terms its style's
// specular table points into (never copied, so the pointer stays valid).
struct OwnedProbe final : NativeProbe {
  PhongTerms phong{};
};
}  // namespace

SampleHooks FocalProbe::hooks(const Camera& camera, const RenderSettings& settings) const {
  // k = sin φ_o of eq. 16: the probe as a sphere of its largest half-axis seen from the eye.
  double k = 0.0;
  if (!camera.isOrthographic()) {
    const double dist = glm::length(camera.eyeWorld() - glm::dvec3(shape_.centre()));
    k = dist > shape_.largestHalfAxis() ? shape_.largestHalfAxis() / dist : 1.0;
  }
  const auto spacing = volume_.spacing();
  const auto range = volume_.valueRange();
  auto probe = std::make_shared<OwnedProbe>();
  probe->phong = PhongTerms::from(settings.phong, std::max(range[1] - range[0], 1e-30) /
                                                      std::min({spacing.x, spacing.y, spacing.z}));
  probe->p = static_cast<float>(p_.p);
  probe->q = static_cast<float>(p_.q);
  probe->rho = static_cast<float>(p_.rho);
  probe->expBeta = static_cast<float>(std::exp(p_.beta));
  probe->style = style(settings, probe->phong);
  probe->normalToWorld = normalToWorld_;
  const Superquadric shape = shape_;
  const double rhoD = p_.rho;
  probe->ray = [shape, rhoD, k](const RaySamples& r) {
    ProbeRay s;
    s.origin = shape.probeFromWorld(r.originWorld);
    s.dir = shape.probeFromWorldDir(r.dirWorld);
    const auto c = shape.chord(s.origin, s.dir);
    // A probe wholly in front of or behind the ray's stretch in the volume changes nothing.
    if (!c || c->tIn > r.tExit || c->tOut < r.tEnter) return s;
    s.tIn = c->tIn;
    s.tOut = c->tOut;
    s.h = static_cast<float>(viewTransparency(c->mMin, rhoD, k));
    // Clipping (seed 001 §3.5): the samples in front of the probe are left out.
    if (c->tIn > r.tEnter) {
      int first = std::clamp(static_cast<int>((c->tIn - r.tEnter) / r.dt - 0.5f), 0, r.count);
      while (first > 0 && r.sampleT(first - 1) >= c->tIn) --first;
      while (first < r.count && r.sampleT(first) < c->tIn) ++first;
      s.first = first;
    }
    return s;
  };
  const OwnedProbe* self = probe.get();  // the lambda lives in *probe: no cycle of owners
  probe->shade = [this, self](const ProbeRay& s, const glm::vec3& voxel, float t,
                              const glm::vec3& gradient, const glm::vec3& toEye, glm::vec4& rgba) {
    if (t >= s.tIn && t <= s.tOut) {
      const float m = shape_.norm(s.origin + t * s.dir);
      if (m <= 1.0f) {
        float d = 1.0f;  // eq. 8–9
        if (m > self->rho) {
          const float u = (m - self->rho) / (1.0f - self->rho);
          d = 1.0f - u / (self->expBeta * (1.0f - u) + u);
        }
        const glm::vec3 n =
            d > 0.0f ? normalToWorld_ * sampler_->smoothNormal(voxel) : glm::vec3(0.0f);
        rgba = shadeProbeSample(self->style, rgba, gradient, n, toEye, d, s.h);
        return;
      }
    }
    rgba = self->phong.apply(rgba, gradient, toEye);  // outside the probe: the built-in Phong
  };
  struct alignas(64) RayState {
    ProbeRay ray;
    glm::vec3 toEye{0.0f};
  };
  auto rays = std::make_shared<std::vector<RayState>>(
      static_cast<std::size_t>(parallelWorkers(std::int64_t{1} << 40, settings.threads)));
  SampleHooks hooks;
  hooks.samples = [probe, rays](const RaySamples& r) -> std::pair<int, int> {
    RayState& s = (*rays)[static_cast<std::size_t>(r.thread)];
    s.ray = probe->ray(r);
    s.toEye = -r.dirWorld;
    return {s.ray.first, r.count};
  };
  hooks.shade = [probe, rays](const SampleContext& c, const glm::vec3& gradient, glm::vec4& rgba) {
    const RayState& s = (*rays)[static_cast<std::size_t>(c.thread)];
    probe->shade(s.ray, c.voxel, c.t, gradient, s.toEye, rgba);
  };
  hooks.probe = probe;
  return hooks;
}

}  // namespace dc::volume
