// Two co-registered volumes (seed 000's dual modality; seed 003's PET/CT): the first is the
// grid the ray caster marches, the second is sampled at the same points, either voxel for
// voxel when both share one grid or resampled through the world transforms.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/sampler.h"
#include "volume/volume.h"

namespace dc::volume {

enum class PairGrid {
  kSame,       // one grid: dims and worldFromVoxel agree
  kResampled,  // different grids: the second sampled through secondVoxelFromWorld
};

class VolumePair {
 public:
  // Both volumes must outlive the pair. Refused (naming the sources): volumes whose world
  // boxes do not overlap, or with requireSameGrid, grids that differ.
  [[nodiscard]] static Result<VolumePair> make(const Volume& first, const Volume& second,
                                               std::string_view firstName,
                                               std::string_view secondName,
                                               bool requireSameGrid = false);

  [[nodiscard]] const Volume& first() const { return *first_; }
  [[nodiscard]] const Volume& second() const { return *second_; }
  [[nodiscard]] PairGrid grid() const { return grid_; }
  // The fraction of the first volume's box that the second one covers.
  [[nodiscard]] double overlap() const { return overlap_; }

  // The second volume's physical value at a sample of the first (its voxel position and world
  // position); NaN outside the second volume's box or where it is not finite.
  [[nodiscard]] float secondValue(const glm::vec3& firstVoxel, const glm::vec3& world) const;

 private:
  using Sampler = std::variant<VoxelSampler<std::uint8_t>, VoxelSampler<std::int16_t>,
                               VoxelSampler<std::uint16_t>, VoxelSampler<float>>;
  VolumePair(const Volume& first, const Volume& second, PairGrid grid, double overlap);
  static Sampler makeSampler(const Volume& v);

  const Volume* first_;
  const Volume* second_;
  PairGrid grid_;
  double overlap_;
  Sampler sampler_;
  glm::mat4 secondVoxelFromWorld_;
  glm::vec3 hi_;  // the second grid's cell box in voxels is [−½, hi_]
  float slope_, intercept_;
};

}  // namespace dc::volume
