// The ray caster's inner loop (internal to raycaster.cpp): one ray through the volume,
// templated on the stored type, the compositing mode and whether hooks are present, so the
// default path has no indirect calls. Runtime flags (shading, pre-classification) are loop
// invariant and predicted.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

#include "volume/depth_cues.h"
#include "volume/empty_space.h"
#include "volume/raycaster.h"
#include "volume/sampler.h"
#include "volume/shading.h"
#include "volume/tf_table.h"

namespace dc::detail {

// Everything a ray needs that is the same for the whole image.
struct MarchSetup {
  const TfTable* table;
  const MinMaxGrid* grid;
  const std::uint8_t* visible;  // per cell for DVR/additive; null: no skipping
  bool skipExtremes;            // MIP/MinIP may skip cells that cannot beat the running extreme
  bool invertExtremes;          // value slope < 0: the stored extreme is the opposite one
  bool shading;
  bool pre;
  float dt;            // world units
  float stepRatio;     // Δs/Δs₀
  float termination;   // DVR stop opacity
  float additiveNorm;  // Δs / D
  glm::mat3 voxelFromWorldLinear;
  glm::mat3 gradientToWorld;  // transpose of voxelFromWorldLinear, times the value slope
  PhongTerms phong;
  const DepthCueShader* cue;
  const SampleHooks* hooks;
};

struct RayInput {
  glm::vec3 originVoxel;  // ray origin in voxel coordinates
  glm::vec3 dirVoxel;     // voxel units per world unit along the ray
  glm::vec3 originWorld, dirWorld;
  float tEnter, tExit;
  float depth0, depthSlope;  // camera depth = depth0 + t·depthSlope
  int px, py, thread;
};

struct MarchCounters {
  std::int64_t samples = 0, skippedCells = 0;
};

// α of a sample whose segment is w times the full step: 1 − (1 − α)^w on premultiplied RGBA.
DC_HOT_INLINE glm::vec4 scaleSegment(const glm::vec4& rgba, float w) {
  if (w == 1.0f || rgba.a <= 0.0f) return rgba;
  if (rgba.a >= 1.0f) return w > 0.0f ? rgba : glm::vec4(0.0f);
  const float a = -std::expm1(w * std::log1p(-rgba.a));
  return rgba * (a / rgba.a);
}

template <class T, CompositeMode kMode, bool kHooked>
class RayMarch {
 public:
  RayMarch(const MarchSetup& s, const VoxelSampler<T>& sampler) : s_(s), v_(sampler) {}

  // Premultiplied RGBA of one ray, before the background.
  glm::vec4 run(const RayInput& r, MarchCounters& n) const {
    if constexpr (kMode == CompositeMode::kMip || kMode == CompositeMode::kMinip) {
      const bool wantMax = (kMode == CompositeMode::kMip) != s_.invertExtremes;
      return wantMax ? extreme<true>(r, n) : extreme<false>(r, n);
    } else {
      return integrate(r, n);
    }
  }

 private:
  // First sample index k with tEnter + (k + ½)·dt ≥ t, clamped to [0, full] (no floor/ceil
  // calls: without SSE4.1 they are library calls).
  DC_HOT_INLINE static int firstSampleAt(float t, const RayInput& r, float dt, int full) {
    const float x = (t - r.tEnter) / dt - 0.5f;
    if (!(x > 0.0f)) return 0;
    if (x >= static_cast<float>(full)) return full;
    const int i = static_cast<int>(x);
    return static_cast<float>(i) < x ? i + 1 : i;
  }

  // ⌈len/dt⌉, at least 1: the samples of a ray crossing len (the last one partial).
  DC_HOT_INLINE static int samplesFor(float len, float dt) {
    const float x = len / dt;
    if (!(x > 1.0f)) return 1;
    const int i = static_cast<int>(x);
    return static_cast<float>(i) < x ? i + 1 : i;
  }

