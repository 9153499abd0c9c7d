#include "volume/gl/slice_stack.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace dc::volume::gl {
namespace {

// Spans cover 0 .. n−1, respect the limit and share exactly their boundary voxel.
TEST(SliceStack, SplitAxisSharesBoundaries) {
  for (int limit : {2, 3, 8, 64}) {
    for (int n : {1, 2, 7, 8, 9, 63, 64, 65, 200}) {
      auto spans = splitAxis(n, limit);
      ASSERT_FALSE(spans.empty());
      EXPECT_EQ(spans.front().first, 0);
      EXPECT_EQ(spans.back().last, n - 1);
      for (std::size_t i = 0; i < spans.size(); ++i) {
        EXPECT_LE(spans[i].size(), limit);
        if (i > 0) {
          EXPECT_EQ(spans[i].first, spans[i - 1].last);
        }
      }
      if (n <= limit) {
        EXPECT_EQ(spans.size(), 1u);
      }
    }
  }
}

// Tiling slices stand for equal parts of the cell box; non-tiling ones hit every voxel plane.
TEST(SliceStack, SlicePositions) {
  auto p = slicePositions(4, 1);
  EXPECT_EQ(p, (std::vector<double>{0, 1, 2, 3}));
  p = slicePositions(2, 2);
  EXPECT_EQ(p, (std::vector<double>{-0.25, 0.25, 0.75, 1.25}));
  p = slicePositions(3, 2, false);
  EXPECT_EQ(p, (std::vector<double>{0, 0.5, 1, 1.5, 2}));
  EXPECT_EQ(slicePositions(1, 3, false).size(), 1u);
  LayerPair lp = layersAt(-0.25, 2);
  EXPECT_EQ(lp.layer0, 0);
  EXPECT_EQ(lp.layer1, 1);
  EXPECT_FLOAT_EQ(lp.frac, 0.0f);
  lp = layersAt(1.25, 2);
  EXPECT_EQ(lp.layer0, 1);
  EXPECT_EQ(lp.layer1, 1);
  lp = layersAt(0.0, 1);
  EXPECT_EQ(lp.layer0, 0);
  EXPECT_EQ(lp.layer1, 0);
}

// The stack facing the view is chosen (also for anisotropic and rotated voxels), and slices
// are ordered back to front, on both sides of an eye inside the volume.
TEST(SliceStack, AxisChoiceAndOrder) {
  const glm::dmat4 iso(1.0);
  EXPECT_EQ(dominantAxis({0, 0, -1}, iso), 2);
  EXPECT_EQ(dominantAxis({0.9, 0.1, 0.3}, iso), 0);
  EXPECT_EQ(dominantAxis({0.1, -0.9, 0.3}, iso), 1);
  const glm::dmat4 rot = glm::rotate(glm::dmat4(1.0), glm::radians(90.0), glm::dvec3(0, 1, 0));
  EXPECT_EQ(dominantAxis({1, 0, 0}, rot), 2);
  SlicePlanes sp = slicePlanes(glm::scale(glm::dmat4(1.0), glm::dvec3(1, 1, 2.5)), 2);
  EXPECT_NEAR(sp.voxelDistance, 2.5, 1e-12);
  EXPECT_NEAR(sp.normal.z, 1.0, 1e-12);
  const std::vector<double> pos{0, 1, 2, 3};
  EXPECT_EQ(backToFront(pos, true, 1.0, 0), (std::vector<int>{3, 2, 1, 0}));
  EXPECT_EQ(backToFront(pos, true, -1.0, 0), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(backToFront(pos, false, 0, -5.0), (std::vector<int>{3, 2, 1, 0}));
  auto inside = backToFront(pos, false, 0, 1.2);
  EXPECT_EQ(inside.front(), 3);
  EXPECT_EQ(inside.back(), 1);
}

// Brick texels are the normalised voxel values in u, v, layer order; gradients are central
// differences clamped at the edge.
TEST(SliceStack, BrickTexels) {
  Volume v = *Volume::allocate({3, 2, 2}, ScalarType::kF32);
  auto vox = v.voxels<float>();
  for (std::size_t i = 0; i < vox.size(); ++i) vox[i] = static_cast<float>(i);
  BrickBox b{0, {0, 1}, {1, 1}, {1, 2}};  // stack along x: u = y, v = z, layers = x 1..2
  auto t = scalarTexels(v, b, 0.0, 11.0);
  ASSERT_EQ(t.size(), 4u);
  // texel (u = y, v = z = 1, layer = x): value x + 3y + 6z.
  EXPECT_EQ(t[0], std::lround((1 + 6) / 11.0 * 65535));
  EXPECT_EQ(t[1], std::lround((1 + 3 + 6) / 11.0 * 65535));
  EXPECT_EQ(t[2], std::lround((2 + 6) / 11.0 * 65535));
  auto g = gradientTexels(v, {2, {0, 2}, {0, 1}, {0, 0}}, 0.0, 11.0);
  ASSERT_EQ(g.size(), 3u * 6u);
  EXPECT_EQ(g[0], std::lround(0.5 * 1 / 11.0 * 32767));  // x at the edge: (1 − 0)/2
  EXPECT_EQ(g[3], std::lround(1.0 / 11.0 * 32767));      // x inside: (2 − 0)/2
  EXPECT_EQ(g[2], std::lround(0.5 * 6 / 11.0 * 32767));  // z clamped: (6 − 0)/2
  std::vector<glm::vec4> table{{1, 0, 0, 0}, {0, 1, 0, 1}};
  auto c = classifiedTexels(v, {2, {0, 0}, {0, 0}, {0, 0}}, 0.0, 11.0, table);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[3], 0);  // value 0 → α 0, premultiplied colour 0
  EXPECT_EQ(c[0], 0);
}

}  // namespace
}  // namespace dc::volume::gl
