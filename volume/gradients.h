// Central-difference gradients quantised to 16-bit normals (seed 004 §5.2.3, the
// VolumeNormals class). Computed only when a caller asks for them: nothing in loading does.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/volume.h"

namespace dc::volume {

// One voxel's gradient: the unit normal's components as signed 16-bit (±32767 = ±1), and the
// magnitude as unsigned 16-bit (65535 = Gradients::maxMagnitude). A voxel with no gradient
// (constant neighbourhood, or a non-finite value among its neighbours) has all four zero: "no
// normal", never NaN.
struct QuantisedGradient {
  std::int16_t nx = 0, ny = 0, nz = 0;
  std::uint16_t magnitude = 0;
};

struct Gradients {
  Dims dims{0, 0, 0};
  double maxMagnitude = 0.0;              // largest |∇v| in scaled value per world unit
  std::vector<QuantisedGradient> voxels;  // x fastest, like Volume

  [[nodiscard]] bool hasNormal(std::int64_t index) const;
  // Unit normal along increasing value, or (0,0,0) where there is none.
  [[nodiscard]] glm::dvec3 normal(std::int64_t index) const;
  [[nodiscard]] double magnitude(std::int64_t index) const;
};

// ∇v of the scaled values in world coordinates: central differences inside, one-sided at
// the borders (a dimension of 1 has zero derivative), mapped through the inverse transpose
// of worldFromVoxel's linear part. Multi-threaded over slices (threads 0: all cores).
[[nodiscard]] Result<Gradients> computeGradients(const Volume& volume, int threads = 0);

}  // namespace dc::volume
