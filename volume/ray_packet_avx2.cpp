// The AVX2+FMA packet ray march (ray_packet.h). Every function defined here after the target
// pragma is compiled for AVX2+FMA and reached only through packetMarchAvx2, which checks the
// CPU first; the headers are included before the pragma, so their inline functions (shared
// with the scalar march in other translation units) stay baseline code.
// Lanes march independently: each has its own sample index k and jumps over empty cells on
// its own; interior samples (whose trilinear corners and gradient stencil lie inside the
// grid) are gathered in the vector registers, the few at the volume's rim and each ray's
// last, partial sample are taken lane by lane with the scalar march's own code.
#include "volume/ray_packet.h"

#include <immintrin.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "volume/probe_shading.h"
#include "volume/sampler.h"
#include "volume/shading.h"
#include "volume/tf_table.h"

namespace dc::volume::detail {

bool cpuHasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

}  // namespace dc::volume::detail

#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace dc::volume::detail {
namespace {

constexpr int kLanes = kPacketLanes;
using V = __m256;
using VI = __m256i;

// No FMA where the scalar march multiplies and adds (this file is built with
// -ffp-contract=off), so that both give the same bits.
inline V lerpV(V a, V b, V t) {
  return _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), t));
}
inline V mulAdd(V a, V b, V c) {
  return _mm256_add_ps(_mm256_mul_ps(a, b), c);
}
// glm's dot: (a.x·b.x + a.y·b.y) + a.z·b.z.
inline V dot3(V ax, V ay, V az, V bx, V by, V bz) {
  return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(ax, bx), _mm256_mul_ps(ay, by)),
                       _mm256_mul_ps(az, bz));
}

inline V set1(float x) {
  return _mm256_set1_ps(x);
}
inline V absV(V x) {
  return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), x);
}
inline V clampV(V x, V lo, V hi) {
  return _mm256_min_ps(_mm256_max_ps(x, lo), hi);
}
inline bool anyLane(V m) {
  return _mm256_movemask_ps(m) != 0;
}

// The coefficients of expV and logV are those of the Cephes Mathematical Library's
// single-precision expf and logf (S. L. Moshier, distributed free of charge from netlib), as
// J. Pommier's sse_mathfun (zlib licence) also uses them; the code here is ours.
// e^x for x ≤ 88 (Cephes' expf: Cody–Waite reduction by ln 2 and a degree-7 polynomial, within
// 2 ulp); arguments below −87.3 give 2^−126, not 0.
inline V expV(V x) {
  x = clampV(x, set1(-87.3365448f), set1(88.0f));
  const V fx = _mm256_floor_ps(mulAdd(x, set1(1.44269504088896341f), set1(0.5f)));
  x = _mm256_sub_ps(x, _mm256_mul_ps(fx, set1(0.693359375f)));
  x = _mm256_sub_ps(x, _mm256_mul_ps(fx, set1(-2.12194440e-4f)));
  const V z = _mm256_mul_ps(x, x);
  V y = set1(1.9875691500e-4f);
  y = mulAdd(y, x, set1(1.3981999507e-3f));
  y = mulAdd(y, x, set1(8.3334519073e-3f));
  y = mulAdd(y, x, set1(4.1665795894e-2f));
  y = mulAdd(y, x, set1(1.6666665459e-1f));
  y = mulAdd(y, x, set1(5.0000001201e-1f));
  y = mulAdd(y, z, _mm256_add_ps(x, set1(1.0f)));
  const VI e =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvttps_epi32(fx), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(y, _mm256_castsi256_ps(e));
}

// ln x for finite x > 0 (Cephes' logf: the mantissa in [√½, √2) and a degree-9 polynomial,
// within 2 ulp); x below the smallest normal float counts as it.
inline V logV(V x) {
  x = _mm256_max_ps(x, set1(std::numeric_limits<float>::min()));
  VI ix = _mm256_castps_si256(x);
  V e = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(ix, 23), _mm256_set1_epi32(126)));
  ix = _mm256_or_si256(_mm256_and_si256(ix, _mm256_set1_epi32(~0x7f800000)),
                       _mm256_set1_epi32(0x3f000000));
  x = _mm256_castsi256_ps(ix);  // in [½, 1)
  const V small = _mm256_cmp_ps(x, set1(0.707106781186547524f), _CMP_LT_OQ);
  e = _mm256_sub_ps(e, _mm256_and_ps(set1(1.0f), small));
  x = _mm256_add_ps(_mm256_sub_ps(x, set1(1.0f)), _mm256_and_ps(x, small));
  const V z = _mm256_mul_ps(x, x);
  V y = set1(7.0376836292e-2f);
  y = mulAdd(y, x, set1(-1.1514610310e-1f));
  y = mulAdd(y, x, set1(1.1676998740e-1f));
  y = mulAdd(y, x, set1(-1.2420140846e-1f));
  y = mulAdd(y, x, set1(1.4249322787e-1f));
  y = mulAdd(y, x, set1(-1.6668057665e-1f));
  y = mulAdd(y, x, set1(2.0000714765e-1f));
  y = mulAdd(y, x, set1(-2.4999993993e-1f));
  y = mulAdd(y, x, set1(3.3333331174e-1f));
  y = _mm256_mul_ps(_mm256_mul_ps(y, x), z);
  y = mulAdd(e, set1(-2.12194440e-4f), y);
  y = _mm256_sub_ps(y, _mm256_mul_ps(z, set1(0.5f)));
  return mulAdd(e, set1(0.693359375f), _mm256_add_ps(x, y));
}

// ln(1 + x) for x > −1, accurate for small x too: ln(u)·x/(u − 1) with u = 1 + x rounded
// (Goldberg's correction), x itself where u rounds to 1.
inline V log1pV(V x) {
  const V u = _mm256_add_ps(set1(1.0f), x);
  const V um1 = _mm256_sub_ps(u, set1(1.0f));
  const V r = _mm256_div_ps(_mm256_mul_ps(logV(u), x), um1);
  return _mm256_blendv_ps(r, x, _mm256_cmp_ps(um1, _mm256_setzero_ps(), _CMP_EQ_OQ));
}

// e^x − 1, accurate for small x too: the Taylor series to x⁸ where |x| < ½ (truncation below
// 1.4e−8 relative), e^x − 1 beyond (where |e^x − 1| > 0.39 has no cancellation).
inline V expm1V(V x) {
  V y = set1(1.0f / 40320.0f);
  for (const float c :
       {1.0f / 5040.0f, 1.0f / 720.0f, 1.0f / 120.0f, 1.0f / 24.0f, 1.0f / 6.0f, 0.5f, 1.0f})
    y = mulAdd(y, x, set1(c));
  const V series = _mm256_mul_ps(y, x);
  const V small = _mm256_cmp_ps(absV(x), set1(0.5f), _CMP_LT_OQ);
  if (_mm256_movemask_ps(small) == 0xFF) return series;
  return _mm256_blendv_ps(_mm256_sub_ps(expV(x), set1(1.0f)), series, small);
}