  // Walks the macro-cells the ray crosses (3D DDA, Amanatides–Woo) and calls
  // visit(cell, kBegin, kEnd) for the samples [kBegin, kEnd) inside each; visit returns true
  // to stop. Samples are attributed to cells by their parameter, so rounding at a boundary
  // can only hand a sample to the neighbour, whose range overlaps by one voxel.
  template <class Visit>
  DC_HOT_INLINE void walkCells(const RayInput& r, int full, Visit&& visit) const {
    const glm::ivec3 nc = s_.grid->cells();
    const float dt = s_.dt;
    const glm::vec3 p0 = r.originVoxel + r.dirVoxel * (r.tEnter + 0.5f * dt);
    constexpr float kInf = std::numeric_limits<float>::infinity();
    constexpr float kCell = static_cast<float>(MinMaxGrid::kCell);
    int c[3], stepC[3];
    float tNext[3], tDelta[3];
    for (int a = 0; a < 3; ++a) {
      const float x = p0[a] * (1.0f / kCell);
      c[a] = std::clamp(x > 0.0f ? static_cast<int>(x) : 0, 0, nc[a] - 1);
      const float d = r.dirVoxel[a];
      if (d > 0.0f) {
        stepC[a] = 1;
        tDelta[a] = kCell / d;
        tNext[a] =
            c[a] < nc[a] - 1 ? (static_cast<float>(c[a] + 1) * kCell - r.originVoxel[a]) / d : kInf;
      } else if (d < 0.0f) {
        stepC[a] = -1;
        tDelta[a] = -kCell / d;
        tNext[a] = c[a] > 0 ? (static_cast<float>(c[a]) * kCell - r.originVoxel[a]) / d : kInf;
      } else {
        stepC[a] = 0;
        tDelta[a] = kInf;
        tNext[a] = kInf;
      }
    }
    const int strides[3] = {1, nc.x, nc.x * nc.y};
    int cell = c[0] + strides[1] * c[1] + strides[2] * c[2];
    int k = 0;
    while (k < full) {
      const int a =
          tNext[0] <= tNext[1] ? (tNext[0] <= tNext[2] ? 0 : 2) : (tNext[1] <= tNext[2] ? 1 : 2);
      const int kEnd = tNext[a] == kInf ? full : firstSampleAt(tNext[a], r, dt, full);
      if (kEnd > k) {
        if (visit(cell, k, kEnd)) return;
        k = kEnd;
      }
      if (tNext[a] == kInf) return;
      c[a] += stepC[a];
      cell += stepC[a] * strides[a];
      const bool last = stepC[a] > 0 ? c[a] >= nc[a] - 1 : c[a] <= 0;
      tNext[a] = last ? kInf : tNext[a] + tDelta[a];
    }
  }

  // Classified sample (premultiplied, step-corrected for DVR, reference otherwise).
  DC_HOT_INLINE glm::vec4 classify(const glm::vec3& p, float& stored) const {
    const auto c = v_.corners(p);
    stored = VoxelSampler<T>::blend(c);
    constexpr bool kDvr = kMode == CompositeMode::kDvr;
    if (!s_.pre) {
      const float i = s_.table->indexOfStored(stored);
      return kDvr ? s_.table->corrected(i) : s_.table->reference(i);
    }
    glm::vec4 q[8];  // seed 004 §5.2.3 pre-classification: classify voxels, interpolate colour
    for (int k = 0; k < 8; ++k) q[k] = s_.table->reference(s_.table->indexOfStored(c.v[k]));
    const glm::vec4 a = glm::mix(q[0], q[1], c.fx), b = glm::mix(q[2], q[3], c.fx);
    const glm::vec4 d = glm::mix(q[4], q[5], c.fx), e = glm::mix(q[6], q[7], c.fx);
    const glm::vec4 ref = glm::mix(glm::mix(a, b, c.fy), glm::mix(d, e, c.fy), c.fz);
    return kDvr ? scaleSegment(ref, s_.stepRatio) : ref;
  }

  SampleContext context(const RayInput& r, const glm::vec3& p, float t, float stored, float frac,
                        float transmittance) const {
    return {p,
            r.originWorld + r.dirWorld * t,
            t,
            r.depth0 + t * r.depthSlope,
            s_.table->physical(stored),
            frac,
            transmittance,
            r.px,
            r.py,
            r.thread};
  }

  // Classification hooks, shading and the depth cue on one classified sample.
  DC_HOT_INLINE glm::vec4 finish(const RayInput& r, const glm::vec3& p, float t, float stored,
                                 float frac, float transmittance, glm::vec4 rgba) const {
    [[maybe_unused]] SampleContext ctx{};
    if constexpr (kHooked) {
      ctx = context(r, p, t, stored, frac, transmittance);
      if (s_.hooks->classify) s_.hooks->classify(ctx, rgba);
      if (s_.hooks->weight) {
        const float w = std::max(0.0f, s_.hooks->weight(ctx));
        if constexpr (kMode == CompositeMode::kDvr) {
          rgba = scaleSegment(rgba, w);
        } else {
          rgba *= w;
        }
      }
    }
    if (!(rgba.a > 0.0f) && !(kHooked && s_.hooks->needsGradient)) return glm::vec4(0.0f);
    bool shaded = false;
    if constexpr (kHooked) {
      if (s_.hooks->shade && (s_.shading || s_.hooks->needsGradient)) {
        s_.hooks->shade(ctx, s_.gradientToWorld * v_.gradient(p), rgba);
        shaded = true;
      }
    }
    if (s_.shading && !shaded)
      rgba = s_.phong.apply(rgba, s_.gradientToWorld * v_.gradient(p), -r.dirWorld);
    return s_.cue->apply(rgba, r.depth0 + t * r.depthSlope);
  }

