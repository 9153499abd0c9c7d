// Two co-registered volumes: one grid or resampled through the world transforms, refused when
// they do not overlap; and dual-modality DVR (seed 000 eq. 5) routing each modality.
#include "volume/volume_pair.h"

#include <gtest/gtest.h>

#include "volume/focus_context.h"
#include "volume/seed000_test_scene.h"
#include "volume/two_stage.h"

namespace dc::volume {
namespace {

using testing::contextTf;
using testing::faceOnCamera;
using testing::focusTf;
using testing::maxDiff;
using testing::shellVolume;

// A linear field f(world) = x + 2y + 3z on a grid of the given spacing and origin.
Volume linearField(int n, double spacing, glm::dvec3 origin) {
  Volume v = *Volume::allocate({n, n, n}, ScalarType::kF32, "linear");
  v.setSpacingOrigin(glm::dvec3(spacing), origin);
  auto vox = v.voxels<float>();
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 w = origin + spacing * glm::dvec3(i, j, k);
        vox[i + n * (j + static_cast<std::size_t>(n) * k)] =
            static_cast<float>(w.x + 2 * w.y + 3 * w.z);
      }
  return v;
}

// On one grid the second volume is read voxel for voxel.
TEST(VolumePair, SameGridReadsTheSameVoxel) {
  const Volume a = linearField(8, 1.0, {0, 0, 0});
  const Volume b = linearField(8, 1.0, {0, 0, 0});
  const auto pair = VolumePair::make(a, b, "a.nii", "b.nii", true);
  ASSERT_TRUE(pair) << pair.error().str();
  EXPECT_EQ(pair->grid(), PairGrid::kSame);
  EXPECT_FLOAT_EQ(pair->secondValue({2, 3, 4}, {99, 99, 99}), 2 + 6 + 12);
}

// On different grids the second volume is resampled at the world position (exact for a
// linear field inside its box) and is NaN outside its box.
TEST(VolumePair, DifferentGridsResampleThroughWorld) {
  const Volume a = linearField(16, 1.0, {0, 0, 0});
  const Volume b = linearField(6, 2.5, {1.0, 1.0, 1.0});
  const auto pair = VolumePair::make(a, b, "anat.nii", "func.nii");
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->grid(), PairGrid::kResampled);
  EXPECT_GT(pair->overlap(), 0.4);
  const glm::vec3 w(4.3f, 5.1f, 7.7f);
  EXPECT_NEAR(pair->secondValue({0, 0, 0}, w), 4.3 + 10.2 + 23.1, 1e-3);
  EXPECT_TRUE(std::isnan(pair->secondValue({0, 0, 0}, {-0.5f, 2.0f, 2.0f})));
}

// Volumes that do not overlap, or that must share a grid and do not, are refused naming the
// second source.
TEST(VolumePair, RefusesNonOverlappingOrMismatchedGrids) {
  const Volume a = linearField(8, 1.0, {0, 0, 0});
  const Volume far = linearField(8, 1.0, {100, 0, 0});
  auto p = VolumePair::make(a, far, "a.nii", "far.nii");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().file, "far.nii");
  EXPECT_NE(p.error().message.find("does not overlap"), std::string::npos);
  const Volume coarse = linearField(4, 2.0, {0, 0, 0});
  p = VolumePair::make(a, coarse, "a.nii", "coarse.nii", true);
  ASSERT_FALSE(p);
  EXPECT_NE(p.error().message.find("4x4x4"), std::string::npos);
}

// Dual modality at ω' = 1 everywhere shows only the focus modality through the focus
// function, at ω' = 0 only the context one; swapping the modalities swaps the volumes.
TEST(DualModality, EachModalityGoesThroughItsFunction) {
  const Volume ctx = shellVolume(24, 0.0f);
  const Volume foc = shellVolume(24, 1.7f);
  const auto pair = VolumePair::make(ctx, foc, "ctx", "foc", true);
  ASSERT_TRUE(pair);
  const Camera cam = faceOnCamera(ctx, 24);
  RenderSettings s;
  s.terminationOpacity = 1.0;
  s.threads = 2;
  const RayCaster rc(ctx, contextTf());
  const auto render = [&](const FocusContext& fc, double w) {
    RoiParams p;
    p.l = p.h = w;
    SampleHooks h = fc.hooks(DoubleConeRoi::forCamera(p, ctx, cam), true, s);
    return *rc.render(cam, s, h);
  };
  const FocusContext dual(*pair, contextTf(), focusTf(), 0.0, false);
  EXPECT_LT(maxDiff(render(dual, 1.0), *RayCaster(foc, focusTf()).render(cam, s)), 1e-3);
  EXPECT_LT(maxDiff(render(dual, 0.0), *RayCaster(ctx, contextTf()).render(cam, s)), 1e-3);
  const FocusContext swapped(*pair, contextTf(), focusTf(), 0.0, true);
  EXPECT_LT(maxDiff(render(swapped, 1.0), *RayCaster(ctx, focusTf()).render(cam, s)), 1e-3);
  EXPECT_LT(maxDiff(render(swapped, 0.0), *RayCaster(foc, contextTf()).render(cam, s)), 1e-3);
}

// Two-stage dual-modality rendering over resampled grids equals its single pass.
TEST(DualModality, TwoStageEqualsSinglePassOnResampledGrids) {
  const Volume anat = shellVolume(32, 0.0f);
  Volume func = shellVolume(12, 2.0f);
  func.setSpacingOrigin(glm::dvec3(2.4), {2.0, 1.0, 3.0});
  const auto pair = VolumePair::make(anat, func, "anat", "func");
  ASSERT_TRUE(pair);
  const FocusContext dual(*pair, contextTf(), focusTf(), 0.01, false);
  const RayCaster rc(anat, contextTf(), 2);
  RenderSettings s;
  s.sampleStep = 1.0;
  s.threads = 2;
  const Camera cam = faceOnCamera(anat, 32);
  const TwoStageRenderer r(rc, dual, s);
  RoiParams p;
  p.r0 = p.a0 = 0.3;
  p.l = 0.1;
  p.h = 0.9;
  const auto roi = DoubleConeRoi::forCamera(p, anat, cam);
  const auto base = r.base(cam, 4, 0.1f);
  ASSERT_TRUE(base);
  const auto two = r.supplemental(*base, cam, roi);
  ASSERT_TRUE(two);
  EXPECT_LT(maxDiff(*two, *r.singlePass(cam, roi)), 1e-5);
}

}  // namespace
}  // namespace dc::volume