// pNorm2 (superquadric.h) in lanes: m·(1 + (lo/m)^p)^(1/p), so no power overflows.
inline V pNorm2V(V a, V b, float p) {
  a = absV(a);
  b = absV(b);
  const V m = _mm256_max_ps(a, b);
  const V lo = _mm256_div_ps(_mm256_min_ps(a, b), m);  // in [0, 1] where m > 0
  V r;
  if (p == 2.0f) {
    r = _mm256_mul_ps(m, _mm256_sqrt_ps(mulAdd(lo, lo, set1(1.0f))));
  } else if (p == 1.0f) {
    r = _mm256_mul_ps(m, _mm256_add_ps(set1(1.0f), lo));
  } else {
    const V pow = _mm256_and_ps(expV(_mm256_mul_ps(set1(p), logV(lo))),
                                _mm256_cmp_ps(lo, _mm256_setzero_ps(), _CMP_GT_OQ));
    r = _mm256_mul_ps(m, expV(_mm256_mul_ps(log1pV(pow), set1(1.0f / p))));
  }
  // 0, or inf/NaN passed on, as the scalar pNorm2.
  const V ok =
      _mm256_and_ps(_mm256_cmp_ps(m, _mm256_setzero_ps(), _CMP_GT_OQ),
                    _mm256_cmp_ps(m, set1(std::numeric_limits<float>::infinity()), _CMP_LT_OQ));
  return _mm256_blendv_ps(m, r, ok);
}

// 1 − (1 − α)^f for α > 0, f ≥ 0 (focal_probe.cpp's scaleOpacity) as −expm1(f·L), given
// L = log1p(−α) (one L serves several factors of the same α).
inline V scaleOpacityV(V a, V logTransparency, V f) {
  const V r = _mm256_sub_ps(_mm256_setzero_ps(), expm1V(_mm256_mul_ps(f, logTransparency)));
  const V whole = _mm256_and_ps(set1(1.0f), _mm256_cmp_ps(f, _mm256_setzero_ps(), _CMP_GT_OQ));
  return _mm256_blendv_ps(r, whole, _mm256_cmp_ps(a, set1(1.0f), _CMP_GE_OQ));
}
inline V logTransparencyV(V a) {
  // α ≥ 1 has no logarithm; scaleOpacityV answers those lanes without it.
  const V usable = _mm256_blendv_ps(a, set1(0.5f), _mm256_cmp_ps(a, set1(1.0f), _CMP_GE_OQ));
  return log1pV(_mm256_sub_ps(_mm256_setzero_ps(), usable));
}

// eq. 2 in lanes, a ≥ b a step at a (focal_probe.h's smoothstep).
inline V smoothstepV(V t, float a, float b) {
  if (!(b > a)) return _mm256_and_ps(set1(1.0f), _mm256_cmp_ps(t, set1(a), _CMP_GE_OQ));
  const V x = clampV(_mm256_div_ps(_mm256_sub_ps(t, set1(a)), set1(b - a)), _mm256_setzero_ps(),
                     set1(1.0f));
  return _mm256_mul_ps(_mm256_mul_ps(x, x), _mm256_sub_ps(set1(3.0f), _mm256_add_ps(x, x)));
}

// Loads of the stored type at element indices (32-bit): pairs (x, x + 1) and rows of four
// (x − 1 … x + 2), read as few 32-bit gathers as the type allows.
template <class T>
struct Gather;

template <>
struct Gather<std::uint8_t> {
  static void pair(const std::uint8_t* d, VI idx, V& lo, V& hi) {
    const VI g = _mm256_i32gather_epi32(reinterpret_cast<const int*>(d), idx, 1);
    const VI m = _mm256_set1_epi32(0xFF);
    lo = _mm256_cvtepi32_ps(_mm256_and_si256(g, m));
    hi = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(g, 8), m));
  }
  static void row4(const std::uint8_t* d, VI idx, V* v) {
    const VI g = _mm256_i32gather_epi32(reinterpret_cast<const int*>(d), idx, 1);
    const VI m = _mm256_set1_epi32(0xFF);
    v[0] = _mm256_cvtepi32_ps(_mm256_and_si256(g, m));
    v[1] = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(g, 8), m));
    v[2] = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(g, 16), m));
    v[3] = _mm256_cvtepi32_ps(_mm256_srli_epi32(g, 24));
  }
};

template <>
struct Gather<std::uint16_t> {
  static void pair(const std::uint16_t* d, VI idx, V& lo, V& hi) {
    const VI g = _mm256_i32gather_epi32(reinterpret_cast<const int*>(d), idx, 2);
    lo = _mm256_cvtepi32_ps(_mm256_and_si256(g, _mm256_set1_epi32(0xFFFF)));
    hi = _mm256_cvtepi32_ps(_mm256_srli_epi32(g, 16));
  }
  static void row4(const std::uint16_t* d, VI idx, V* v) {
    pair(d, idx, v[0], v[1]);
    pair(d, _mm256_add_epi32(idx, _mm256_set1_epi32(2)), v[2], v[3]);
  }
};

template <>
struct Gather<std::int16_t> {
  static void pair(const std::int16_t* d, VI idx, V& lo, V& hi) {
    const VI g = _mm256_i32gather_epi32(reinterpret_cast<const int*>(d), idx, 2);
    lo = _mm256_cvtepi32_ps(_mm256_srai_epi32(_mm256_slli_epi32(g, 16), 16));
    hi = _mm256_cvtepi32_ps(_mm256_srai_epi32(g, 16));
  }
  static void row4(const std::int16_t* d, VI idx, V* v) {
    pair(d, idx, v[0], v[1]);
    pair(d, _mm256_add_epi32(idx, _mm256_set1_epi32(2)), v[2], v[3]);
  }
};

template <>
struct Gather<float> {
  static void pair(const float* d, VI idx, V& lo, V& hi) {
    lo = _mm256_i32gather_ps(d, idx, 4);
    hi = _mm256_i32gather_ps(d, _mm256_add_epi32(idx, _mm256_set1_epi32(1)), 4);
  }
  static void row4(const float* d, VI idx, V* v) {
    for (int q = 0; q < 4; ++q)
      v[q] = _mm256_i32gather_ps(d, _mm256_add_epi32(idx, _mm256_set1_epi32(q)), 4);
  }
};

struct Vec3V {
  V x, y, z;
};

// The packet's rays in lanes, and what stays fixed for the image.
template <class T, CompositeMode kMode>
class Packet {
 public:
  static constexpr bool kDvr = kMode == CompositeMode::kDvr;
  static constexpr bool kExtremes = kMode == CompositeMode::kMip || kMode == CompositeMode::kMinip;

