// Trilinear sampling of a volume's stored values in voxel coordinates, clamped to the edge.
// Templated on the stored type so that the voxels are read where they lie (no float copy);
// the value scaling is linear and therefore applied after interpolation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "volume/volume.h"

// Hot per-sample helpers must inline into the ray loop (GCC otherwise keeps some out of line).
// Only where the compiler optimises: forced inlining at -O0 gains nothing, and under the
// sanitizers it makes the ray caster's instantiations one huge instrumented body each (the
// sanitizer build compiled volume/raycaster.cpp 3× slower with it).
#if defined(__OPTIMIZE__)
#define DC_HOT_INLINE inline __attribute__((always_inline))
#define DC_HOT_INLINE_LAMBDA __attribute__((always_inline))
#else
#define DC_HOT_INLINE inline
#define DC_HOT_INLINE_LAMBDA
#endif

namespace dc::volume {

template <class T>
class VoxelSampler {
 public:
  explicit VoxelSampler(const Volume& v)
      : data_(v.voxels<T>().data()),
        nx_(static_cast<int>(v.dims()[0])),
        ny_(static_cast<int>(v.dims()[1])),
        nz_(static_cast<int>(v.dims()[2])),
        sy_(static_cast<std::int64_t>(v.dims()[0])),
        sz_(static_cast<std::int64_t>(v.dims()[0]) * v.dims()[1]) {
    const std::int64_t o[8] = {0, 1, sy_, sy_ + 1, sz_, sz_ + 1, sz_ + sy_, sz_ + sy_ + 1};
    for (int i = 0; i < 8; ++i) offset_[i] = o[i];
  }

  // The stored value at voxel (i, j, k), clamped to the grid.
  [[nodiscard]] float voxel(int i, int j, int k) const {
    i = std::clamp(i, 0, nx_ - 1);
    j = std::clamp(j, 0, ny_ - 1);
    k = std::clamp(k, 0, nz_ - 1);
    return static_cast<float>(data_[i + sy_ * j + sz_ * k]);
  }

  // The eight neighbours of p and the fractions inside their cell; p in voxel coordinates
  // (voxel centres at integers), clamped to the edge outside [0, n − 1].
  struct Corners {
    float v[8];
    float fx, fy, fz;
  };
  [[nodiscard]] DC_HOT_INLINE Corners corners(const glm::vec3& p) const {
    Corners c;
    int i0, i1, j0, j1, k0, k1;
    axis(p.x, nx_, i0, i1, c.fx);
    axis(p.y, ny_, j0, j1, c.fy);
    axis(p.z, nz_, k0, k1, c.fz);
    const std::int64_t y0 = sy_ * j0, y1 = sy_ * j1, z0 = sz_ * k0, z1 = sz_ * k1;
    c.v[0] = static_cast<float>(data_[i0 + y0 + z0]);
    c.v[1] = static_cast<float>(data_[i1 + y0 + z0]);
    c.v[2] = static_cast<float>(data_[i0 + y1 + z0]);
    c.v[3] = static_cast<float>(data_[i1 + y1 + z0]);
    c.v[4] = static_cast<float>(data_[i0 + y0 + z1]);
    c.v[5] = static_cast<float>(data_[i1 + y0 + z1]);
    c.v[6] = static_cast<float>(data_[i0 + y1 + z1]);
    c.v[7] = static_cast<float>(data_[i1 + y1 + z1]);
    return c;
  }

  // corners() for p known to lie at least one voxel inside the grid on every side
  // (1 ≤ p < n − 2): no clamping, the eight addresses by constant offsets.
  [[nodiscard]] DC_HOT_INLINE Corners cornersInterior(const glm::vec3& p) const {
    Corners c;
    const int i = static_cast<int>(p.x), j = static_cast<int>(p.y), k = static_cast<int>(p.z);
    c.fx = p.x - static_cast<float>(i);
    c.fy = p.y - static_cast<float>(j);
    c.fz = p.z - static_cast<float>(k);
    const T* base = data_ + (i + sy_ * j + sz_ * k);
    for (int q = 0; q < 8; ++q) c.v[q] = static_cast<float>(base[offset_[q]]);
    return c;
  }

  // Trilinear interpolation of the stored values at p.
  [[nodiscard]] DC_HOT_INLINE float sample(const glm::vec3& p) const { return blend(corners(p)); }

