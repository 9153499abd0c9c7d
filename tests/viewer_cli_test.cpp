// The stereo viewer driven as a user would: `depthcue view` headless and in a real GLFW window
// under Xvfb (xvfb-run is the window process's launcher), its error lines, and bench stereo.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "study/run/volume_scene_loader.h"
#include "tests/run_command.h"
#include "viewer/stereo_options.h"
#include "volume/base/format.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

const std::string kExe = DEPTHCUE_EXE;
const std::string kView = kExe + " view phantom:head:48 --size 96 ";

bool haveXvfb() {
  return std::system("command -v xvfb-run >/dev/null 2>&1") == 0;
}

std::string xvfb(const std::string& cmd) {
  return "xvfb-run -a -s '-screen 0 1280x1024x24' " + cmd;
}

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / name;
}

double maxDiff(const Image& a, const Image& b) {
  double m = 0;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      for (int c = 0; c < 3; ++c) m = std::max(m, std::abs(double(a.at(x, y, c)) - b.at(x, y, c)));
    }
  }
  return m;
}

// Headless view writes the composed stereo frame at the layout's size.
TEST(ViewerCli, HeadlessScreenshot) {
  const fs::path shot = temp("depthcue_view_headless.png");
  fs::remove(shot);
  auto r = runCommand(kView + "--headless --mode side-by-side --screenshot " + shot.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("parallax: crossed"), std::string::npos) << "the parallax report";
  auto im = readImage(shot.string());
  ASSERT_TRUE(im) << im.error().str();
  EXPECT_EQ(im->width, 192);
  EXPECT_EQ(im->height, 96);
}

// A real GLFW window under Xvfb shows the same pixels as the headless framebuffer.
TEST(ViewerCli, WindowScreenshotMatchesHeadless) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  for (const std::string mode : {"side-by-side", "anaglyph-dubois", "row-interlaced"}) {
    const fs::path win = temp("depthcue_view_window_" + mode + ".png");
    const fs::path head = temp("depthcue_view_head_" + mode + ".png");
    fs::remove(win);
    auto w = runCommand(xvfb(strf("%s--mode %s --quit-after 3 --screenshot %s", kView.c_str(),
                                  mode.c_str(), win.string().c_str())));
    ASSERT_EQ(w.status, 0) << w.err;
    EXPECT_NE(w.err.find("GLFW window"), std::string::npos) << w.err;
    auto h = runCommand(strf("%s--headless --mode %s --screenshot %s", kView.c_str(), mode.c_str(),
                             head.string().c_str()));
    ASSERT_EQ(h.status, 0) << h.err;
    auto a = readImage(win.string());
    auto b = readImage(head.string());
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->width, b->width);
    ASSERT_EQ(a->height, b->height);
    EXPECT_LE(maxDiff(*a, *b), 2.0 / 255) << mode;
    // Not a black frame: a good part of the pixels show the head (RGB, alpha left out).
    int lit = 0;
    for (int y = 0; y < a->height; ++y)
      for (int x = 0; x < a->width; ++x)
        lit += a->at(x, y, 0) + a->at(x, y, 1) + a->at(x, y, 2) > 0.15f;
    EXPECT_GT(lit, a->width * a->height / 10) << "the window shows the volume, not a black frame";
  }
}

// Quad-buffer stereo where the driver has none: one line naming the other modes, exit 2.
TEST(ViewerCli, QuadBufferUnavailableIsOneClearLine) {
  if (!haveXvfb()) GTEST_SKIP() << "xvfb-run is not installed";
  auto r = runCommand(xvfb(kView + "--mode quad-buffer --quit-after 1"));
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("depthcue: quad-buffer stereo (GL_STEREO) is not offered"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("side-by-side, side-by-side-half"), std::string::npos);
  auto headless = runCommand(kView + "--headless --mode quad-buffer");
  EXPECT_EQ(headless.status, 2);
}

// Without a display the window cannot open: a clear error, not a crash.
TEST(ViewerCli, NoDisplayIsAClearError) {
  auto r = runCommand("env -u DISPLAY -u WAYLAND_DISPLAY " + kView + "--quit-after 1");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("depthcue: cannot open a window"), std::string::npos) << r.err;
}

// Bad values name what is wrong and exit 2.
TEST(ViewerCli, BadOptionsExitTwo) {
  auto mode = runCommand(kView + "--headless --mode hologram");
  EXPECT_EQ(mode.status, 2);
  EXPECT_NE(mode.err.find("unknown output mode \"hologram\""), std::string::npos);
  auto display = runCommand(kView + "--headless --display /nonexistent/profile.json");
  EXPECT_EQ(display.status, 2);
  EXPECT_NE(display.err.find("/nonexistent/profile.json"), std::string::npos);
  auto budget = runCommand(kView + "--headless --budget 0");
  EXPECT_EQ(budget.status, 2);
  EXPECT_NE(budget.err.find("cannot be met"), std::string::npos) << budget.err;
  auto cue = runCommand(kView + "--headless --cue stereo-motion");
  EXPECT_EQ(cue.status, 2);
  auto period = runCommand(kView + "--headless --cue motion --period 0");
  EXPECT_EQ(period.status, 2);
}

