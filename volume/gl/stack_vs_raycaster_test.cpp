// The texture stack against the CPU reference ray caster (1/8-voxel steps) on a small head
// phantom: per mode and setting the RMSE (on [0, 1]) must stay within a stated bound.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "volume/gl/test_support.h"
#include "volume/gl/texture_stack_renderer.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"

namespace dc::volume::gl {
namespace {

struct Case {
  const char* name;
  CompositeMode mode;
  Classification cls;
  bool shading;
  DepthCue cue;
  double azimuth, elevation;
  double rmseBound;
};

class StackVsRayCaster : public ::testing::TestWithParam<Case> {};

// The stack at default settings is within the case's RMSE bound of the reference image.
TEST_P(StackVsRayCaster, WithinRmseBound) {
  DC_REQUIRE_GL();
  const Case& c = GetParam();
  auto phantom = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(phantom);
  if (c.mode == CompositeMode::kMinip) {
    // The head in air has air on every ray; MinIP of the negated head shows its structure.
    for (auto& v : phantom->volume.voxels<std::int16_t>()) v = static_cast<std::int16_t>(-v);
  }
  const Volume& vol = phantom->volume;
  auto tf = TransferFunction::preset("phantom");
  ASSERT_TRUE(tf);
  if (c.mode == CompositeMode::kAdditive) {  // X-ray-like, strong enough to be far from black
    tf = TransferFunction({{-1000, glm::dvec3(1)}}, {{-1000, 0}, {0, 0.5}, {2500, 1.0}});
  } else if (c.mode == CompositeMode::kMinip) {
    tf = TransferFunction({{-2500, {1, 1, 0.5}}, {-1000, {0.6, 0.3, 0.3}}, {0, {0.1, 0.1, 0.2}}},
                          {{-2500, 1.0}, {1000, 0.5}});
  }
  RenderSettings s;
  s.mode = c.mode;
  s.classification = c.cls;
  s.shading = c.shading;
  s.depthCue.cue = c.cue;
  const Camera cam = orbitCamera({23.5, 23.5, 23.5}, 90.0, c.azimuth, c.elevation, 35.0, 96, 96);
  auto stack = TextureStackRenderer::create(vol, *tf);
  ASSERT_TRUE(stack) << stack.error().str();
  auto img = stack->render(cam, s);
  ASSERT_TRUE(img) << img.error().str();
  RenderSettings ref = s;
  ref.sampleStep = 0.125;
  ref.terminationOpacity = 1.0;
  auto expected = renderRayCast(vol, *tf, cam, ref);
  ASSERT_TRUE(expected) << expected.error().str();
  const auto e = testing::compareImages(*img, *expected);
  if (std::getenv("DC_DUMP")) {
    (void)writeImage(std::string("/tmp/cmp_") + c.name + "_stack.png", *img);
    (void)writeImage(std::string("/tmp/cmp_") + c.name + "_ref.png", *expected);
  }
  std::printf("%-16s rmse %.4f max %.4f\n", c.name, e.rmse, e.max);
  EXPECT_LE(e.rmse, c.rmseBound) << c.name << " max " << e.max;
}

INSTANTIATE_TEST_SUITE_P(
    Phantom, StackVsRayCaster,
    ::testing::Values(
        Case{"dvr_post", CompositeMode::kDvr, Classification::kPost, false, DepthCue::kNone, 30, 20,
             0.02},
        Case{"dvr_pre", CompositeMode::kDvr, Classification::kPre, false, DepthCue::kNone, 30, 20,
             0.02},
        Case{"dvr_post_shaded", CompositeMode::kDvr, Classification::kPost, true, DepthCue::kNone,
             45, 45, 0.02},
        Case{"dvr_pre_shaded", CompositeMode::kDvr, Classification::kPre, true, DepthCue::kNone,
             135, -30, 0.02},
        Case{"mip", CompositeMode::kMip, Classification::kPost, false, DepthCue::kNone, 30, 20,
             0.02},
        Case{"minip", CompositeMode::kMinip, Classification::kPost, false, DepthCue::kNone, 10, 5,
             0.02},
        Case{"additive", CompositeMode::kAdditive, Classification::kPost, false, DepthCue::kNone,
             60, 10, 0.02},
        Case{"dvr_chromo", CompositeMode::kDvr, Classification::kPost, false, DepthCue::kChromo,
             200, 20, 0.02},
        // The depth of a MIP's maximum jumps between equal values on the skull's front and
        // back (ill-posed), so the darkening differs pixel by pixel: a looser bound.
        Case{"mip_atmos", CompositeMode::kMip, Classification::kPost, false, DepthCue::kAtmos, 300,
             20, 0.03},
        Case{"diagonal", CompositeMode::kDvr, Classification::kPost, true, DepthCue::kNone, 45,
             35.26438968, 0.02},
        Case{"along_axis", CompositeMode::kDvr, Classification::kPost, false, DepthCue::kNone, 0, 0,
             0.02}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace dc::volume::gl
