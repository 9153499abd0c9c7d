// The GLFW window context: GLFW's key and button codes reach the viewer as the interface's own,
// and windows open, close and open again in one process (GLFW initialised once).
#include "viewer/gl/glfw_window_context.h"

#include <cstdlib>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "viewer/gl/gl_presenter.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// Every key the viewer and the study act on maps to its own code (both Enters to kEnter);
// other keys to kOther.
TEST(GlfwWindowContext, TranslatesTheKeysTheViewerUses) {
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_ENTER), Key::kEnter);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_SPACE), Key::kSpace);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_BACKSPACE), Key::kBackspace);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_ESCAPE), Key::kEscape);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_UP), Key::kUp);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_DOWN), Key::kDown);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_PAGE_UP), Key::kPageUp);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_PAGE_DOWN), Key::kPageDown);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_C), Key::kC);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_M), Key::kM);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_N), Key::kN);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_R), Key::kR);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_KP_ENTER), Key::kEnter);  // the keypad's Enter confirms too
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_A), Key::kOther);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_UNKNOWN), Key::kOther);
}

// The left button confirms in the viewer: it must not be confused with the others.
TEST(GlfwWindowContext, TranslatesMouseButtons) {
  EXPECT_EQ(mouseButtonFromGlfw(GLFW_MOUSE_BUTTON_LEFT), MouseButton::kLeft);
  EXPECT_EQ(mouseButtonFromGlfw(GLFW_MOUSE_BUTTON_RIGHT), MouseButton::kRight);
  EXPECT_EQ(mouseButtonFromGlfw(GLFW_MOUSE_BUTTON_MIDDLE), MouseButton::kMiddle);
  EXPECT_EQ(mouseButtonFromGlfw(GLFW_MOUSE_BUTTON_4), MouseButton::kOther);
}

// Two windows one after the other (a study's sessions), a display check between them: the
// second window still draws and reads back what it drew.
TEST(GlfwWindowContext, WindowsOpenCloseAndOpenAgain) {
  if (std::getenv("DISPLAY") == nullptr) GTEST_SKIP() << "no display (run under xvfb-run)";
  ASSERT_TRUE(checkWindowSystem());
  for (int round = 0; round < 2; ++round) {
    auto ctx = makeWindowContext({32, 24, "test", false, false, true, ""});
    ASSERT_TRUE(ctx) << ctx.error().str();
    ASSERT_TRUE(checkWindowSystem());
    ASSERT_TRUE((*ctx)->makeCurrent());
    auto presenter = GlPresenter::create();
    ASSERT_TRUE(presenter) << presenter.error().str();
    Image im(32, 24, 3);
    for (float& v : im.pixels) v = round == 0 ? 1.0f : 0.0f;
    for (int y = 0; y < 24; ++y) im.at(5, y, 1) = 1.0f;
    ASSERT_TRUE(presenter->draw(im, (*ctx)->width(), (*ctx)->height()));
    const Image back = (*ctx)->readPixels();
    ASSERT_EQ(back.width, 32);
    EXPECT_NEAR(back.at(5, 10, 1), 1.0f, 1e-6);
    EXPECT_NEAR(back.at(6, 10, 0), round == 0 ? 1.0f : 0.0f, 1e-6);
  }
}

}  // namespace
}  // namespace dc::viewer