// The motion cue runs headless and toe-in cameras render too; the scene `view` loads for those
// options holds the 3 frames asked for, from a toe-in rig (vertical parallax) 63 mm apart.
TEST(ViewerCli, MotionAndToeIn) {
  auto r =
      runCommand(kView +
                 "--headless --cue stereo_motion --frames 3 --camera toe-in --eye-separation 63 "
                 "--mode anaglyph-grey --quit-after 4");
  EXPECT_EQ(r.status, 0) << r.err;
  viewer::StereoOptions so;
  so.size = 96;
  so.cue = "stereo_motion";
  so.frames = 3;
  so.camera = "toe-in";
  so.eyeSeparationMm = 63;
  so.mode = "anaglyph-grey";
  auto loaded = study::cli::loadVolumeScene("phantom:head:48", "", so);
  ASSERT_TRUE(loaded) << loaded.error().str();
  auto frames = loaded->scene->precompute();
  ASSERT_TRUE(frames) << frames.error().str();
  EXPECT_EQ(frames->size(), 3u);
  auto rig = loaded->scene->rigAt(0);
  ASSERT_TRUE(rig) << rig.error().str();
  EXPECT_NEAR(rig->eyeSeparationMm(), 63.0, 1e-9);
  EXPECT_GT(rig->parallaxReport().maxVerticalMm, 0.0) << "toe-in shows vertical parallax";
}

// render --stereo writes the composed pair headless at the layout's size, with its report.
TEST(ViewerCli, RenderStereoWritesComposedPair) {
  const fs::path out = temp("depthcue_render_stereo.png");
  fs::remove(out);
  const std::string base =
      kExe + " render phantom:head:32 --width 64 --height 48 --out " + out.string();
  auto r = runCommand(base + " --stereo side-by-side --display stereoscope --camera on-axis");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("parallax: crossed"), std::string::npos) << r.err;
  auto im = readImage(out.string());
  ASSERT_TRUE(im);
  EXPECT_EQ(im->width, 128);
  EXPECT_EQ(im->height, 48);
  auto half = runCommand(base + " --stereo side-by-side-half --display 3dtv");
  ASSERT_EQ(half.status, 0) << half.err;
  EXPECT_EQ(readImage(out.string())->width, 64);
  auto quad = runCommand(base + " --stereo quad-buffer");
  EXPECT_EQ(quad.status, 2);
  EXPECT_NE(quad.err.find("anaglyph-dubois"), std::string::npos);
  auto camera = runCommand(base + " --stereo top-bottom --camera sideways");
  EXPECT_EQ(camera.status, 2);
}

// bench stereo prints its rows as JSON with error beside time.
TEST(ViewerCli, BenchStereoJson) {
  auto r = runCommand(kExe +
                      " bench stereo --source phantom:head:32 --size 48 --frames 4 "
                      "--present-frames 8 --reps 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_GE(j["rows"].size(), 6u);
  for (const auto& row : j["rows"]) {
    EXPECT_GT(row["median_ms"].get<double>(), 0.0) << row.dump();
    EXPECT_FALSE(row["error"].get<std::string>().empty());
  }
  EXPECT_GT(j["rows"].back()["fps"].get<double>(), 0.0);
}

// Left/Right turn the volume (the ray caster's frames made again, the log says so twice), a
// turn shows another image, and turning back gives the first image again; the texture stack
// draws the turn live without making anything again.
TEST(ViewerCli, LeftRightTurnTheVolume) {
  const fs::path dir = temp("depthcue_view_turn");
  fs::create_directories(dir);
  std::ofstream(dir / "turn.txt") << "1 key right\n1 key right\n2 key shift+left\n";
  std::ofstream(dir / "back.txt") << "1 key right\n2 key left\n";
  const auto shotOf = [&](const std::string& script, const std::string& extra, std::string& err) {
    const fs::path shot =
        dir / (script.empty() ? "none.png" : script + std::to_string(extra.size()) + ".png");
    fs::remove(shot);
    const std::string input = script.empty() ? "" : "--input " + (dir / script).string() + " ";
    auto r = runCommand(kView + "--headless --mode mono-left --quit-after 4 " + input + extra +
                        "--screenshot " + shot.string());
    EXPECT_EQ(r.status, 0) << r.err;
    err = r.err;
    auto im = readImage(shot.string());
    EXPECT_TRUE(im) << shot;
    return im ? *im : Image{};
  };
  std::string err;
  const Image none = shotOf("", "", err);
  const Image turned = shotOf("turn.txt", "", err);
  std::size_t precomputes = 0;
  for (std::size_t at = err.find("precomputed in"); at != std::string::npos;
       at = err.find("precomputed in", at + 1))
    ++precomputes;
  EXPECT_EQ(precomputes, 3u) << "the first frames and one per frame with turns: " << err;
  const Image back = shotOf("back.txt", "", err);
  ASSERT_EQ(turned.width, none.width);
  EXPECT_GT(maxDiff(turned, none), 0.05) << "a turn of 10 and a tilt of 5 degrees shows";
  EXPECT_EQ(maxDiff(back, none), 0.0) << "turning back gives the same frames";
  const Image stackNone = shotOf("", "--renderer stack ", err);
  const Image stackTurned = shotOf("turn.txt", "--renderer stack ", err);
  EXPECT_EQ(err.find("precomputed in"), std::string::npos) << err;
  ASSERT_EQ(stackTurned.width, stackNone.width);
  EXPECT_GT(maxDiff(stackTurned, stackNone), 0.05) << "the stack turns live";
}

}  // namespace
}  // namespace dc

