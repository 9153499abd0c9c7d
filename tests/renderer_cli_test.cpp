// `depthcue view --renderer auto|raycast|stack`: the texture stack forced in a GLFW window under
// Xvfb (software GL: it runs, slowly, and says so) draws the rocking live, auto keeps the ray
// caster on software GL, and what the stack cannot do is one clear line with exit status 2.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/run_command.h"
#include "volume/base/format.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

const std::string kView = std::string(DEPTHCUE_EXE) + " view phantom:head:48 --size 96 ";

bool haveXvfb() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

std::string xvfb(const std::string& cmd) {
  return "xvfb-run -a -s '-screen 0 1280x1024x24' " + cmd;
}

double meanDiff(const Image& a, const Image& b) {
  double sum = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) sum += std::abs(double(a.at(x, y, c)) - b.at(x, y, c));
  return sum / (3.0 * a.width * a.height);
}

TEST(RendererCli, ForcedStackInAWindowRocksLive) {
  // Forced stack under Xvfb: the log names the renderer and the software GL, the frame rate is
  // reported at exit, and a frame far into a wide rocking differs from one at rest.
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  const std::string opts = "--renderer stack --cue stereo_motion --mode side-by-side ";
  const fs::path rest = fs::temp_directory_path() / "depthcue_stack_rest.png";
  const fs::path turned = fs::temp_directory_path() / "depthcue_stack_turned.png";
  fs::remove(rest);
  auto a = runCommand(
      xvfb(kView + opts + "--amplitude 0.001 --quit-after 2 --screenshot " + rest.string()));
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_NE(a.err.find("[view] renderer stack: texture stack, forced on software GL"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.err.find("slow"), std::string::npos) << a.err;
  EXPECT_NE(a.err.find("each eye drawn live every frame"), std::string::npos) << a.err;
  EXPECT_EQ(a.err.find("precomputed in"), std::string::npos) << "nothing is precomputed";
  EXPECT_NE(a.err.find("[view] presented 2 frame(s): "), std::string::npos) << a.err;
  auto atRest = readImage(rest.string());
  ASSERT_TRUE(atRest) << atRest.error().str();
  EXPECT_EQ(atRest->width, 192);
  EXPECT_EQ(atRest->height, 96);
  // ±60° at 5 Hz: a frame lands near a zero crossing of the rocking once in ~100 runs; a
  // second run makes that chance negligible.
  double diff = 0;
  for (int attempt = 0; attempt < 2 && diff <= 0.01; ++attempt) {
    fs::remove(turned);
    auto b = runCommand(xvfb(kView + opts + "--amplitude 60 --period 0.2 --quit-after 6 " +
                             "--screenshot " + turned.string()));
    ASSERT_EQ(b.status, 0) << b.err;
    auto moved = readImage(turned.string());
    ASSERT_TRUE(moved) << moved.error().str();
    ASSERT_EQ(moved->width, atRest->width);
    diff = meanDiff(*atRest, *moved);
  }
  EXPECT_GT(diff, 0.01) << "the rocking turns the live frame";
}

TEST(RendererCli, AutoKeepsTheRayCasterOnSoftwareGl) {
  // auto on OSMesa: the ray caster with precomputed frames, and the log says why.
  auto r = runCommand(kView + "--headless --cue motion --frames 4");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("[view] renderer raycast: CPU ray caster with precomputed frames: "
                       "OSMesa offscreen GL"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("4 frame(s) precomputed"), std::string::npos) << r.err;
}

TEST(RendererCli, StackRefusesWhatItCannotDraw) {
  // A technique the stack cannot draw, or an unknown renderer: one line, exit 2; auto falls
  // back to the ray caster for a technique and says why.
  auto region = runCommand(kView + "--headless --renderer stack --technique region");
  EXPECT_EQ(region.status, 2) << region.err;
  EXPECT_EQ(std::count(region.err.begin(), region.err.end(), '\n'), 1) << region.err;
  EXPECT_NE(region.err.find("--renderer stack cannot draw the region technique"), std::string::npos)
      << region.err;
  auto bad = runCommand(kView + "--headless --renderer gpu");
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("--renderer"), std::string::npos) << bad.err;
  auto xray = runCommand(kView + "--headless --system xray --renderer stack");
  EXPECT_EQ(xray.status, 2) << xray.err;
  EXPECT_NE(xray.err.find("--renderer and --compositing are for --system volume"),
            std::string::npos)
      << xray.err;
  auto fallback = runCommand(kView + "--headless --technique region --renderer auto");
  ASSERT_EQ(fallback.status, 0) << fallback.err;
  EXPECT_NE(fallback.err.find("texture stack does not draw the region technique"),
            std::string::npos)
      << fallback.err;
}

