// The ray caster's inner loop (internal to raycaster.cpp): one ray through the volume,
// templated on the stored type, the compositing mode and whether hooks are present, so the
// default path has no indirect calls. Runtime flags (shading, pre-classification) are loop
// invariant and predicted.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include <glm/glm.hpp>

#include "volume/depth_cues.h"
#include "volume/empty_space.h"
#include "volume/raycaster.h"
#include "volume/sampler.h"
#include "volume/shading.h"
#include "volume/tf_table.h"

namespace dc::volume::detail {

// Everything a ray needs that is the same for the whole image.
struct MarchSetup {
  const TfTable* table;
  const MinMaxGrid* grid;
  const std::uint8_t* visible;  // per cell for DVR/additive; null: no skipping
  // Per cell, MinMaxGrid::emptyDistance of `visible` (the packet march's block jumps); null
  // where visible is.
  const std::uint8_t* distance;
  bool skipExtremes;    // MIP/MinIP may skip cells that cannot beat the running extreme
  bool invertExtremes;  // value slope < 0: the stored extreme is the opposite one
  bool shading;
  bool pre;
  float dt;  // world units
  float invDt;
  float stepRatio;     // Δs/Δs₀
  float termination;   // DVR stop opacity
  float additiveNorm;  // Δs / D
  // Cells whose samples (and their gradient stencils) stay inside the grid: the unclamped
  // fast path applies there.
  glm::ivec3 interiorLo, interiorHi;
  glm::mat3 voxelFromWorldLinear;
  glm::mat3 gradientToWorld;  // transpose of voxelFromWorldLinear, times the value slope
  PhongTerms phong;
  const DepthCueShader* cue;
  const SampleHooks* hooks;
  // Seed 001's probe for the packet march (hooks->probe where the packet takes it), else null.
  const NativeProbe* probe = nullptr;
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
  std::int64_t samples = 0, skippedCells = 0, packetRays = 0;
};

// α of a sample whose segment is w times the full step: 1 − (1 − α)^w on premultiplied RGBA.
DC_HOT_INLINE glm::vec4 scaleSegment(const glm::vec4& rgba, float w) {
  if (w == 1.0f || rgba.a <= 0.0f) return rgba;
  if (rgba.a >= 1.0f) return w > 0.0f ? rgba : glm::vec4(0.0f);
  const float a = -std::expm1(w * std::log1p(-rgba.a));
  return rgba * (a / rgba.a);
}

// Whether a sample interpolated from stored values is inside the data: a non-finite voxel
// (float volumes) poisons every sample that reads it (NaN propagates through the blend even
// at weight 0; inf − inf is NaN), and such samples contribute nothing (README, "Volumes").
template <class T>
DC_HOT_INLINE bool finiteSample(float stored) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(stored);
  } else {
    return true;
  }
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
  DC_HOT_INLINE int firstSampleAt(float t, const RayInput& r, int full) const {
    const float x = (t - r.tEnter) * s_.invDt - 0.5f;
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

  // Walks the macro-cells the ray crosses (3D DDA, Amanatides–Woo). Cells for which
  // skip(cell) holds cost a few operations; for the others visit(cell, kBegin, kEnd, interior)
  // gets the samples [kBegin, kEnd) inside (interior: the cell lies in interiorLo..Hi) and
  // returns true to stop. Samples are attributed to cells
  // by their parameter, so rounding at a boundary can only hand a sample to the neighbour,
  // whose value range overlaps by one voxel.
  template <class Skip, class Visit>
  DC_HOT_INLINE void walkCells(const RayInput& r, int full, Skip&& skip, Visit&& visit) const {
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
      stepC[a] = d > 0.0f ? 1 : (d < 0.0f ? -1 : 0);
      tDelta[a] = stepC[a] != 0 ? kCell / std::abs(d) : kInf;
      const bool last = stepC[a] > 0 ? c[a] >= nc[a] - 1 : c[a] <= 0;
      const float bound = static_cast<float>(stepC[a] > 0 ? c[a] + 1 : c[a]) * kCell;
      tNext[a] = stepC[a] == 0 || last ? kInf : (bound - r.originVoxel[a]) / d;
    }
    const int strides[3] = {1, nc.x, nc.x * nc.y};
    int cell = c[0] + strides[1] * c[1] + strides[2] * c[2];
    const float tLast = r.tEnter + (static_cast<float>(full) - 0.5f) * dt;  // last full sample
    float tStart = -kInf;  // where the ray entered the current cell
    int k = 0;
    for (;;) {
      const int a =
          tNext[0] <= tNext[1] ? (tNext[0] <= tNext[2] ? 0 : 2) : (tNext[1] <= tNext[2] ? 1 : 2);
      const float tEnd = tNext[a];
      if (!skip(cell)) {
        const int kBegin = std::max(k, firstSampleAt(tStart, r, full));
        const int kEnd = tEnd == kInf ? full : firstSampleAt(tEnd, r, full);
        const bool interior = c[0] >= s_.interiorLo.x && c[0] <= s_.interiorHi.x &&
                              c[1] >= s_.interiorLo.y && c[1] <= s_.interiorHi.y &&
                              c[2] >= s_.interiorLo.z && c[2] <= s_.interiorHi.z;
        if (kEnd > kBegin && visit(cell, kBegin, kEnd, interior)) return;
        k = std::max(k, kEnd);
      }
      if (!(tEnd <= tLast)) return;  // no full sample lies beyond this cell (or tEnd = ∞)
      c[a] += stepC[a];
      cell += stepC[a] * strides[a];
      const bool last = stepC[a] > 0 ? c[a] >= nc[a] - 1 : c[a] <= 0;
      tNext[a] = last ? kInf : tEnd + tDelta[a];
      tStart = tEnd;
    }
  }

  // Classified sample (premultiplied, step-corrected for DVR, reference otherwise).
  template <bool kInterior = false>
  DC_HOT_INLINE glm::vec4 classify(const glm::vec3& p, float& stored) const {
    const auto c = kInterior ? v_.cornersInterior(p) : v_.corners(p);
    stored = VoxelSampler<T>::blend(c);
    if (!finiteSample<T>(stored)) return glm::vec4(0.0f);  // never index the table with NaN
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

  template <bool kInterior>
  DC_HOT_INLINE glm::vec3 gradient(const glm::vec3& p) const {
    return kInterior ? v_.gradientInterior(p) : v_.gradient(p);
  }

  SampleContext context(const RayInput& r, const glm::vec3& p, float t, float stored, float frac,
                        float transmittance, int index) const {
    return {p,
            r.originWorld + r.dirWorld * t,
            t,
            r.depth0 + t * r.depthSlope,
            s_.table->physical(stored),
            frac,
            transmittance,
            r.px,
            r.py,
            r.thread,
            index};
  }

  // Classification hooks, shading and the depth cue on one classified sample.
  template <bool kInterior = false>
  DC_HOT_INLINE glm::vec4 finish(const RayInput& r, const glm::vec3& p, float t, float stored,
                                 float frac, float transmittance, glm::vec4 rgba, int index) const {
    [[maybe_unused]] SampleContext ctx{};
    if constexpr (kHooked) {
      ctx = context(r, p, t, stored, frac, transmittance, index);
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
        s_.hooks->shade(ctx, s_.gradientToWorld * gradient<kInterior>(p), rgba);
        shaded = true;
      }
    }
    if (s_.shading && !shaded)
      rgba = s_.phong.apply(rgba, s_.gradientToWorld * gradient<kInterior>(p), -r.dirWorld);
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
    int first = 0, last = count;  // the samples taken (SampleHooks::samples)
    if constexpr (kHooked) {
      if (s_.hooks->samples) {
        const auto span = s_.hooks->samples(
            {r.originWorld, r.dirWorld, r.tEnter, r.tExit, dt, count, r.px, r.py, r.thread});
        first = std::clamp(span.first, 0, count);
        last = std::clamp(span.second, first, count);
        if (first == last) return acc;
      }
    }
    [[maybe_unused]] const bool stopEarly = !(kHooked && s_.hooks->wholeRay);
    // One sample at parameter t whose segment is frac of a step; returns true to stop.
    auto step = [&]<bool kIn>(const glm::vec3& p, float t, float frac, int k) DC_HOT_INLINE_LAMBDA {
      float stored;
      glm::vec4 rgba = classify<kIn>(p, stored);
      ++n.samples;
      if (!finiteSample<T>(stored)) return false;
      if (frac != 1.0f) rgba = kDvr ? scaleSegment(rgba, frac) : rgba * frac;
      if (!kHooked && !(rgba.a > 0.0f)) return false;
      rgba = finish<kIn>(r, p, t, stored, frac, 1.0f - acc.a, rgba, k);
      if constexpr (kDvr) {
        acc += (1.0f - acc.a) * rgba;
      } else {
        acc += rgba;
      }
      if constexpr (kHooked) {
        // Additive: the sum so far weighted Δs/D as the ray's result will be (a front layer
        // in front of the cursor is then what the image shows of that stretch).
        if (s_.hooks->composited)
          s_.hooks->composited(context(r, p, t, stored, frac, 1.0f - acc.a, k), rgba,
                               kDvr ? acc : acc * s_.additiveNorm);
      }
      return kDvr && stopEarly && acc.a >= s_.termination;
    };
    // Samples [kBegin, kEnd), each placed from its index (not stepped), so the packet march
    // (ray_packet.h) places its samples bit for bit where this one does.
    const auto run = [&]<bool kIn>(int kBegin, int kEnd) DC_HOT_INLINE_LAMBDA {
      for (int k = kBegin; k < kEnd; ++k) {
        const float t = r.tEnter + (static_cast<float>(k) + 0.5f) * dt;
        if (step.template operator()<kIn>(r.originVoxel + r.dirVoxel * t, t, 1.0f, k)) return true;
      }
      return false;
    };
    // Without skipping the walk still runs: it re-anchors the stepped position at each cell
    // and picks the unclamped path for interior cells.
    walkCells(
        r, full,
        [&](int cell) DC_HOT_INLINE_LAMBDA {
          const bool empty = s_.visible && !s_.visible[cell];
          n.skippedCells += empty ? 1 : 0;
          return empty;
        },
        [&](int, int kBegin, int kEnd, bool interior) DC_HOT_INLINE_LAMBDA {
          if constexpr (kHooked) {
            if (kBegin >= last) return true;  // past the span: nothing more to take
            kBegin = std::max(kBegin, first);
            kEnd = std::min(kEnd, last);
            if (kBegin >= kEnd) return false;
          }
          return done = interior ? run.template operator()<true>(kBegin, kEnd)
                                 : run.template operator()<false>(kBegin, kEnd);
        });
    if (!done && lastFrac > 0.0f && full >= first && full < last) {
      const float t = r.tEnter + (static_cast<float>(full) + 0.5f * lastFrac) * dt;
      step.template operator()<false>(r.originVoxel + r.dirVoxel * t, t, lastFrac, full);
    }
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
      if (!finiteSample<T>(s)) return;
      if (kMax ? s > best : s < best) {
        best = s;
        bestT = t;
      }
    };
    if (s_.skipExtremes) {
      walkCells(
          r, full,
          [&](int cell) DC_HOT_INLINE_LAMBDA {
            const bool beaten = kMax ? s_.grid->maxAt(cell) <= best : s_.grid->minAt(cell) >= best;
            n.skippedCells += beaten ? 1 : 0;
            return beaten;
          },
          [&](int, int kBegin, int kEnd, bool) DC_HOT_INLINE_LAMBDA {
            for (int k = kBegin; k < kEnd; ++k)
              take(r.tEnter + (static_cast<float>(k) + 0.5f) * dt);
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
    rgba = finish(r, p, bestT, stored, 1.0f, 1.0f, rgba, -1);
    if constexpr (kHooked) {
      if (s_.hooks->composited)
        s_.hooks->composited(context(r, p, bestT, stored, 1.0f, 1.0f, -1), rgba, rgba);
    }
    return rgba;
  }

  const MarchSetup& s_;
  const VoxelSampler<T>& v_;
};

}  // namespace dc::volume::detail