namespace dc {
namespace {

// The changed-pixel centroid (sum of |difference| weights) over the columns [x0, x1).
glm::dvec2 changeCentroid(const Image& a, const Image& b, int x0, int x1) {
  glm::dvec2 sum(0.0);
  double weight = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = x0; x < x1; ++x) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::abs(double(a.at(x, y, c)) - b.at(x, y, c));
      sum += d * glm::dvec2(x + 0.5 - x0, y + 0.5);
      weight += d;
    }
  return weight > 0 ? sum / weight : glm::dvec2(-100.0);
}

// With --technique region the enhanced region follows the cursor in both eyes: against the
// plain view with the cursor at the same place, the changed pixels sit at the mouse in the left
// eye and beside it in the right one, and move with the mouse.
TEST(ViewerCli, RegionFollowsTheCursor) {
  const fs::path dir = temp("depthcue_view_region");
  fs::create_directories(dir);
  std::vector<glm::dvec2> lefts, rights;
  for (int x : {40, 56}) {
    const std::string in = (dir / strf("in%d.txt", x)).string();
    std::ofstream(in) << strf("0 move %d 40\n", x);
    Image shots[2];
    for (int k = 0; k < 2; ++k) {
      const fs::path shot = dir / strf("shot%d_%d.png", x, k);
      auto r = runCommand(kView + "--headless --mode side-by-side --quit-after 2 --input " + in +
                          (k ? " --technique region --r0 0.2 --a0 0.2" : "") + " --screenshot " +
                          shot.string());
      ASSERT_EQ(r.status, 0) << r.err;
      if (k) {
        EXPECT_NE(r.err.find("region follows the cursor: two-stage"), std::string::npos) << r.err;
      }
      auto im = readImage(shot.string());
      ASSERT_TRUE(im) << im.error().str();
      shots[k] = std::move(*im);
    }
    ASSERT_EQ(shots[0].width, 192);
    const glm::dvec2 left = changeCentroid(shots[1], shots[0], 0, 96);
    const glm::dvec2 right = changeCentroid(shots[1], shots[0], 96, 192);
    EXPECT_NEAR(left.x, x, 7.0) << left.y;  // the region is clipped by the head's outline
    EXPECT_NEAR(left.y, 40, 5.0);
    EXPECT_NEAR(right.x, x, 8.0) << right.y;  // and the cursor's disparity apart
    EXPECT_NEAR(right.y, 40, 5.0);
    lefts.push_back(left);
    rights.push_back(right);
  }
  EXPECT_GT(lefts[1].x - lefts[0].x, 12.0);  // 16 window pixels to the right
  EXPECT_GT(rights[1].x - rights[0].x, 12.0);
}