  Packet(const MarchSetup& s, const Volume& volume, const RayInput* rays, int n)
      : s_(s),
        v_(volume),
        data_(volume.voxels<T>().data()),
        rays_(rays),
        n_(n),
        probe_(kExtremes ? nullptr : s.probe) {
    const Dims& d = volume.dims();
    sy_ = static_cast<int>(d[0]);
    sz_ = static_cast<int>(d[0] * d[1]);
    for (int a = 0; a < 3; ++a) hiBound_[a] = static_cast<float>(d[a]) - 3.0f;
    alignas(32) float o[3][kLanes] = {}, dir[3][kLanes] = {}, dw[3][kLanes] = {}, te[kLanes] = {};
    for (int l = 0; l < kLanes; ++l) {
      const RayInput& r = rays[l < n ? l : 0];
      for (int a = 0; a < 3; ++a) {
        o[a][l] = r.originVoxel[a];
        dir[a][l] = r.dirVoxel[a];
        dw[a][l] = -r.dirWorld[a];
      }
      te[l] = r.tEnter;
      const float len = r.tExit - r.tEnter;
      const int count = samplesFor(len, s.dt);
      full_[l] = count - 1;
      lastFrac_[l] = std::clamp((len - static_cast<float>(full_[l]) * s.dt) / s.dt, 0.0f, 1.0f);
      k_[l] = 0;
      if (probe_ && l < n) {
        // The probe's samples hook: its chord, h and clipping, once per ray.
        probeRay_[l] = probe_->ray(
            {r.originWorld, r.dirWorld, r.tEnter, r.tExit, s.dt, count, r.px, r.py, r.thread});
        first_[l] = std::clamp(probeRay_[l].first, 0, count);
        k_[l] = first_[l];
      }
    }
    if (probe_) {
      alignas(32) float po[3][kLanes], pd[3][kLanes], tIn[kLanes], tOut[kLanes], h[kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const ProbeRay& pr = probeRay_[l];  // lanes past n: no chord (tOut < tIn)
        for (int a = 0; a < 3; ++a) {
          po[a][l] = pr.origin[a];
          pd[a][l] = pr.dir[a];
        }
        tIn[l] = pr.tIn;
        tOut[l] = pr.tOut;
        h[l] = pr.h;
      }
      po_ = {_mm256_load_ps(po[0]), _mm256_load_ps(po[1]), _mm256_load_ps(po[2])};
      pd_ = {_mm256_load_ps(pd[0]), _mm256_load_ps(pd[1]), _mm256_load_ps(pd[2])};
      tIn_ = _mm256_load_ps(tIn);
      tOut_ = _mm256_load_ps(tOut);
      h_ = _mm256_load_ps(h);
    }
    o_ = {_mm256_load_ps(o[0]), _mm256_load_ps(o[1]), _mm256_load_ps(o[2])};
    d_ = {_mm256_load_ps(dir[0]), _mm256_load_ps(dir[1]), _mm256_load_ps(dir[2])};
    toEye_ = {_mm256_load_ps(dw[0]), _mm256_load_ps(dw[1]), _mm256_load_ps(dw[2])};
    tEnter_ = _mm256_load_ps(te);
  }

  void run(glm::vec4* out, MarchCounters& counters) {
    if constexpr (kExtremes) {
      const bool wantMax = (kMode == CompositeMode::kMip) != s_.invertExtremes;
      if (wantMax) {
        extreme<true>(out, counters);
      } else {
        extreme<false>(out, counters);
      }
    } else {
      integrate(out, counters);
    }
  }

 private:
  // RayMarch::samplesFor: ⌈len/dt⌉, at least 1.
  static int samplesFor(float len, float dt) {
    const float x = len / dt;
    if (!(x > 1.0f)) return 1;
    const int i = static_cast<int>(x);
    return static_cast<float>(i) < x ? i + 1 : i;
  }

  [[nodiscard]] float sampleT(int l, int k) const {
    return rays_[l].tEnter + (static_cast<float>(k) + 0.5f) * s_.dt;
  }
  [[nodiscard]] float lastT(int l) const {
    return rays_[l].tEnter + (static_cast<float>(full_[l]) + 0.5f * lastFrac_[l]) * s_.dt;
  }

  // One DVR/additive sample on one lane, as RayMarch::step computes it (classify, segment
  // scaling, shading, depth cue), before compositing; `finite` false for a non-finite sample.
  glm::vec4 laneSample(int l, float t, float frac) const {
    const RayInput& r = rays_[l];
    const glm::vec3 p = r.originVoxel + r.dirVoxel * t;
    const float stored = VoxelSampler<T>::blend(v_.corners(p));
    if (!finiteSample<T>(stored)) return glm::vec4(0.0f);
    const float i = s_.table->indexOfStored(stored);
    glm::vec4 rgba = kDvr ? s_.table->corrected(i) : s_.table->reference(i);
    if (frac != 1.0f) rgba = kDvr ? scaleSegment(rgba, frac) : rgba * frac;
    if (!(rgba.a > 0.0f)) return glm::vec4(0.0f);
    if (s_.shading) {
      const glm::vec3 g = s_.gradientToWorld * v_.gradient(p);
      if (probe_) {
        probe_->shade(probeRay_[l], p, t, g, -r.dirWorld, rgba);
      } else {
        rgba = s_.phong.apply(rgba, g, -r.dirWorld);
      }
    }
    return s_.cue->apply(rgba, r.depth0 + t * r.depthSlope);
  }

  // MIP/MinIP: the extreme sample classified and finished as RayMarch::extreme does.
  glm::vec4 laneExtreme(int l, float bestT) const {
    const RayInput& r = rays_[l];
    const glm::vec3 p = r.originVoxel + r.dirVoxel * bestT;
    const float stored = VoxelSampler<T>::blend(v_.corners(p));
    if (!finiteSample<T>(stored)) return glm::vec4(0.0f);
    glm::vec4 rgba = s_.table->reference(s_.table->indexOfStored(stored));
    if (!(rgba.a > 0.0f)) return glm::vec4(0.0f);
    if (s_.shading) rgba = s_.phong.apply(rgba, s_.gradientToWorld * v_.gradient(p), -r.dirWorld);
    return s_.cue->apply(rgba, r.depth0 + bestT * r.depthSlope);
  }

  // The macro-cell holding each lane's position (clamped to the grid, as the cells' ranges
  // reach to the volume's edge).
  void cellsAt(const Vec3V& p, int* cell, int* cx, int* cy, int* cz) const {
    const glm::ivec3 nc = s_.grid->cells();
    const V inv = _mm256_set1_ps(1.0f / static_cast<float>(MinMaxGrid::kCell));
    const V zero = _mm256_setzero_ps();
    const auto axis = [&](V x, int n) {
      const VI c = _mm256_cvttps_epi32(_mm256_max_ps(_mm256_mul_ps(x, inv), zero));
      return _mm256_min_epi32(c, _mm256_set1_epi32(n - 1));
    };
    const VI ax = axis(p.x, nc.x), ay = axis(p.y, nc.y), az = axis(p.z, nc.z);
    const VI idx = _mm256_add_epi32(
        ax,
        _mm256_mullo_epi32(_mm256_set1_epi32(nc.x),
                           _mm256_add_epi32(ay, _mm256_mullo_epi32(_mm256_set1_epi32(nc.y), az))));
    _mm256_storeu_si256(reinterpret_cast<VI*>(cell), idx);
    _mm256_storeu_si256(reinterpret_cast<VI*>(cx), ax);
    _mm256_storeu_si256(reinterpret_cast<VI*>(cy), ay);
    _mm256_storeu_si256(reinterpret_cast<VI*>(cz), az);
  }

  // The first sample of lane l beyond the block of cells within `reach` of the macro-cell
  // (cx, cy, cz) it is in at sample k: at least k + 1, at most full. Cells at the grid's edge
  // reach to infinity (their ranges hold the clamped rim). A block wider than the cell is
  // shrunk by one voxel, so every sample it skips lies well inside it: those samples read only
  // its (empty) cells' voxels, whatever the rounding of their positions.
  int sampleAfterBlock(int l, int k, int cx, int cy, int cz, int reach) const {
    const RayInput& r = rays_[l];
    const glm::ivec3 nc = s_.grid->cells();
    const int c[3] = {cx, cy, cz};
    constexpr float kCell = static_cast<float>(MinMaxGrid::kCell);
    const float margin = reach > 0 ? 1.0f : 0.0f;
    float tOut = std::numeric_limits<float>::infinity();
    for (int a = 0; a < 3; ++a) {
      const float d = r.dirVoxel[a];
      if (d > 0.0f && c[a] + reach < nc[a] - 1) {
        const float bound = static_cast<float>(c[a] + reach + 1) * kCell - margin;
        tOut = std::min(tOut, (bound - r.originVoxel[a]) / d);
      } else if (d < 0.0f && c[a] - reach > 0) {
        const float bound = static_cast<float>(c[a] - reach) * kCell + margin;
        tOut = std::min(tOut, (bound - r.originVoxel[a]) / d);
      }
    }
    const int full = full_[l];
    if (!(tOut < std::numeric_limits<float>::infinity())) return full;
    const float x = (tOut - r.tEnter) * s_.invDt - 0.5f;
    int next = full;
    if (x < static_cast<float>(full)) {
      const int i = static_cast<int>(std::max(x, 0.0f));
      next = static_cast<float>(i) < x ? i + 1 : i;
    }
    return std::clamp(next, k + 1, full);
  }

