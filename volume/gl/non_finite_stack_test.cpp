// The texture-stack renderer follows the non-finite voxel policy (README, "Volumes"): a float
// volume with NaN/±inf voxels renders, in every compositing mode, as the same volume with those
// voxels replaced by a transparent background value (the minimum for MIP, the maximum for
// MinIP; volume/non_finite_test_volume.h keeps the material clear of them). Both renders go
// through the same 16-bit textures and float buffer; they must agree to 1/1024 per channel.
#include <cmath>

#include <gtest/gtest.h>

#include "volume/gl/test_support.h"
#include "volume/gl/texture_stack_renderer.h"
#include "volume/non_finite_test_volume.h"

namespace dc::volume::gl {
namespace {

using volume::testing::colourSum;
using volume::testing::maxAbsDiff;

// Every mode, shaded and pre-classified too, renders NaN/±inf voxels as transparent
// background, with finite output.
TEST(TextureStackNonFinite, RendersThemAsOutside) {
  DC_REQUIRE_GL();
  struct Case {
    CompositeMode mode;
    float background;
  };
  const Case cases[] = {{CompositeMode::kDvr, 0.0f},
                        {CompositeMode::kDvr, 1.0f},
                        {CompositeMode::kAdditive, 0.0f},
                        {CompositeMode::kMip, 0.0f},
                        {CompositeMode::kMinip, 1.0f}};
  for (const Case& c : cases) {
    const Volume bad = volume::testing::shellVolume(c.background, true);
    const Volume ref = volume::testing::shellVolume(c.background, false);
    auto rb = TextureStackRenderer::create(bad, volume::testing::tentTf());
    auto rr = TextureStackRenderer::create(ref, volume::testing::tentTf());
    ASSERT_TRUE(rb && rr);
    const auto box = bad.worldBounds();
    const Camera cam = orbitCamera(0.5 * (box[0] + box[1]), 70.0, 27.0, 18.0, 40.0, 48, 40);
    for (int variant = 0; variant < 3; ++variant) {
      RenderSettings s;
      s.mode = c.mode;
      s.sampleStep = 0.5;
      s.shading = variant == 1;
      s.classification = variant == 2 ? Classification::kPre : Classification::kPost;
      auto a = rb->render(cam, s);
      auto b = rr->render(cam, s);
      ASSERT_TRUE(a && b);
      SCOPED_TRACE(::testing::Message()
                   << toString(c.mode) << " B=" << c.background << " variant " << variant);
      EXPECT_LE(maxAbsDiff(*a, *b), 1.0 / 1024);
      EXPECT_GT(colourSum(*b), 1.0);  // the material is visible
    }
  }
}

}  // namespace
}  // namespace dc::volume::gl