  [[nodiscard]] DC_HOT_INLINE static float blend(const Corners& c) {
    const float a = c.v[0] + (c.v[1] - c.v[0]) * c.fx;
    const float b = c.v[2] + (c.v[3] - c.v[2]) * c.fx;
    const float d = c.v[4] + (c.v[5] - c.v[4]) * c.fx;
    const float e = c.v[6] + (c.v[7] - c.v[6]) * c.fx;
    const float f = a + (b - a) * c.fy;
    const float g = d + (e - d) * c.fy;
    return f + (g - f) * c.fz;
  }

  // Central differences of the interpolated field, one voxel each way, in stored units per
  // voxel (computed only when a caller needs a gradient: shading). Equal to
  // (sample(p + e) − sample(p − e))/2 per axis for p inside [0, n − 1]³, but reads the 32 voxels
  // of the neighbourhood once instead of 48.
  [[nodiscard]] DC_HOT_INLINE glm::vec3 gradient(const glm::vec3& p) const {
    int i[4], j[4], k[4];
    float fx, fy, fz;
    axis4(p.x, nx_, i, fx);
    axis4(p.y, ny_, j, fy);
    axis4(p.z, nz_, k, fz);
    return gradientAt(i, j, k, fx, fy, fz);
  }

  // gradient() for p with its stencil inside the grid (2 ≤ p < n − 3): no clamping.
  [[nodiscard]] DC_HOT_INLINE glm::vec3 gradientInterior(const glm::vec3& p) const {
    const int a = static_cast<int>(p.x), b = static_cast<int>(p.y), c = static_cast<int>(p.z);
    const int i[4] = {a - 1, a, a + 1, a + 2}, j[4] = {b - 1, b, b + 1, b + 2},
              k[4] = {c - 1, c, c + 1, c + 2};
    return gradientAt(i, j, k, p.x - static_cast<float>(a), p.y - static_cast<float>(b),
                      p.z - static_cast<float>(c));
  }

 private:
  DC_HOT_INLINE glm::vec3 gradientAt(const int* i, const int* j, const int* k, float fx, float fy,
                                     float fz) const {
    const auto at = [&](int a, int b, int c) DC_HOT_INLINE_LAMBDA {
      return static_cast<float>(data_[i[a] + sy_ * j[b] + sz_ * k[c]]);
    };
    const auto lerp = [](float a, float b, float t) { return a + (b - a) * t; };
    // Bilinear values on the lines through the neighbourhood, one per offset −1, 0, 1, 2.
    float bx[4], by[4], bz[4];
    for (int q = 0; q < 4; ++q) {
      bx[q] = lerp(lerp(at(q, 1, 1), at(q, 2, 1), fy), lerp(at(q, 1, 2), at(q, 2, 2), fy), fz);
      by[q] = lerp(lerp(at(1, q, 1), at(2, q, 1), fx), lerp(at(1, q, 2), at(2, q, 2), fx), fz);
      bz[q] = lerp(lerp(at(1, 1, q), at(2, 1, q), fx), lerp(at(1, 2, q), at(2, 2, q), fx), fy);
    }
    return 0.5f * glm::vec3(lerp(bx[2], bx[3], fx) - lerp(bx[0], bx[1], fx),
                            lerp(by[2], by[3], fy) - lerp(by[0], by[1], fy),
                            lerp(bz[2], bz[3], fz) - lerp(bz[0], bz[1], fz));
  }

  // Indices a−1, a, a+1, a+2 (clamped) of the cell holding x, and the fraction in it.
  DC_HOT_INLINE static void axis4(float x, int n, int* idx, float& f) {
    int a, b;
    axis(x, n, a, b, f);
    idx[0] = std::max(a - 1, 0);
    idx[1] = a;
    idx[2] = b;
    idx[3] = std::min(b + 1, n - 1);
  }
  DC_HOT_INLINE static void axis(float x, int n, int& a, int& b, float& f) {
    const float xc = std::clamp(x, 0.0f, static_cast<float>(n - 1));
    a = std::min(static_cast<int>(xc), std::max(n - 2, 0));
    b = std::min(a + 1, n - 1);
    f = xc - static_cast<float>(a);
  }

  const T* data_;
  int nx_, ny_, nz_;
  std::int64_t sy_, sz_;
  std::int64_t offset_[8];
};

}  // namespace dc::volume
