// Golden images of the texture stack on a tiny head phantom (64², tests/data/golden/). Set
// DEPTHCUE_UPDATE_GOLDEN=1 to rewrite them after an intended change (and look at them).
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "volume/gl/test_support.h"
#include "volume/gl/texture_stack_renderer.h"
#include "volume/phantom.h"

namespace dc::volume::gl {
namespace {

struct GoldenCase {
  const char* name;
  CompositeMode mode;
  Classification cls;
  bool shading;
  DepthCue cue;
  double azimuth;
  double rmseTolerance;  // per image: 8-bit quantisation plus rasteriser differences
  double maxTolerance;
};

class GoldenImage : public ::testing::TestWithParam<GoldenCase> {};

// Each rendering matches its stored golden image within that image's RMSE and max tolerance.
TEST_P(GoldenImage, MatchesStoredImage) {
  DC_REQUIRE_GL();
  const GoldenCase& g = GetParam();
  auto phantom = makeHeadPhantom({32, 32, 32});
  ASSERT_TRUE(phantom);
  auto tf = TransferFunction::preset("phantom");
  ASSERT_TRUE(tf);
  if (g.mode == CompositeMode::kAdditive) {
    tf = TransferFunction({{-1000, glm::dvec3(1)}}, {{-1000, 0}, {0, 0.5}, {2500, 1.0}});
  } else if (g.mode == CompositeMode::kMinip) {  // air is on every ray: negate the head
    for (auto& v : phantom->volume.voxels<std::int16_t>()) v = static_cast<std::int16_t>(-v);
    tf = TransferFunction({{-2500, {1, 1, 0.5}}, {-1000, {0.6, 0.3, 0.3}}, {0, {0.1, 0.1, 0.2}}},
                          {{-2500, 1.0}, {1000, 0.5}});
  }
  auto r = TextureStackRenderer::create(phantom->volume, *tf);
  ASSERT_TRUE(r) << r.error().str();
  RenderSettings s;
  s.mode = g.mode;
  s.classification = g.cls;
  s.shading = g.shading;
  s.depthCue.cue = g.cue;
  const Camera cam = orbitCamera({15.5, 15.5, 15.5}, 62.0, g.azimuth, 20.0, 30.0, 64, 64);
  auto img = r->render(cam, s);
  ASSERT_TRUE(img) << img.error().str();
  const std::string path =
      std::string(DEPTHCUE_SOURCE_DIR) + "/tests/data/golden/stack_" + g.name + ".png";
  if (const char* u = std::getenv("DEPTHCUE_UPDATE_GOLDEN"); u != nullptr && u[0] == '1') {
    ASSERT_TRUE(writeImage(path, *img));
    GTEST_SKIP() << "wrote " << path;
  }
  auto golden = readImage(path);
  ASSERT_TRUE(golden) << golden.error().str();
  const auto e = testing::compareImages(*img, *golden);
  EXPECT_LE(e.rmse, g.rmseTolerance) << g.name;
  EXPECT_LE(e.max, g.maxTolerance) << g.name;
}

INSTANTIATE_TEST_SUITE_P(
    Stack, GoldenImage,
    ::testing::Values(GoldenCase{"dvr_post", CompositeMode::kDvr, Classification::kPost, false,
                                 DepthCue::kNone, 30.0, 0.01, 0.1},
                      GoldenCase{"dvr_pre_shaded", CompositeMode::kDvr, Classification::kPre, true,
                                 DepthCue::kNone, 120.0, 0.01, 0.1},
                      GoldenCase{"mip", CompositeMode::kMip, Classification::kPost, false,
                                 DepthCue::kNone, 30.0, 0.01, 0.1},
                      GoldenCase{"minip", CompositeMode::kMinip, Classification::kPost, false,
                                 DepthCue::kNone, 75.0, 0.01, 0.1},
                      GoldenCase{"additive", CompositeMode::kAdditive, Classification::kPost, false,
                                 DepthCue::kNone, 0.0, 0.01, 0.1},
                      GoldenCase{"dvr_chromo", CompositeMode::kDvr, Classification::kPost, true,
                                 DepthCue::kChromo, 200.0, 0.01, 0.1},
                      GoldenCase{"mip_atmos", CompositeMode::kMip, Classification::kPost, false,
                                 DepthCue::kAtmos, 300.0, 0.01, 0.1}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace dc::volume::gl