  // Whether lane l's last, partial sample lies in a cell the transfer function leaves empty
  // (its cell from the very position it would sample, so the test is exact).
  [[nodiscard]] bool lastSampleEmpty(int l) const {
    if (!s_.visible) return false;
    const RayInput& r = rays_[l];
    const glm::vec3 p = r.originVoxel + r.dirVoxel * lastT(l);
    const glm::ivec3 nc = s_.grid->cells();
    int c[3];
    for (int a = 0; a < 3; ++a) {
      const float x = std::max(p[a] * (1.0f / static_cast<float>(MinMaxGrid::kCell)), 0.0f);
      c[a] = std::min(static_cast<int>(x), nc[a] - 1);
    }
    return !s_.visible[s_.grid->cellIndex(c[0], c[1], c[2])];
  }

  // Lanes whose sample lies inside [2, n − 3) on every axis: trilinear corners and the
  // gradient stencil need no clamping there, and every 32-bit gather stays inside the grid.
  [[nodiscard]] V interiorMask(const Vec3V& p) const {
    const V two = _mm256_set1_ps(2.0f);
    V m = _mm256_and_ps(_mm256_cmp_ps(p.x, two, _CMP_GE_OQ),
                        _mm256_cmp_ps(p.x, _mm256_set1_ps(hiBound_[0]), _CMP_LT_OQ));
    m = _mm256_and_ps(m, _mm256_cmp_ps(p.y, two, _CMP_GE_OQ));
    m = _mm256_and_ps(m, _mm256_cmp_ps(p.y, _mm256_set1_ps(hiBound_[1]), _CMP_LT_OQ));
    m = _mm256_and_ps(m, _mm256_cmp_ps(p.z, two, _CMP_GE_OQ));
    return _mm256_and_ps(m, _mm256_cmp_ps(p.z, _mm256_set1_ps(hiBound_[2]), _CMP_LT_OQ));
  }

  // Interior lanes (mask m): base index of the cell, fractions, trilinear stored value.
  V sampleInterior(const Vec3V& p, V m, VI& base, Vec3V& f) const {
    // Lanes outside the mask read voxel (2, 2, 2) of the grid: always in it.
    const V two = _mm256_set1_ps(2.0f);
    const V px = _mm256_blendv_ps(two, p.x, m), py = _mm256_blendv_ps(two, p.y, m),
            pz = _mm256_blendv_ps(two, p.z, m);
    const VI i = _mm256_cvttps_epi32(px), j = _mm256_cvttps_epi32(py), k = _mm256_cvttps_epi32(pz);
    f = {_mm256_sub_ps(px, _mm256_cvtepi32_ps(i)), _mm256_sub_ps(py, _mm256_cvtepi32_ps(j)),
         _mm256_sub_ps(pz, _mm256_cvtepi32_ps(k))};
    const VI sy = _mm256_set1_epi32(sy_), sz = _mm256_set1_epi32(sz_);
    base =
        _mm256_add_epi32(i, _mm256_add_epi32(_mm256_mullo_epi32(j, sy), _mm256_mullo_epi32(k, sz)));
    V c[8];
    Gather<T>::pair(data_, base, c[0], c[1]);
    Gather<T>::pair(data_, _mm256_add_epi32(base, sy), c[2], c[3]);
    Gather<T>::pair(data_, _mm256_add_epi32(base, sz), c[4], c[5]);
    Gather<T>::pair(data_, _mm256_add_epi32(base, _mm256_add_epi32(sy, sz)), c[6], c[7]);
    const V a = lerpV(c[0], c[1], f.x), b = lerpV(c[2], c[3], f.x);
    const V d = lerpV(c[4], c[5], f.x), e = lerpV(c[6], c[7], f.x);
    return lerpV(lerpV(a, b, f.y), lerpV(d, e, f.y), f.z);
  }

  // VoxelSampler::gradientInterior for the packet: 12 rows or pairs of the 4³ stencil.
  Vec3V gradientInterior(VI base, const Vec3V& f) const {
    const auto at = [&](int dy, int dz) {
      return _mm256_add_epi32(base, _mm256_set1_epi32(dy * sy_ + dz * sz_));
    };
    const VI m1 = _mm256_set1_epi32(-1);
    V r11[4], r21[4], r12[4], r22[4];
    Gather<T>::row4(data_, _mm256_add_epi32(at(0, 0), m1), r11);
    Gather<T>::row4(data_, _mm256_add_epi32(at(1, 0), m1), r21);
    Gather<T>::row4(data_, _mm256_add_epi32(at(0, 1), m1), r12);
    Gather<T>::row4(data_, _mm256_add_epi32(at(1, 1), m1), r22);
    V y0[2][2], y3[2][2], z0[2][2], z3[2][2];  // [row][x]: pairs at x = a, a + 1
    Gather<T>::pair(data_, at(-1, 0), y0[0][0], y0[0][1]);
    Gather<T>::pair(data_, at(-1, 1), y0[1][0], y0[1][1]);
    Gather<T>::pair(data_, at(2, 0), y3[0][0], y3[0][1]);
    Gather<T>::pair(data_, at(2, 1), y3[1][0], y3[1][1]);
    Gather<T>::pair(data_, at(0, -1), z0[0][0], z0[0][1]);
    Gather<T>::pair(data_, at(1, -1), z0[1][0], z0[1][1]);
    Gather<T>::pair(data_, at(0, 2), z3[0][0], z3[0][1]);
    Gather<T>::pair(data_, at(1, 2), z3[1][0], z3[1][1]);
    V bx[4], by[4], bz[4];
    for (int q = 0; q < 4; ++q)
      bx[q] = lerpV(lerpV(r11[q], r21[q], f.y), lerpV(r12[q], r22[q], f.y), f.z);
    // by[q]: the lines at y offset q − 1, z ∈ {0, 1}, x ∈ {a, a + 1}.
    by[0] = lerpV(lerpV(y0[0][0], y0[0][1], f.x), lerpV(y0[1][0], y0[1][1], f.x), f.z);
    by[1] = lerpV(lerpV(r11[1], r11[2], f.x), lerpV(r12[1], r12[2], f.x), f.z);
    by[2] = lerpV(lerpV(r21[1], r21[2], f.x), lerpV(r22[1], r22[2], f.x), f.z);
    by[3] = lerpV(lerpV(y3[0][0], y3[0][1], f.x), lerpV(y3[1][0], y3[1][1], f.x), f.z);
    // bz[q]: z offset q − 1, y ∈ {0, 1}.
    bz[0] = lerpV(lerpV(z0[0][0], z0[0][1], f.x), lerpV(z0[1][0], z0[1][1], f.x), f.y);
    bz[1] = lerpV(lerpV(r11[1], r11[2], f.x), lerpV(r21[1], r21[2], f.x), f.y);
    bz[2] = lerpV(lerpV(r12[1], r12[2], f.x), lerpV(r22[1], r22[2], f.x), f.y);
    bz[3] = lerpV(lerpV(z3[0][0], z3[0][1], f.x), lerpV(z3[1][0], z3[1][1], f.x), f.y);
    const V half = _mm256_set1_ps(0.5f);
    return {_mm256_mul_ps(half, _mm256_sub_ps(lerpV(bx[2], bx[3], f.x), lerpV(bx[0], bx[1], f.x))),
            _mm256_mul_ps(half, _mm256_sub_ps(lerpV(by[2], by[3], f.y), lerpV(by[0], by[1], f.y))),
            _mm256_mul_ps(half, _mm256_sub_ps(lerpV(bz[2], bz[3], f.z), lerpV(bz[0], bz[1], f.z)))};
  }

