#include "volume/gl/texture_stack_renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/gl/test_support.h"
#include "volume/phantom.h"

namespace dc::gl {
namespace {

using testing::compareImages;
using testing::flatTf;
using testing::makeVolume;
using testing::orthoCamera;

RenderSettings settingsFor(CompositeMode mode, Classification cls = Classification::kPost,
                           double step = 1.0) {
  RenderSettings s;
  s.mode = mode;
  s.classification = cls;
  s.sampleStep = step;
  return s;
}

// A face-on constant slab of opacity α per unit length and thickness L composites to
// A = 1 − (1 − α)^L, at one and at several slices per voxel, pre- and post-classified.
TEST(TextureStack, ConstantSlabMatchesClosedForm) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({12, 12, 6}, [](int, int, int) { return 100; });
  const double alpha = 0.2;
  auto r = TextureStackRenderer::create(vol, flatTf(alpha, {0.5, 1.0, 0.25}));
  ASSERT_TRUE(r) << r.error().str();
  const double expected = 1.0 - std::pow(1.0 - alpha, 6.0);
  for (auto cls : {Classification::kPost, Classification::kPre}) {
    for (double step : {1.0, 0.5, 0.25}) {
      auto img = r->render(orthoCamera({5.5, 5.5, 2.5}, {0, 0, 1}, 4.0, 8),
                           settingsFor(CompositeMode::kDvr, cls, step));
      ASSERT_TRUE(img) << img.error().str();
      EXPECT_NEAR(img->at(4, 4, 1), expected, 2e-4) << toString(cls) << " step " << step;
      EXPECT_NEAR(img->at(4, 4, 0), 0.5 * expected, 2e-4);
      EXPECT_NEAR(img->at(4, 4, 3), 1.0, 1e-6);  // opaque default background
    }
  }
}

// Seen at 30° off the slab normal the path is L/cos 30°, and the per-slice correction uses it.
TEST(TextureStack, ObliqueSlabUsesPathLength) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({48, 48, 6}, [](int, int, int) { return 100; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.1));
  ASSERT_TRUE(r);
  const double th = glm::radians(30.0);
  auto img = r->render(orthoCamera({23.5, 23.5, 2.5}, {std::sin(th), 0, std::cos(th)}, 4.0, 8),
                       settingsFor(CompositeMode::kDvr));
  ASSERT_TRUE(img);
  EXPECT_EQ(r->lastAxis(), 2);
  const double expected = 1.0 - std::pow(0.9, 6.0 / std::cos(th));
  EXPECT_NEAR(img->at(4, 4, 1), expected, 5e-4);
}

// Opacity 0 shows the background exactly; opacity 1 shows the nearest slice's colour.
TEST(TextureStack, OpacityZeroAndOne) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({8, 8, 8}, [](int, int, int k) { return k < 4 ? 0 : 1000; });
  RenderSettings s = settingsFor(CompositeMode::kDvr);
  s.background = {0.1, 0.2, 0.3, 1.0};
  auto zero = TextureStackRenderer::create(vol, flatTf(0.0));
  ASSERT_TRUE(zero);
  auto img = zero->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, 1}, 3.0, 6), s);
  ASSERT_TRUE(img);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img->at(3, 3, c), s.background[c], 1e-6);
  // Near half (k ≥ 4 faces the camera at +z) red, far half green, both opaque.
  TransferFunction tf({{0, {0, 1, 0}}, {1000, {1, 0, 0}}}, {{0, 1.0}});
  auto one = TextureStackRenderer::create(vol, tf);
  ASSERT_TRUE(one);
  for (auto cls : {Classification::kPost, Classification::kPre}) {
    s.classification = cls;
    img = one->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, 1}, 3.0, 6), s);
    ASSERT_TRUE(img);
    EXPECT_NEAR(img->at(3, 3, 0), 1.0, 1e-4);
    EXPECT_NEAR(img->at(3, 3, 1), 0.0, 1e-4);
    img = one->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, -1}, 3.0, 6), s);
    ASSERT_TRUE(img);
    EXPECT_NEAR(img->at(3, 3, 1), 1.0, 1e-4);
  }
}

}  // namespace
}  // namespace dc::gl
