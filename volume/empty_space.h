// Empty-space skipping: a grid of macro-cells holding the min and max stored value that
// trilinear interpolation can see inside each cell, built once per volume; a transfer
// function (or a MIP/MinIP running extreme) then marks which cells can be skipped.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/tf_table.h"
#include "volume/volume.h"

namespace dc::volume {

class MinMaxGrid {
 public:
  static constexpr int kCell = 8;  // voxels per cell edge

  MinMaxGrid() = default;
  // Cell (a, b, c) covers voxel positions [a·8, (a+1)·8] on x (likewise y, z), the outer
  // cells reaching to the volume's edge; its range includes every finite voxel a sample
  // inside it interpolates from (both ends, so neighbouring cells overlap by one voxel).
  // A cell with no finite voxel has min > max.
  explicit MinMaxGrid(const Volume& volume, int threads = 0);

  [[nodiscard]] const glm::ivec3& cells() const { return cells_; }
  [[nodiscard]] int cellIndex(int a, int b, int c) const {
    return a + cells_.x * (b + cells_.y * c);
  }
  [[nodiscard]] float minAt(int i) const { return min_[i]; }
  [[nodiscard]] float maxAt(int i) const { return max_[i]; }
  // One byte per cell: 1 where the transfer function gives some sample in it opacity.
  [[nodiscard]] std::vector<std::uint8_t> visibleCells(const TfTable& table) const;
  // Per cell, the chessboard distance in cells to the nearest visible one (0 for a visible
  // cell, at most kMaxDistance, also where none is visible): every cell less than d away is
  // empty, so a ray may jump over the whole (2d − 1)³ block of cells around it at once.
  static constexpr int kMaxDistance = 255;
  [[nodiscard]] std::vector<std::uint8_t> emptyDistance(
      const std::vector<std::uint8_t>& visible) const;
  [[nodiscard]] std::size_t byteSize() const { return (min_.size() + max_.size()) * sizeof(float); }

 private:
  glm::ivec3 cells_{0};
  std::vector<float> min_, max_;
};

}  // namespace dc::volume