TEST(RendererCli, ForcedStackHeadlessMipMatchesTheRayCaster) {
  // Forced stack offscreen (OSMesa) in MIP with the cursor inside the head: the frame matches
  // the ray caster's (mean |Δ| ≤ 0.03 per channel) and is not black.
  const fs::path stack = fs::temp_directory_path() / "depthcue_stack_mip.png";
  const fs::path ray = fs::temp_directory_path() / "depthcue_raycast_mip.png";
  fs::remove(stack);
  fs::remove(ray);
  const std::string opts = "--headless --compositing mip --mode anaglyph-dubois --screenshot ";
  auto s = runCommand(kView + "--renderer stack " + opts + stack.string());
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_NE(s.err.find("renderer stack: texture stack, forced on OSMesa"), std::string::npos)
      << s.err;
  auto r = runCommand(kView + "--renderer raycast " + opts + ray.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("renderer raycast: CPU ray caster, as asked"), std::string::npos) << r.err;
  auto a = readImage(stack.string());
  auto b = readImage(ray.string());
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->width, b->width);
  ASSERT_EQ(a->height, b->height);
  EXPECT_LE(meanDiff(*a, *b), 0.03);
  int lit = 0;
  for (int y = 0; y < a->height; ++y)
    for (int x = 0; x < a->width; ++x) lit += a->at(x, y, 0) + a->at(x, y, 1) > 0.15f;
  EXPECT_GT(lit, a->width * a->height / 50);
}

TEST(RendererCli, StudyVolumeTrialsRunOnTheForcedStack) {
  // A protocol whose volume system asks for the stack: the study window draws its trials live
  // with it (the log says so per condition) and the session completes.
  if (std::system("command -v xvfb-run >/dev/null 2>&1 && command -v xdotool >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "xvfb-run or xdotool is not installed";
  const fs::path dir =
      fs::temp_directory_path() / ("depthcue_stack_study_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "p.json") << R"({
  "format": "depthcue-protocol", "version": 1, "name": "stack-test",
  "datasets": [ { "id": "head", "source": "phantom:head:48", "features": "phantom" } ],
  "systems": [
    { "system": "volume", "dataset": "head",
      "settings": { "image_size": 96, "motion_period_s": 2.0, "renderer": "stack" } }
  ],
  "cues": ["stereo", "motion"],
  "trials": { "per_condition": 1, "practice_per_condition": 0, "time_limit_s": 30 },
  "counterbalancing": { "cue_order": "fixed", "system_order": "fixed", "seed": 1 }
})";
  std::ofstream(dir / "feedback.txt") << "fine\n";
  const std::string driver = std::string(DEPTHCUE_SOURCE_DIR) + "/tests/window_session.sh";
  auto r = runCommand(xvfb(driver + " 2 " + (dir / "feedback.txt").string() + " -- " +
                           DEPTHCUE_EXE + " study run " + (dir / "p.json").string() +
                           " --participant p-01 --db " + (dir / "s.sqlite").string()));
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("session complete: 2 trials run now"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("[study] renderer stack: texture stack, forced on software GL"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("each eye drawn live every frame"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace dc