// With --technique probe the probe follows the cursor (updated live, the screenshot taken once
// the updates are exact); F leaves it where the cursor was, and the placing keys move, grow and
// turn it as the log reports.
TEST(ViewerCli, ProbeFollowsTheCursorAndIsPlacedByKeys) {
  const fs::path dir = temp("depthcue_view_probe");
  fs::create_directories(dir);
  const auto shot = [&](const std::string& name, const std::string& script, std::string* err) {
    const std::string in = (dir / (name + ".txt")).string();
    std::ofstream(in) << script;
    const fs::path png = dir / (name + ".png");
    auto r = runCommand(kView +
                        "--headless --mode side-by-side --technique probe --probe-size "
                        "0.15 --quit-after 4 --input " +
                        in + " --screenshot " + png.string());
    EXPECT_EQ(r.status, 0) << r.err;
    if (err) *err = r.err;
    auto im = readImage(png.string());
    EXPECT_TRUE(im) << im.error().str();
    return im ? *im : Image();
  };
  std::string log;
  const Image at30 = shot("at30", "0 move 30 40\n", &log);
  EXPECT_NE(log.find("probe follows the cursor"), std::string::npos) << log;
  EXPECT_NE(log.find("live updates on a worker thread"), std::string::npos) << log;
  // The closing rate leaves out the screenshot's wait for the exact updates.
  EXPECT_NE(log.find("Hz after the first (the screenshot's"), std::string::npos) << log;
  const Image left30 = shot("left30", "0 move 30 40\n1 key f\n2 move 60 40\n", nullptr);
  const Image at60 = shot("at60", "0 move 60 40\n", nullptr);
  ASSERT_EQ(at30.width, 192);
  ASSERT_EQ(left30.width, 192);
  ASSERT_EQ(at60.width, 192);
  const auto mass = [](const Image& a, const Image& b, int x0, int x1) {
    double m = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = x0; x < x1; ++x)
        for (int c = 0; c < 3; ++c) m += std::abs(double(a.at(x, y, c)) - b.at(x, y, c));
    return m;
  };
  // The cursor at 60 in both, the probe left at 30 against the probe following it to 60: the
  // image differs at both places (at 60 around the cursor's sphere, which hides the probe's
  // middle), and not far from them.
  EXPECT_GT(mass(left30, at60, 15, 45), 5.0);
  EXPECT_GT(mass(left30, at60, 45, 80), 5.0);
  EXPECT_LT(mass(left30, at60, 85, 96), 0.05 * mass(left30, at60, 15, 80));
  EXPECT_GT(mass(at30, at60, 15, 80), 5.0);  // the probe and the cursor moved together
  shot("keys", "0 key f\n1 key l\n1 key equal\n2 key shift+y\n", &log);
  EXPECT_NE(log.find("probe placed by keys at 0.500,0.500,0.500"), std::string::npos) << log;
  EXPECT_NE(log.find("probe moved at 0.520,0.500,0.500, size 0.150"), std::string::npos) << log;
  EXPECT_NE(log.find("size 0.165,0.165,0.165, rotation 0,0,0"), std::string::npos) << log;
  EXPECT_NE(log.find("rotation 0,-15,0"), std::string::npos) << log;
}

// Scripted input drives the volume scene's loop headless as the window's events would: the
// marker is confirmed where the cursor was moved, and a malformed script is named by line.
TEST(ViewerCli, ScriptedInputPlacesMarkers) {
  const fs::path dir = temp("depthcue_view_input");
  fs::create_directories(dir);
  std::ofstream(dir / "in.txt") << "0 move 48 48\n1 click\n2 key down\n2 key down\n3 key enter\n"
                                   "4 scroll -2\n5 key space\n";
  auto r = runCommand(kView + "--headless --mode mono-left --quit-after 7 --input " +
                      (dir / "in.txt").string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream lines(r.out);
  std::vector<nlohmann::json> markers;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') markers.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(markers.size(), 3u) << r.out;
  auto dist = [&](int a, int b) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = markers[b]["world"][i].get<double>() - markers[a]["world"][i].get<double>();
      s += d * d;
    }
    return std::sqrt(s);
  };
  // Two Down keys and a wheel step of -2 are both 4 display mm along the same line of sight.
  EXPECT_GT(dist(0, 1), 0.5);
  EXPECT_NEAR(dist(1, 2), dist(0, 1), 1e-3);
  EXPECT_NEAR(dist(0, 2), 2 * dist(0, 1), 1e-3);
  std::ofstream(dir / "bad.txt") << "3 key up\n1 key down\n";
  auto bad = runCommand(kView + "--headless --input " + (dir / "bad.txt").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.txt:2: frames must not decrease"), std::string::npos) << bad.err;
}

// A budget eye separation far beyond a person's eyes (a small image of a shallow scene) is
// named as hyperstereo with what narrows it; a given separation, or a cue without a second
// eye, draws no such note.
TEST(ViewerCli, HyperstereoFromTheBudgetIsNamed) {
  const auto note = [](const std::string& args) {
    auto r = runCommand(kView + "--headless --mode side-by-side --quit-after 1 " + args);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.err.find("interocular distance (hyperstereo") != std::string::npos;
  };
  EXPECT_TRUE(note("--cue stereo"));
  EXPECT_FALSE(note("--cue stereo --eye-separation 65"));
  EXPECT_FALSE(note("--cue motion"));
}

}  // namespace
}  // namespace dc