  // TfTable lookup of the stored values (lanes with a NaN index read entry 0).
  void lookup(V stored, V* rgba) const {
    const float* t = kDvr ? s_.table->correctedData() : s_.table->referenceData();
    V x = mulAdd(stored, _mm256_set1_ps(s_.table->indexScale()),
                 _mm256_set1_ps(s_.table->indexBias()));
    x = _mm256_min_ps(_mm256_max_ps(x, _mm256_setzero_ps()), _mm256_set1_ps(s_.table->maxIndex()));
    const VI i = _mm256_cvttps_epi32(x);
    const V f = _mm256_sub_ps(x, _mm256_cvtepi32_ps(i));
    // Entries i and i + 1 lie side by side: one 8-float load per lane and an 8 × 8 transpose
    // instead of eight gathers (slow on many cores); the same values, so the same bits.
    alignas(32) int idx[kLanes];
    _mm256_store_si256(reinterpret_cast<VI*>(idx), _mm256_slli_epi32(i, 2));
    V r[kLanes];
    for (int l = 0; l < kLanes; ++l) r[l] = _mm256_loadu_ps(t + idx[l]);
    V c[kLanes];
    transpose8(r, c);
    for (int k = 0; k < 4; ++k) rgba[k] = lerpV(c[k], c[4 + k], f);
  }

