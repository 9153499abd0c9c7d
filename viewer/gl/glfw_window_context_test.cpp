// The GLFW window context: GLFW's key and button codes reach the viewer as the interface's own,
// and windows open, close and open again in one process (GLFW initialised once); without a
// display that test runs itself again under xvfb-run.
#include "viewer/gl/glfw_window_context.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "viewer/gl/gl_presenter.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

// Every key the viewer and the study act on maps to its own code (both Enters to kEnter);
// other keys to kOther.
TEST(GlfwWindowContext, TranslatesTheKeysTheViewerUses) {
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_ENTER), Key::kEnter);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_SPACE), Key::kSpace);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_BACKSPACE), Key::kBackspace);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_ESCAPE), Key::kEscape);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_UP), Key::kUp);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_LEFT), Key::kLeft);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_RIGHT), Key::kRight);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_DOWN), Key::kDown);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_PAGE_UP), Key::kPageUp);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_PAGE_DOWN), Key::kPageDown);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_C), Key::kC);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_M), Key::kM);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_N), Key::kN);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_R), Key::kR);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_KP_ENTER), Key::kEnter);  // the keypad's Enter confirms too
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_F), Key::kF);             // the focus keys (viewer/focus_keys.h)
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_J), Key::kJ);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_O), Key::kO);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_Z), Key::kZ);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_MINUS), Key::kMinus);
  EXPECT_EQ(keyFromGlfw(GLFW_KEY_KP_ADD), Key::kEqual);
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

// Runs the current test alone in a child process of this binary under xvfb-run (an X server of
// its own) and checks from the child's GoogleTest report that it ran to the end and passed.
void runUnderXvfb() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  const fs::path report =
      fs::temp_directory_path() / ("dc_glfw_window_" + std::to_string(getpid()) + ".json");
  fs::remove(report);
  // Unsharded, so that the child's one test is not left to another shard. Under
  // AddressSanitizer the child does not check leaks at exit: Mesa's GLX driver, unloaded by
  // then, leaves two 56-byte blocks that LeakSanitizer can only attribute to "<unknown
  // module>" (the offscreen tests cover our own GL objects' lifetimes).
  const std::string command =
      "env -u GTEST_SHARD_INDEX -u GTEST_TOTAL_SHARDS ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s "
      "'-screen 0 640x480x24' '" +
      fs::read_symlink("/proc/self/exe").string() + "' --gtest_filter=" + name +
      " --gtest_output=json:'" + report.string() + "'";
  const int status = std::system(command.c_str());
  EXPECT_EQ(status, 0) << command;
  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report from " << command;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  in.close();
  fs::remove(report);
  ASSERT_TRUE(j.is_object()) << "unreadable report from " << command;
  EXPECT_EQ(j.value("tests", 0), 1) << j.dump();
  EXPECT_EQ(j.value("failures", -1), 0) << j.dump();
  ASSERT_TRUE(j.contains("testsuites") && j["testsuites"].size() == 1) << j.dump();
  const auto& cases = j["testsuites"][0]["testsuite"];
  ASSERT_EQ(cases.size(), 1u) << j.dump();
  EXPECT_EQ(cases[0].value("result", ""), "COMPLETED") << "skipped under xvfb-run: " << j.dump();
}

// Two windows one after the other (a study's sessions), a display check between them: the
// second window still draws and reads back what it drew.
TEST(GlfwWindowContext, WindowsOpenCloseAndOpenAgain) {
  if (std::getenv("DISPLAY") == nullptr) {
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0)
      GTEST_SKIP() << "no display, and xvfb-run is not installed";
    runUnderXvfb();
    return;
  }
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