  // DVR (front-to-back, seed 004 eq. 3–4) and weighted additive projection along one ray.
  glm::vec4 integrate(const RayInput& r, MarchCounters& n) const {
    constexpr bool kDvr = kMode == CompositeMode::kDvr;
    const float dt = s_.dt, len = r.tExit - r.tEnter;
    const int count = samplesFor(len, dt);
    const int full = count - 1;  // samples with a whole segment; the last one is partial
    const float lastFrac = std::clamp((len - static_cast<float>(full) * dt) / dt, 0.0f, 1.0f);
    glm::vec4 acc(0.0f);
    bool done = false;
    // One sample at parameter t whose segment is frac of a step; returns true to stop.
    auto step = [&](float t, float frac) DC_HOT_INLINE_LAMBDA {
      const glm::vec3 p = r.originVoxel + r.dirVoxel * t;
      float stored;
      glm::vec4 rgba = classify(p, stored);
      ++n.samples;
      if (frac != 1.0f) rgba = kDvr ? scaleSegment(rgba, frac) : rgba * frac;
      if (!kHooked && !(rgba.a > 0.0f)) return false;
      rgba = finish(r, p, t, stored, frac, 1.0f - acc.a, rgba);
      if constexpr (kDvr) {
        acc += (1.0f - acc.a) * rgba;
      } else {
        acc += rgba;
      }
      if constexpr (kHooked) {
        if (s_.hooks->composited)
          s_.hooks->composited(context(r, p, t, stored, frac, 1.0f - acc.a), rgba, acc);
      }
      return kDvr && acc.a >= s_.termination;
    };
    const auto run = [&](int kBegin, int kEnd) DC_HOT_INLINE_LAMBDA {
      for (int k = kBegin; k < kEnd; ++k) {
        if (step(r.tEnter + (static_cast<float>(k) + 0.5f) * dt, 1.0f)) return true;
      }
      return false;
    };
    if (s_.visible) {
      walkCells(r, full, [&](int cell, int kBegin, int kEnd) DC_HOT_INLINE_LAMBDA {
        if (!s_.visible[cell]) {
          ++n.skippedCells;
          return false;
        }
        return done = run(kBegin, kEnd);
      });
    } else {
      done = run(0, full);
    }
    if (!done && lastFrac > 0.0f)
      step(r.tEnter + (static_cast<float>(full) + 0.5f * lastFrac) * dt, lastFrac);
    if constexpr (!kDvr) acc = glm::min(acc * s_.additiveNorm, glm::vec4(1.0f));
    return acc;
  }

  // MIP (kMax) or MinIP: the extreme stored value along the ray, classified afterwards.
  template <bool kMax>
  glm::vec4 extreme(const RayInput& r, MarchCounters& n) const {
    const float dt = s_.dt, len = r.tExit - r.tEnter;
    const int count = samplesFor(len, dt);
    const int full = count - 1;
    const float lastFrac = std::clamp((len - static_cast<float>(full) * dt) / dt, 0.0f, 1.0f);
    float best =
        kMax ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    float bestT = r.tEnter;
    auto take = [&](float t) DC_HOT_INLINE_LAMBDA {
      const float s = v_.sample(r.originVoxel + r.dirVoxel * t);
      ++n.samples;
      if (kMax ? s > best : s < best) {
        best = s;
        bestT = t;
      }
    };
    if (s_.skipExtremes) {
      walkCells(r, full, [&](int cell, int kBegin, int kEnd) DC_HOT_INLINE_LAMBDA {
        if (kMax ? s_.grid->maxAt(cell) <= best : s_.grid->minAt(cell) >= best) {
          ++n.skippedCells;
          return false;
        }
        for (int k = kBegin; k < kEnd; ++k) take(r.tEnter + (static_cast<float>(k) + 0.5f) * dt);
        return false;
      });
    } else {
      for (int k = 0; k < full; ++k) take(r.tEnter + (static_cast<float>(k) + 0.5f) * dt);
    }
    if (lastFrac > 0.0f) take(r.tEnter + (static_cast<float>(full) + 0.5f * lastFrac) * dt);
    if (!std::isfinite(best)) return glm::vec4(0.0f);
    const glm::vec3 p = r.originVoxel + r.dirVoxel * bestT;
    float stored;
    glm::vec4 rgba = classify(p, stored);
    rgba = finish(r, p, bestT, stored, 1.0f, 1.0f, rgba);
    if constexpr (kHooked) {
      if (s_.hooks->composited)
        s_.hooks->composited(context(r, p, bestT, stored, 1.0f, 1.0f), rgba, rgba);
    }
    return rgba;
  }

  const MarchSetup& s_;
  const VoxelSampler<T>& v_;
};

}  // namespace dc::detail