  // out[j] = (r[0][j], …, r[7][j]).
  static void transpose8(const V* r, V* out) {
    const V t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
    const V t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
    const V t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
    const V t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
    const V u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
    const V u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
    const V u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE);
    const V u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    out[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
    out[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
    out[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
    out[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
    out[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
    out[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
    out[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
    out[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
  }

  // glm's mat3 · vec3 in lanes: (m[0]·x + m[1]·y) + m[2]·z.
  static Vec3V times(const glm::mat3& g, const Vec3V& v) {
    const auto row = [&](int r) {
      return _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_set1_ps(g[0][r]), v.x),
                                         _mm256_mul_ps(_mm256_set1_ps(g[1][r]), v.y)),
                           _mm256_mul_ps(_mm256_set1_ps(g[2][r]), v.z));
    };
    return {row(0), row(1), row(2)};
  }

  // PhongTerms::apply on the lanes of mask m; g: the gradient in world units.
  void phong(const Vec3V& g, V m, V* rgba) const {
    const V gx = g.x, gy = g.y, gz = g.z;
    const V len = _mm256_sqrt_ps(dot3(gx, gy, gz, gx, gy, gz));
    const PhongTerms& ph = s_.phong;
    const V ok = _mm256_and_ps(
        m, _mm256_and_ps(_mm256_cmp_ps(len, _mm256_set1_ps(ph.epsilon), _CMP_GT_OQ),
                         _mm256_cmp_ps(len, _mm256_set1_ps(std::numeric_limits<float>::infinity()),
                                       _CMP_LT_OQ)));
    if (_mm256_movemask_ps(ok) == 0) return;
    const V dot = dot3(gx, gy, gz, toEye_.x, toEye_.y, toEye_.z);
    const V absDot = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), dot);
    const V ndl = _mm256_div_ps(absDot, len);
    const V x = _mm256_mul_ps(_mm256_min_ps(ndl, _mm256_set1_ps(1.0f)),
                              _mm256_set1_ps(static_cast<float>(PhongTerms::kLut)));
    const VI i = _mm256_cvttps_epi32(x);
    const V s0 = _mm256_i32gather_ps(ph.spec.data(), i, 4);
    const V s1 = _mm256_i32gather_ps(ph.spec.data() + 1, i, 4);
    const V spec = lerpV(s0, s1, _mm256_sub_ps(x, _mm256_cvtepi32_ps(i)));
    const V k =
        _mm256_add_ps(_mm256_set1_ps(ph.ambient), _mm256_mul_ps(_mm256_set1_ps(ph.diffuse), ndl));
    for (int c = 0; c < 3; ++c)
      rgba[c] = _mm256_blendv_ps(rgba[c], mulAdd(rgba[c], k, _mm256_mul_ps(rgba[3], spec)), ok);
  }

  // Lanes of `m` whose sample (parameter t, voxel position p) lies in the probe, with their
  // pq-norm in `norm` (the probe's shade hook's test: in the chord, then ‖·‖pq ≤ 1).
  V probeLanes(V t, V m, V& norm) const {
    const V chord = _mm256_and_ps(
        m, _mm256_and_ps(_mm256_cmp_ps(t, tIn_, _CMP_GE_OQ), _mm256_cmp_ps(t, tOut_, _CMP_LE_OQ)));
    if (!anyLane(chord)) return chord;
    const Vec3V q{_mm256_add_ps(po_.x, _mm256_mul_ps(t, pd_.x)),
                  _mm256_add_ps(po_.y, _mm256_mul_ps(t, pd_.y)),
                  _mm256_add_ps(po_.z, _mm256_mul_ps(t, pd_.z))};
    norm = pNorm2V(pNorm2V(q.x, q.y, probe_->p), q.z, probe_->q);  // seed 001 eq. 6–7
    return _mm256_and_ps(chord, _mm256_cmp_ps(norm, set1(1.0f), _CMP_LE_OQ));
  }

  // The trilinear stored value at p on lanes of m (interior positions).
  V trilinear(const Vec3V& p, V m) const {
    VI base;
    Vec3V f;
    return sampleInterior(p, m, base, f);
  }

  // Seed 001's styles (shadeProbeSample, eq. 1–2, 5, 8–15) on the lanes of m: voxel position
  // p (interior: its ±2-voxel stencil stays in the grid), world gradient g, pq-norm `norm`.
  void shadeProbe(const Vec3V& p, const Vec3V& g, V norm, V m, V* rgba) const {
    const NativeProbe& pr = *probe_;
    const ProbeStyle& st = pr.style;
    const V one = set1(1.0f), zero = _mm256_setzero_ps();
    // eq. 8–9: d = 1 on the plateau, 1 − g_β((m − ρ)/(1 − ρ)) beyond it.
    const V u = _mm256_div_ps(_mm256_sub_ps(norm, set1(pr.rho)), set1(1.0f - pr.rho));
    const V ramp =
        _mm256_sub_ps(one, _mm256_div_ps(u, mulAdd(set1(pr.expBeta), _mm256_sub_ps(one, u), u)));
    const V d = _mm256_blendv_ps(ramp, one, _mm256_cmp_ps(norm, set1(pr.rho), _CMP_LE_OQ));
    // eq. 13's smoothed normal: central differences two voxels each way.
    const V two = set1(2.0f);
    const auto diff = [&](int a) {
      Vec3V lo = p, hi = p;
      V* l = a == 0 ? &lo.x : (a == 1 ? &lo.y : &lo.z);
      V* h = a == 0 ? &hi.x : (a == 1 ? &hi.y : &hi.z);
      *l = _mm256_sub_ps(*l, two);
      *h = _mm256_add_ps(*h, two);
      return _mm256_sub_ps(trilinear(hi, m), trilinear(lo, m));
    };
    const Vec3V n = times(pr.normalToWorld, Vec3V{diff(0), diff(1), diff(2)});

    const V alpha = rgba[3];
    const V invAlpha = _mm256_div_ps(one, _mm256_blendv_ps(one, alpha, m));
    const V colour[3] = {_mm256_mul_ps(rgba[0], invAlpha), _mm256_mul_ps(rgba[1], invAlpha),
                         _mm256_mul_ps(rgba[2], invAlpha)};
    const V ka = set1(st.ambient), kd = set1(st.diffuse);
    const V len = _mm256_sqrt_ps(dot3(g.x, g.y, g.z, g.x, g.y, g.z));
    const V hasNormal =
        _mm256_and_ps(_mm256_cmp_ps(len, set1(st.epsilon), _CMP_GT_OQ),
                      _mm256_cmp_ps(len, set1(std::numeric_limits<float>::infinity()), _CMP_LT_OQ));
    const V invLen = _mm256_div_ps(one, _mm256_blendv_ps(one, len, hasNormal));
    const Vec3V gn{_mm256_mul_ps(g.x, invLen), _mm256_mul_ps(g.y, invLen),
                   _mm256_mul_ps(g.z, invLen)};
    const V gl = dot3(gn.x, gn.y, gn.z, toEye_.x, toEye_.y, toEye_.z);
    const V ndl = _mm256_min_ps(absV(gl), one);
    // PhongTerms::apply's specular table, linear between entries.
    const V x = _mm256_mul_ps(ndl, set1(static_cast<float>(PhongTerms::kLut)));
    const VI i = _mm256_cvttps_epi32(x);
    const V s0 = _mm256_i32gather_ps(st.spec, i, 4), s1 = _mm256_i32gather_ps(st.spec + 1, i, 4);
    V spec = lerpV(s0, s1, _mm256_sub_ps(x, _mm256_cvtepi32_ps(i)));
    V diffuse = mulAdd(kd, ndl, ka);
    V lambda = _mm256_add_ps(diffuse, spec);  // eq. 5 with the headlight
    const V w = st.gradientMax > 0.0f
                    ? smoothstepV(_mm256_div_ps(len, set1(st.gradientMax)), st.gradientLow,
                                  st.gradientHigh)
                    : zero;  // eq. 1
    V s = _mm256_mul_ps(
        w, smoothstepV(_mm256_sub_ps(one, ndl), st.silhouetteLow, st.silhouetteHigh));  // eq. 11
    // eq. 13–14: the light turned perpendicular to the smoothed normal, the gradient facing the
    // eye.
    const V flip = _mm256_and_ps(_mm256_cmp_ps(gl, zero, _CMP_LT_OQ), set1(-0.0f));
    const Vec3V gf{_mm256_xor_ps(gn.x, flip), _mm256_xor_ps(gn.y, flip), _mm256_xor_ps(gn.z, flip)};
    const V nLen = _mm256_sqrt_ps(dot3(n.x, n.y, n.z, n.x, n.y, n.z));
    const V nOk = _mm256_and_ps(
        _mm256_cmp_ps(nLen, zero, _CMP_GT_OQ),
        _mm256_cmp_ps(nLen, set1(std::numeric_limits<float>::infinity()), _CMP_LT_OQ));
    const V invNLen = _mm256_div_ps(one, _mm256_blendv_ps(one, nLen, nOk));
    const Vec3V nn{_mm256_mul_ps(n.x, invNLen), _mm256_mul_ps(n.y, invNLen),
                   _mm256_mul_ps(n.z, invNLen)};
    const V nDotE = dot3(nn.x, nn.y, nn.z, toEye_.x, toEye_.y, toEye_.z);
    const Vec3V ls{_mm256_sub_ps(toEye_.x, _mm256_mul_ps(nn.x, nDotE)),
                   _mm256_sub_ps(toEye_.y, _mm256_mul_ps(nn.y, nDotE)),
                   _mm256_sub_ps(toEye_.z, _mm256_mul_ps(nn.z, nDotE))};
    const V lLen = _mm256_sqrt_ps(dot3(ls.x, ls.y, ls.z, ls.x, ls.y, ls.z));
    const V lOk = _mm256_and_ps(nOk, _mm256_cmp_ps(lLen, set1(1e-6f), _CMP_GT_OQ));
    const V invLLen = _mm256_div_ps(one, _mm256_blendv_ps(one, lLen, lOk));
    const V reliefDot = dot3(_mm256_mul_ps(ls.x, invLLen), _mm256_mul_ps(ls.y, invLLen),
                             _mm256_mul_ps(ls.z, invLLen), gf.x, gf.y, gf.z);
    const V relief = _mm256_and_ps(clampV(reliefDot, zero, one), lOk);
    V r = mulAdd(kd, mulAdd(set1(st.toon), relief, ndl), ka);
    // No normal: unshaded, no silhouette.
    lambda = _mm256_blendv_ps(one, lambda, hasNormal);
    diffuse = _mm256_blendv_ps(one, diffuse, hasNormal);
    spec = _mm256_and_ps(spec, hasNormal);
    s = _mm256_and_ps(s, hasNormal);
    r = _mm256_blendv_ps(one, r, hasNormal);
    // eq. 12 (focus) and eq. 15 (context), colours straight and clamped to [0, 1]; eq. 10.
    const V logT = logTransparencyV(_mm256_blendv_ps(set1(0.5f), alpha, m));
    const V aFocus = scaleOpacityV(alpha, logT, r);
    const V aContext = scaleOpacityV(alpha, logT, _mm256_mul_ps(_mm256_mul_ps(h_, s), lambda));
    const V oneMinusD = _mm256_sub_ps(one, d);
    const V a = _mm256_add_ps(_mm256_mul_ps(d, aFocus), _mm256_mul_ps(oneMinusD, aContext));
    const V focusGain = _mm256_mul_ps(_mm256_sub_ps(one, s), r);
    for (int c = 0; c < 3; ++c) {
      const V cFocus = clampV(_mm256_mul_ps(focusGain, colour[c]), zero, one);
      const V cContext = clampV(mulAdd(colour[c], diffuse, spec), zero, one);
      const V cc = _mm256_add_ps(_mm256_mul_ps(d, cFocus), _mm256_mul_ps(oneMinusD, cContext));
      rgba[c] = _mm256_blendv_ps(rgba[c], _mm256_mul_ps(cc, a), m);
    }
    rgba[3] = _mm256_blendv_ps(rgba[3], a, m);
  }

  [[nodiscard]] Vec3V positions(V t) const {
    return {_mm256_add_ps(o_.x, _mm256_mul_ps(d_.x, t)),
            _mm256_add_ps(o_.y, _mm256_mul_ps(d_.y, t)),
            _mm256_add_ps(o_.z, _mm256_mul_ps(d_.z, t))};
  }
  [[nodiscard]] V sampleTs() const {
    const V k = _mm256_cvtepi32_ps(_mm256_loadu_si256(reinterpret_cast<const VI*>(k_)));
    return _mm256_add_ps(
        tEnter_, _mm256_mul_ps(_mm256_add_ps(k, _mm256_set1_ps(0.5f)), _mm256_set1_ps(s_.dt)));
  }

  static V finiteMask(V x) {
    if constexpr (std::is_floating_point_v<T>) {
      const V a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), x);
      return _mm256_cmp_ps(a, _mm256_set1_ps(std::numeric_limits<float>::infinity()), _CMP_LT_OQ);
    } else {
      return _mm256_castsi256_ps(_mm256_set1_epi32(-1));
    }
  }

