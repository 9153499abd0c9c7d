#include "volume/gl/offscreen_context.h"

#include <gtest/gtest.h>

#include "volume/gl/gl.h"

// Mesa keeps per-thread and per-screen state alive until exit; LeakSanitizer (asan preset)
// would report it as ours. Only allocations made inside libOSMesa are suppressed.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}

namespace dc::volume::gl {
namespace {

// A cleared offscreen framebuffer reads back as the clear colour, with row 0 at the top.
TEST(OffscreenContext, ClearReadsBackTopDown) {
  auto ctx = OffscreenContext::create(32, 24);
  ASSERT_TRUE(ctx) << ctx.error().str();
  EXPECT_NE(ctx->description().find("4.5"), std::string::npos) << ctx->description();
  glClearColor(0.2f, 0.4f, 0.6f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // Paint the bottom 4 rows (GL's y = 0 .. 3) white through a scissor.
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 0, 32, 4);
  glClearColor(1, 1, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  Image img = ctx->readPixels();
  ASSERT_EQ(img.width, 32);
  ASSERT_EQ(img.height, 24);
  ASSERT_EQ(img.channels, 4);
  EXPECT_NEAR(img.at(5, 0, 0), 0.2f, 1.0f / 255);
  EXPECT_NEAR(img.at(5, 0, 1), 0.4f, 1.0f / 255);
  EXPECT_NEAR(img.at(5, 0, 2), 0.6f, 1.0f / 255);
  EXPECT_NEAR(img.at(5, 0, 3), 1.0f, 1.0f / 255);
  EXPECT_NEAR(img.at(31, 23, 0), 1.0f, 1.0f / 255);
  EXPECT_NEAR(img.at(0, 20, 2), 1.0f, 1.0f / 255);
  EXPECT_NEAR(img.at(0, 19, 2), 0.6f, 1.0f / 255);
}

// Resizing changes the read-back size and rendering still works afterwards.
TEST(OffscreenContext, ResizeKeepsWorking) {
  auto ctx = OffscreenContext::create(8, 8);
  ASSERT_TRUE(ctx) << ctx.error().str();
  ASSERT_TRUE(ctx->resize(17, 5));
  glViewport(0, 0, 17, 5);
  glClearColor(0, 1, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  Image img = ctx->readPixels();
  ASSERT_EQ(img.width, 17);
  ASSERT_EQ(img.height, 5);
  EXPECT_NEAR(img.at(16, 4, 1), 1.0f, 1e-6);
  EXPECT_NEAR(img.at(16, 4, 0), 0.0f, 1e-6);
}

// Impossible framebuffer sizes are refused with an error, not a crash.
TEST(OffscreenContext, RejectsBadSizes) {
  for (auto [w, h] : {std::pair{0, 8}, {8, -1}, {100000, 4}}) {
    auto ctx = OffscreenContext::create(w, h);
    ASSERT_FALSE(ctx);
    EXPECT_EQ(ctx.error().code, ErrorCode::kBadUsage);
  }
  auto ctx = OffscreenContext::create(4, 4);
  ASSERT_TRUE(ctx);
  EXPECT_FALSE(ctx->resize(0, 4));
}

// Two contexts can live at once and each renders into its own buffer when made current.
TEST(OffscreenContext, TwoContextsAreIndependent) {
  auto a = OffscreenContext::create(4, 4);
  auto b = OffscreenContext::create(4, 4);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(a->makeCurrent());
  glClearColor(1, 0, 0, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  glFinish();
  ASSERT_TRUE(b->makeCurrent());
  glClearColor(0, 0, 1, 1);
  glClear(GL_COLOR_BUFFER_BIT);
  EXPECT_NEAR(b->readPixels().at(0, 0, 2), 1.0f, 1e-6);
  ASSERT_TRUE(a->makeCurrent());
  EXPECT_NEAR(a->readPixels().at(0, 0, 0), 1.0f, 1e-6);
}

}  // namespace
}  // namespace dc::volume::gl
