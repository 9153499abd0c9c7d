// The non-finite voxel policy (README, "Volumes"): a NaN or ±inf voxel lies outside the data.
// The CPU ray caster's renders of a volume with such voxels are compared with renders of the
// same volume whose non-finite voxels are replaced by a value that cannot contribute: the
// transparent background value B (for MIP B is the data minimum, for MinIP the maximum). The
// finite material keeps two voxels from every non-finite voxel (three with shading, for the
// gradient stencil), so every sample that reads a non-finite voxel reads only B and non-finite
// voxels in the replaced volume; the two renders must then agree to 1e-6 per channel.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "volume/camera.h"
#include "volume/empty_space.h"
#include "volume/histogram.h"
#include "volume/non_finite_test_volume.h"
#include "volume/raycaster.h"

namespace dc::volume {
namespace {

using testing::colourSum;
using testing::kInf;
using testing::kNaN;
using testing::maxAbsDiff;
using testing::shellVolume;
using testing::tentTf;

Camera obliqueCamera(const Volume& v) {
  const auto box = v.worldBounds();
  return orbitCamera(0.5 * (box[0] + box[1]), 70.0, 27.0, 18.0, 40.0, 48, 40);
}

// Every compositing mode, with and without shading, pre- and post-classification and a depth
// cue, renders a volume with NaN/±inf voxels as the volume with those voxels made background.
TEST(NonFiniteVoxels, RenderAsOutsideInEveryMode) {
  struct Case {
    CompositeMode mode;
    float background;
  };
  const Case cases[] = {{CompositeMode::kDvr, 0.0f},      {CompositeMode::kDvr, 1.0f},
                        {CompositeMode::kAdditive, 0.0f}, {CompositeMode::kAdditive, 1.0f},
                        {CompositeMode::kMip, 0.0f},      {CompositeMode::kMinip, 1.0f}};
  for (const Case& c : cases) {
    const Volume bad = shellVolume(c.background, true);
    const Volume ref = shellVolume(c.background, false);
    ASSERT_GT(bad.nonFiniteCount(), 0);
    ASSERT_EQ(ref.nonFiniteCount(), 0);
    const Camera cam = obliqueCamera(bad);
    for (int variant = 0; variant < 4; ++variant) {
      RenderSettings s;
      s.mode = c.mode;
      s.sampleStep = 0.5;
      s.shading = variant == 1;
      s.classification = variant == 2 ? Classification::kPre : Classification::kPost;
      if (variant == 3) s.depthCue.cue = DepthCue::kAtmos;
      auto a = renderRayCast(bad, tentTf(), cam, s);
      auto b = renderRayCast(ref, tentTf(), cam, s);
      ASSERT_TRUE(a && b);
      SCOPED_TRACE(::testing::Message()
                   << toString(c.mode) << " B=" << c.background << " variant " << variant);
      EXPECT_LE(maxAbsDiff(*a, *b), 1e-6);
      EXPECT_GT(colourSum(*b),
                1.0);  // the material is visible: the comparison is not of two blanks
    }
  }
}

// An all-NaN volume renders to an empty (background) image in every mode, without a crash.
TEST(NonFiniteVoxels, AllNaNVolumeRendersEmpty) {
  Volume v = *Volume::allocate({9, 9, 9}, ScalarType::kF32);
  for (float& x : v.voxels<float>()) x = kNaN;
  EXPECT_EQ(v.nonFiniteCount(), v.voxelCount());
  EXPECT_EQ(v.valueRange(), (std::array<double, 2>{0.0, 0.0}));
  EXPECT_FALSE(requireFiniteVoxel(v, "nan.nrrd"));
  const Camera cam = obliqueCamera(v);
  for (CompositeMode m : {CompositeMode::kDvr, CompositeMode::kAdditive, CompositeMode::kMip,
                          CompositeMode::kMinip}) {
    RenderSettings s;
    s.mode = m;
    s.shading = true;
    auto im = renderRayCast(v, tentTf(), cam, s);
    ASSERT_TRUE(im);
    EXPECT_EQ(colourSum(*im), 0.0) << toString(m);
  }
}

// The value range, histogram and percentiles see only the finite voxels, and the count says
// how many were left out.
TEST(NonFiniteVoxels, StatisticsSkipThem) {
  Volume v = *Volume::allocate({6, 1, 1}, ScalarType::kF32);
  const float values[6] = {1.0f, kNaN, 3.0f, kInf, 2.0f, -kInf};
  std::copy(values, values + 6, v.voxels<float>().begin());
  EXPECT_EQ(v.nonFiniteCount(), 3);
  EXPECT_EQ(v.valueRange(), (std::array<double, 2>{1.0, 3.0}));
  const Histogram h = computeHistogram(v, 4);
  EXPECT_EQ(h.total, 3u);
  const double qs[3] = {0.0, 0.5, 1.0};
  EXPECT_EQ(voxelPercentiles(v, qs), (std::vector<double>{1.0, 2.0, 3.0}));
}

// The min-max grid ignores non-finite voxels, and a cell holding only such voxels is never
// visible.
TEST(NonFiniteVoxels, MinMaxGridIgnoresThem) {
  Volume v = *Volume::allocate({17, 9, 9}, ScalarType::kF32);
  auto vox = v.voxels<float>();
  for (std::int64_t n = 0; n < v.voxelCount(); ++n) vox[n] = n % 17 <= 7 ? 0.5f : kNaN;
  vox[static_cast<std::size_t>(v.index(3, 3, 3))] = kInf;
  const MinMaxGrid grid(v);
  ASSERT_EQ(grid.cells().x, 2);
  EXPECT_EQ(grid.minAt(0), 0.5f);
  EXPECT_EQ(grid.maxAt(0), 0.5f);
  EXPECT_GT(grid.minAt(1), grid.maxAt(1));  // voxels 8..16, all NaN
  const TfTable table(tentTf(), v.scaling(), 0.0, 1.0, 1.0);
  const auto visible = grid.visibleCells(table);
  EXPECT_EQ(visible[0], 1);
  EXPECT_EQ(visible[1], 0);
}

}  // namespace
}  // namespace dc::volume
