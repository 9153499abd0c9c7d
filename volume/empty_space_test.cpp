// Tests of the empty-space distance (MinMaxGrid::emptyDistance): it is the chessboard
// distance to the nearest visible cell, found by brute force, capped where none is near.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "volume/empty_space.h"

namespace dc::volume {
namespace {

MinMaxGrid gridOfCells(int nx, int ny, int nz) {
  auto v = Volume::allocate(
      {nx * MinMaxGrid::kCell + 1, ny * MinMaxGrid::kCell + 1, nz * MinMaxGrid::kCell + 1},
      ScalarType::kU8, "cells");
  EXPECT_TRUE(v);
  return MinMaxGrid(*v, 1);
}

// Random sparse visible cells on a non-cubic grid: every cell's distance is the brute-force
// minimum of max(|Δx|, |Δy|, |Δz|) over the visible cells.
TEST(EmptyDistance, IsTheChessboardDistanceToTheNearestVisibleCell) {
  const MinMaxGrid grid = gridOfCells(13, 7, 10);
  const glm::ivec3 n = grid.cells();
  ASSERT_EQ(n, glm::ivec3(13, 7, 10));
  std::mt19937 rng(5);
  std::vector<std::uint8_t> visible(static_cast<std::size_t>(n.x) * n.y * n.z);
  for (auto& v : visible) v = rng() % 97 == 0 ? 1 : 0;
  visible[grid.cellIndex(0, 0, 0)] = 1;
  const std::vector<std::uint8_t> d = grid.emptyDistance(visible);
  for (int z = 0; z < n.z; ++z)
    for (int y = 0; y < n.y; ++y)
      for (int x = 0; x < n.x; ++x) {
        int best = MinMaxGrid::kMaxDistance;
        for (int c = 0; c < n.z; ++c)
          for (int b = 0; b < n.y; ++b)
            for (int a = 0; a < n.x; ++a)
              if (visible[grid.cellIndex(a, b, c)])
                best =
                    std::min(best, std::max({std::abs(a - x), std::abs(b - y), std::abs(c - z)}));
        ASSERT_EQ(d[grid.cellIndex(x, y, z)], best) << x << " " << y << " " << z;
      }
}

// Without any visible cell every distance is the cap (a ray may leave the grid at once); one
// visible cell gives 0 there and 1 at its 26 neighbours.
TEST(EmptyDistance, CapsWhereNothingIsVisible) {
  const MinMaxGrid grid = gridOfCells(6, 6, 6);
  std::vector<std::uint8_t> visible(216, 0);
  for (std::uint8_t v : grid.emptyDistance(visible)) ASSERT_EQ(v, MinMaxGrid::kMaxDistance);
  visible[grid.cellIndex(2, 3, 4)] = 1;
  const auto d = grid.emptyDistance(visible);
  EXPECT_EQ(d[grid.cellIndex(2, 3, 4)], 0);
  EXPECT_EQ(d[grid.cellIndex(3, 4, 5)], 1);
  EXPECT_EQ(d[grid.cellIndex(0, 0, 0)], 4);
}

}  // namespace
}  // namespace dc::volume