  static V laneMask(unsigned bits) {
    const VI b = _mm256_set1_epi32(static_cast<int>(bits));
    const VI sel = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(b, sel), sel));
  }

  // Lanes of `active` whose cell passes the skip test jump past it, or past the empty block
  // around it (skip returns the block's reach in cells, or −1 to sample); returns the lanes
  // that take a sample now.
  template <class Skip>
  unsigned skipCells(unsigned active, const Vec3V& p, MarchCounters& n, Skip&& skip) {
    alignas(32) int cell[kLanes], cx[kLanes], cy[kLanes], cz[kLanes];
    cellsAt(p, cell, cx, cy, cz);
    unsigned sampling = active;
    for (unsigned bits = active; bits != 0; bits &= bits - 1) {
      const int l = std::countr_zero(bits);
      const int reach = skip(l, cell[l]);
      if (reach < 0) continue;
      ++n.skippedCells;
      sampling &= ~(1u << l);
      k_[l] = sampleAfterBlock(l, k_[l], cx[l], cy[l], cz[l], reach);
    }
    return sampling;
  }

  void integrate(glm::vec4* out, MarchCounters& n) {
    V acc[4] = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps()};
    alignas(32) float accLane[4][kLanes];
    unsigned active = (1u << n_) - 1;
    const V termination = _mm256_set1_ps(s_.termination);
    while (active != 0) {
      // Lanes past their last full sample take the partial one (if any) and stop.
      for (unsigned bits = active; bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        if (k_[l] < full_[l]) continue;
        active &= ~(1u << l);
        // An empty cell's sample adds exactly nothing (α = 0): not taken; nor a clipped one.
        if (!(lastFrac_[l] > 0.0f) || first_[l] > full_[l] || lastSampleEmpty(l)) continue;
        for (int c = 0; c < 4; ++c) _mm256_store_ps(accLane[c], acc[c]);
        glm::vec4 a(accLane[0][l], accLane[1][l], accLane[2][l], accLane[3][l]);
        const glm::vec4 rgba = laneSample(l, lastT(l), lastFrac_[l]);
        ++n.samples;
        a += kDvr ? (1.0f - a.a) * rgba : rgba;
        for (int c = 0; c < 4; ++c) accLane[c][l] = a[c];
        for (int c = 0; c < 4; ++c) acc[c] = _mm256_load_ps(accLane[c]);
      }
      if (active == 0) break;
      const Vec3V p = positions(sampleTs());
      unsigned sampling = active;
      if (s_.visible) {
        // An empty cell d cells from the nearest visible one: the block within d − 1 is empty.
        sampling = skipCells(active, p, n, [&](int, int cell) {
          return s_.visible[cell] ? -1 : (s_.distance ? s_.distance[cell] - 1 : 0);
        });
        if (sampling == 0) continue;
      }
      const V t = sampleTs();
      const V sampleMask = laneMask(sampling);
      const V inside = _mm256_and_ps(interiorMask(p), sampleMask);
      const unsigned vecBits = static_cast<unsigned>(_mm256_movemask_ps(inside));
      V rgba[4] = {_mm256_setzero_ps(), _mm256_setzero_ps(), _mm256_setzero_ps(),
                   _mm256_setzero_ps()};
      if (vecBits != 0) {
        VI base;
        Vec3V f;
        const V stored = sampleInterior(p, inside, base, f);
        lookup(stored, rgba);
        const V contributes =
            _mm256_and_ps(_mm256_and_ps(inside, finiteMask(stored)),
                          _mm256_cmp_ps(rgba[3], _mm256_setzero_ps(), _CMP_GT_OQ));
        for (auto& c : rgba) c = _mm256_and_ps(c, contributes);
        if (s_.shading && _mm256_movemask_ps(contributes) != 0) {
          const Vec3V g = times(s_.gradientToWorld, gradientInterior(base, f));
          V plain = contributes;
          if (probe_) {
            V m = _mm256_setzero_ps();
            const V inProbe = probeLanes(t, contributes, m);
            if (anyLane(inProbe)) {
              shadeProbe(p, g, m, inProbe, rgba);
              plain = _mm256_andnot_ps(inProbe, contributes);
            }
          }
          phong(g, plain, rgba);
        }
        if (s_.cue->active()) {
          alignas(32) float lane[4][kLanes], ts[kLanes];
          for (int c = 0; c < 4; ++c) _mm256_store_ps(lane[c], rgba[c]);
          _mm256_store_ps(ts, t);
          for (unsigned bits = vecBits; bits != 0; bits &= bits - 1) {
            const int l = std::countr_zero(bits);
            const RayInput& r = rays_[l];
            const glm::vec4 c =
                s_.cue->apply(glm::vec4(lane[0][l], lane[1][l], lane[2][l], lane[3][l]),
                              r.depth0 + ts[l] * r.depthSlope);
            for (int q = 0; q < 4; ++q) lane[q][l] = c[q];
          }
          for (int c = 0; c < 4; ++c) rgba[c] = _mm256_load_ps(lane[c]);
        }
      }
      if (const unsigned rim = sampling & ~vecBits; rim != 0) {
        alignas(32) float lane[4][kLanes];
        for (int c = 0; c < 4; ++c) _mm256_store_ps(lane[c], rgba[c]);
        for (unsigned bits = rim; bits != 0; bits &= bits - 1) {
          const int l = std::countr_zero(bits);
          const glm::vec4 c = laneSample(l, sampleT(l, k_[l]), 1.0f);
          for (int q = 0; q < 4; ++q) lane[q][l] = c[q];
        }
        for (int c = 0; c < 4; ++c) rgba[c] = _mm256_load_ps(lane[c]);
      }
      n.samples += std::popcount(sampling);
      if constexpr (kDvr) {
        const V trans = _mm256_sub_ps(_mm256_set1_ps(1.0f), acc[3]);
        for (int c = 0; c < 4; ++c) acc[c] = _mm256_add_ps(acc[c], _mm256_mul_ps(trans, rgba[c]));
        const unsigned opaque = static_cast<unsigned>(
            _mm256_movemask_ps(_mm256_cmp_ps(acc[3], termination, _CMP_GE_OQ)));
        active &= ~(opaque & sampling);
      } else {
        for (int c = 0; c < 4; ++c) acc[c] = _mm256_add_ps(acc[c], rgba[c]);
      }
      const VI step = _mm256_and_si256(_mm256_castps_si256(sampleMask), _mm256_set1_epi32(1));
      _mm256_storeu_si256(
          reinterpret_cast<VI*>(k_),
          _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const VI*>(k_)), step));
    }
    if constexpr (!kDvr) {
      for (auto& c : acc)
        c = _mm256_min_ps(_mm256_mul_ps(c, _mm256_set1_ps(s_.additiveNorm)), _mm256_set1_ps(1.0f));
    }
    for (int c = 0; c < 4; ++c) _mm256_store_ps(accLane[c], acc[c]);
    for (int l = 0; l < n_; ++l)
      out[l] = {accLane[0][l], accLane[1][l], accLane[2][l], accLane[3][l]};
  }

  template <bool kMax>
  void extreme(glm::vec4* out, MarchCounters& n) {
    constexpr float kInf = std::numeric_limits<float>::infinity();
    alignas(32) float best[kLanes], bestT[kLanes];
    for (int l = 0; l < kLanes; ++l) {
      best[l] = kMax ? -kInf : kInf;
      bestT[l] = l < n_ ? rays_[l].tEnter : 0.0f;
    }
    const auto take = [&](int l, float t) {
      const float s = v_.sample(rays_[l].originVoxel + rays_[l].dirVoxel * t);
      ++n.samples;
      if (!finiteSample<T>(s)) return;
      if (kMax ? s > best[l] : s < best[l]) {
        best[l] = s;
        bestT[l] = t;
      }
    };
    unsigned active = (1u << n_) - 1;
    while (active != 0) {
      for (unsigned bits = active; bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        if (k_[l] < full_[l]) continue;
        active &= ~(1u << l);
        if (lastFrac_[l] > 0.0f) take(l, lastT(l));
      }
      if (active == 0) break;
      const Vec3V p = positions(sampleTs());
      unsigned sampling = active;
      if (s_.skipExtremes) {
        sampling = skipCells(active, p, n, [&](int l, int cell) {
          const bool beaten =
              kMax ? s_.grid->maxAt(cell) <= best[l] : s_.grid->minAt(cell) >= best[l];
          return beaten ? 0 : -1;
        });
        if (sampling == 0) continue;
      }
      const V t = sampleTs();
      const V sampleMask = laneMask(sampling);
      const V inside = _mm256_and_ps(interiorMask(p), sampleMask);
      const unsigned vecBits = static_cast<unsigned>(_mm256_movemask_ps(inside));
      if (vecBits != 0) {
        VI base;
        Vec3V f;
        const V s = sampleInterior(p, inside, base, f);
        const V b = _mm256_load_ps(best);
        const V better =
            _mm256_and_ps(_mm256_and_ps(inside, finiteMask(s)),
                          kMax ? _mm256_cmp_ps(s, b, _CMP_GT_OQ) : _mm256_cmp_ps(s, b, _CMP_LT_OQ));
        _mm256_store_ps(best, _mm256_blendv_ps(b, s, better));
        _mm256_store_ps(bestT, _mm256_blendv_ps(_mm256_load_ps(bestT), t, better));
        n.samples += std::popcount(vecBits);
      }
      for (unsigned bits = sampling & ~vecBits; bits != 0; bits &= bits - 1) {
        const int l = std::countr_zero(bits);
        take(l, sampleT(l, k_[l]));
      }
      const VI step = _mm256_and_si256(_mm256_castps_si256(sampleMask), _mm256_set1_epi32(1));
      _mm256_storeu_si256(
          reinterpret_cast<VI*>(k_),
          _mm256_add_epi32(_mm256_loadu_si256(reinterpret_cast<const VI*>(k_)), step));
    }
    for (int l = 0; l < n_; ++l)
      out[l] = std::isfinite(best[l]) ? laneExtreme(l, bestT[l]) : glm::vec4(0.0f);
  }

  const MarchSetup& s_;
  VoxelSampler<T> v_;
  const T* data_;
  const RayInput* rays_;
  int n_;
  const NativeProbe* probe_;  // seed 001's probe (DVR/additive), or null
  int sy_ = 0, sz_ = 0;
  float hiBound_[3] = {};
  Vec3V o_{}, d_{}, toEye_{};
  V tEnter_{};
  alignas(32) int k_[kLanes] = {};
  int full_[kLanes] = {};
  float lastFrac_[kLanes] = {};
  // The probe's rays: in its frame (po_ + t·pd_), chords [tIn_, tOut_], h_; the first sample
  // of each lane after clipping.
  ProbeRay probeRay_[kLanes] = {};
  int first_[kLanes] = {};
  Vec3V po_{}, pd_{};
  V tIn_{}, tOut_{}, h_{};
};

