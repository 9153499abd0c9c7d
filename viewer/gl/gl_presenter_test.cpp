#include "viewer/gl/gl_presenter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "viewer/gl/render_context.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// The offscreen context shows an image pixel for pixel (to 8-bit rounding), row 0 on top.
TEST(GlPresenter, OffscreenDrawsImageExactly) {
  auto ctx = makeOffscreenContext(40, 30);
  ASSERT_TRUE(ctx) << ctx.error().str();
  auto presenter = GlPresenter::create();
  ASSERT_TRUE(presenter) << presenter.error().str();
  Image im(40, 30, 3);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      im.at(x, y, 0) = x / 39.0f;
      im.at(x, y, 1) = y / 29.0f;
      im.at(x, y, 2) = 0.5f;
    }
  }
  ASSERT_TRUE(presenter->draw(im, 40, 30));
  ASSERT_TRUE((*ctx)->present());
  const Image back = (*ctx)->readPixels();
  for (int y = 0; y < 30; y += 7) {
    for (int x = 0; x < 40; x += 5) {
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(back.at(x, y, c), im.at(x, y, c), 0.6 / 255) << x << "," << y;
    }
  }
  EXPECT_FALSE((*ctx)->hasQuadBuffer());
}

}  // namespace
}  // namespace dc::viewer
