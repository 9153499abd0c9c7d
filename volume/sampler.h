// Trilinear sampling of a volume's stored values in voxel coordinates, clamped to the edge.
// Templated on the stored type so that the voxels are read where they lie (no float copy);
// the value scaling is linear and therefore applied after interpolation.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

#include "volume/volume.h"

namespace dc {

template <class T>
class VoxelSampler {
 public:
  explicit VoxelSampler(const Volume& v)
      : data_(v.voxels<T>().data()),
        nx_(static_cast<int>(v.dims()[0])),
        ny_(static_cast<int>(v.dims()[1])),
        nz_(static_cast<int>(v.dims()[2])),
        sy_(static_cast<std::int64_t>(v.dims()[0])),
        sz_(static_cast<std::int64_t>(v.dims()[0]) * v.dims()[1]) {}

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
  [[nodiscard]] Corners corners(const glm::vec3& p) const {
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

  // Trilinear interpolation of the stored values at p.
  [[nodiscard]] float sample(const glm::vec3& p) const { return blend(corners(p)); }

  [[nodiscard]] static float blend(const Corners& c) {
    const float a = c.v[0] + (c.v[1] - c.v[0]) * c.fx;
    const float b = c.v[2] + (c.v[3] - c.v[2]) * c.fx;
    const float d = c.v[4] + (c.v[5] - c.v[4]) * c.fx;
    const float e = c.v[6] + (c.v[7] - c.v[6]) * c.fx;
    const float f = a + (b - a) * c.fy;
    const float g = d + (e - d) * c.fy;
    return f + (g - f) * c.fz;
  }

  // Central differences of the interpolated field, one voxel each way, in stored units per
  // voxel (computed only when a caller needs a gradient: shading).
  [[nodiscard]] glm::vec3 gradient(const glm::vec3& p) const {
    return 0.5f * glm::vec3(sample(p + glm::vec3(1, 0, 0)) - sample(p - glm::vec3(1, 0, 0)),
                            sample(p + glm::vec3(0, 1, 0)) - sample(p - glm::vec3(0, 1, 0)),
                            sample(p + glm::vec3(0, 0, 1)) - sample(p - glm::vec3(0, 0, 1)));
  }

 private:
  static void axis(float x, int n, int& a, int& b, float& f) {
    const float xc = std::clamp(x, 0.0f, static_cast<float>(n - 1));
    a = std::min(static_cast<int>(xc), std::max(n - 2, 0));
    b = std::min(a + 1, n - 1);
    f = xc - static_cast<float>(a);
  }

  const T* data_;
  int nx_, ny_, nz_;
  std::int64_t sy_, sz_;
};

}  // namespace dc