template <class T, CompositeMode kMode>
void marchPacket(const MarchSetup& setup, const Volume& volume, const RayInput* rays, int n,
                 glm::vec4* out, MarchCounters& counters) {
  Packet<T, kMode> packet(setup, volume, rays, n);
  packet.run(out, counters);
}

template <class T>
PacketMarch pickMode(CompositeMode m) {
  switch (m) {
    case CompositeMode::kDvr:
      return marchPacket<T, CompositeMode::kDvr>;
    case CompositeMode::kMip:
      return marchPacket<T, CompositeMode::kMip>;
    case CompositeMode::kMinip:
      return marchPacket<T, CompositeMode::kMinip>;
    case CompositeMode::kAdditive:
      break;
  }
  return marchPacket<T, CompositeMode::kAdditive>;
}

// The test entry points' lanes (ray_packet.h).
void pqNormLanes(const glm::vec3* pts, int n, float p, float q, float* out) {
  for (int i = 0; i < n; i += kLanes) {
    alignas(32) float c[3][kLanes] = {}, r[kLanes];
    for (int l = 0; l < kLanes && i + l < n; ++l)
      for (int a = 0; a < 3; ++a) c[a][l] = pts[i + l][a];
    _mm256_store_ps(r, pNorm2V(pNorm2V(_mm256_load_ps(c[0]), _mm256_load_ps(c[1]), p),
                               _mm256_load_ps(c[2]), q));
    for (int l = 0; l < kLanes && i + l < n; ++l) out[i + l] = r[l];
  }
}

void scaleOpacityLanes(const float* a, const float* f, int n, float* out) {
  for (int i = 0; i < n; i += kLanes) {
    alignas(32) float x[kLanes] = {}, y[kLanes] = {}, r[kLanes];
    for (int l = 0; l < kLanes && i + l < n; ++l) {
      x[l] = a[i + l];
      y[l] = f[i + l];
    }
    const V av = _mm256_load_ps(x);
    _mm256_store_ps(r, scaleOpacityV(av, logTransparencyV(av), _mm256_load_ps(y)));
    for (int l = 0; l < kLanes && i + l < n; ++l) out[i + l] = r[l];
  }
}

}  // namespace
}  // namespace dc::volume::detail

#pragma GCC pop_options

namespace dc::volume::detail {

bool pqNormAvx2(const glm::vec3* pts, int n, float p, float q, float* out) {
  if (!cpuHasAvx2()) return false;
  pqNormLanes(pts, n, p, q, out);
  return true;
}

bool scaleOpacityAvx2(const float* a, const float* f, int n, float* out) {
  if (!cpuHasAvx2()) return false;
  scaleOpacityLanes(a, f, n, out);
  return true;
}

PacketMarch packetMarchAvx2(ScalarType type, CompositeMode mode, Classification classification,
                            const Volume& volume) {
  // 32-bit gather indices (with the stencil's reach) and at least the 4³ stencil per axis.
  const Dims& d = volume.dims();
  if (!cpuHasAvx2() || classification == Classification::kPre ||
      volume.voxelCount() > std::numeric_limits<std::int32_t>::max() / 2 || d[0] < 6 || d[1] < 6 ||
      d[2] < 6)
    return nullptr;
  switch (type) {
    case ScalarType::kU8:
      return pickMode<std::uint8_t>(mode);
    case ScalarType::kI16:
      return pickMode<std::int16_t>(mode);
    case ScalarType::kU16:
      return pickMode<std::uint16_t>(mode);
    case ScalarType::kF32:
      break;
  }
  return pickMode<float>(mode);
}

}  // namespace dc::volume::detail
