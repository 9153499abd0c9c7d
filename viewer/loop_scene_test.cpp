// The loop scenes behind `depthcue view` and the study's trial window, offscreen: a window
// position maps to the pixel under it in either system's projection, the X-ray scene's frames
// run forth and back, the drawn frame carries the cursor; and scripted input files parse strictly.
#include "viewer/loop_scene.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "viewer/stereo_options.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

namespace fs = std::filesystem;

struct XrayFixture {
  Phantom phantom;
  ScannerGeometry geometry;
  std::unique_ptr<LoopScene> scene;
};

XrayFixture xrayFixture(OutputMode mode, Cue cue = Cue::kStereo) {
  auto ph = makeBeadsPhantom({32, 32, 32}, glm::dvec3(1.0), {{{10, 12, 10}, 3.0, 1000}});
  EXPECT_TRUE(ph);
  auto g = fitGeometryToVolume(ph->volume, ScannerGeometry::statscan(), 96);
  EXPECT_TRUE(g);
  XraySceneParams p;
  p.cue = cue;
  p.mode = mode;
  p.thetaLeftDeg = 0;
  p.thetaRightDeg = 8;
  p.rockFrames = 4;
  p.rockPeriodS = 2;
  p.drr.stepVoxels = 1.0;
  auto s = XrayScene::fromVolume(ph->volume, *g, p);
  EXPECT_TRUE(s) << s.error().str();
  return {std::move(*ph), *g, makeXrayLoopScene(std::move(*s), nullptr, stderr)};
}

TEST(LoopScene, XrayPointerLandsOnTheClickedPixelOfEachLayout) {
  // Side by side: a click in the right half is the right eye's pixel; anaglyph: both eyes
  // overlap and the left image's pixel is taken. The cursor keeps its depth along the fan.
  for (OutputMode mode : {OutputMode::kSideBySideFull, OutputMode::kAnaglyphDubois}) {
    XrayFixture f = xrayFixture(mode);
    const glm::ivec2 eye = f.scene->eyeSize();
    const glm::ivec2 size = composedSize(mode, eye.x, eye.y);
    auto ctx = makeOffscreenContext(size.x, size.y);
    ASSERT_TRUE(ctx) << ctx.error().str();
    auto presenter = GlPresenter::create();
    ASSERT_TRUE(presenter);
    ASSERT_TRUE(f.scene->prepare(*presenter));
    Cursor3D cursor(glm::dvec3(16, 16, 16));
    FrameScratch scratch;
    ASSERT_TRUE(drawFrame(*f.scene, *presenter, **ctx, 0, cursor, scratch));
    EXPECT_FALSE(scratch.patches.empty()) << "the cursor is drawn as patches over the frame";
    const bool sbs = mode == OutputMode::kSideBySideFull;
    const glm::dvec2 window(sbs ? eye.x + 40.5 : 40.5, 10.5);
    ASSERT_TRUE(pointCursorAt(*f.scene, *presenter, 0, window, cursor));
    // Where the cursor now projects: the clicked pixel in the eye that was clicked.
    const MarkerReport m = f.scene->marker(0, cursor.world());
    const auto& view = sbs ? m.right : m.left;
    ASSERT_TRUE(view) << markerJson(m);
    EXPECT_NEAR(view->pixel.x, 40.5, 1e-3) << markerJson(m);
    EXPECT_NEAR(view->pixel.y, 10.5, 1e-3) << markerJson(m);
    // Off the image: the cursor stays.
    const glm::dvec3 before = cursor.world();
    ASSERT_TRUE(pointCursorAt(*f.scene, *presenter, 0, {-50, -50}, cursor));
    EXPECT_EQ(cursor.world(), before);
  }
}

TEST(LoopScene, XraySequenceRunsForthAndBack) {
  XrayFixture f = xrayFixture(OutputMode::kMonoLeft, Cue::kMotion);
  // 4 frames, 2 s a round trip: 0 1 2 3 2 1 0 ...
  std::vector<int> seen;
  for (int i = 0; i < 7; ++i) seen.push_back(f.scene->frameAt(i * 2.0 / 6.0 + 1e-6));
  EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 2, 1, 0}));
  EXPECT_EQ(f.scene->shownMode(), OutputMode::kMonoLeft);
}

TEST(LoopScene, VolumeDepthMovesAlongTheLineOfSight) {
  auto ph = makeHeadPhantom({24, 24, 24});
  ASSERT_TRUE(ph);
  StereoOptions o;
  o.size = 64;
  o.mode = "anaglyph-dubois";
  auto params = sceneParamsFromOptions(o);
  ASSERT_TRUE(params);
  auto tf = TransferFunction::preset("phantom-beads");
  ASSERT_TRUE(tf);
  auto scene = VolumeScene::create(ph->volume, *tf, *params);
  ASSERT_TRUE(scene) << scene.error().str();
  auto ctx = makeOffscreenContext(64, 64);
  ASSERT_TRUE(ctx);
  auto presenter = GlPresenter::create();
  ASSERT_TRUE(presenter);
  auto loop = makeVolumeLoopScene(**scene, stderr);
  ASSERT_TRUE(loop->prepare(*presenter));
  const auto b = (*scene)->boundsWorld();
  Cursor3D cursor((b[0] + b[1]) * 0.5);
  FrameScratch scratch;
  ASSERT_TRUE(drawFrame(*loop, *presenter, **ctx, 0, cursor, scratch));
  const glm::dvec3 a = cursor.world();
  ASSERT_TRUE(loop->moveDepth(0, 3.0, cursor));
  const glm::dvec3 m = cursor.world();
  ASSERT_TRUE(loop->moveDepth(0, 3.0, cursor));
  const glm::dvec3 c = cursor.world();
  EXPECT_GT(glm::length(m - a), 0.1);
  EXPECT_NEAR(glm::length(c - m), glm::length(m - a), 1e-9);
  EXPECT_NEAR(glm::dot(glm::normalize(c - m), glm::normalize(m - a)), 1.0, 1e-9);
}

TEST(LoopScene, MarkerJsonCarriesTheReportedFields) {
  // The printed marker is the report: world (and, for X-ray, scanner and per-eye pixels) parse
  // back to the struct's values; absent views are absent keys.
  MarkerReport volume;
  volume.world = {1.25, -2.5, 30.0};
  const auto v = nlohmann::json::parse("{" + markerJson(volume) + "}");
  EXPECT_EQ(v.size(), 1u) << v.dump();
  EXPECT_EQ(v["world"].get<std::vector<double>>(), (std::vector<double>{1.25, -2.5, 30.0}));

  XrayFixture f = xrayFixture(OutputMode::kSideBySideFull);
  const MarkerReport x = f.scene->marker(0, glm::dvec3(16, 14, 16));
  ASSERT_TRUE(x.scannerMm && x.left && x.right) << markerJson(x);
  const auto j = nlohmann::json::parse("{" + markerJson(x) + "}");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["world"][i].get<double>(), x.world[i], 1e-6);
    EXPECT_NEAR(j["scanner_mm"][i].get<double>(), (*x.scannerMm)[i], 1e-6);
  }
  EXPECT_NEAR(j["left"]["theta_deg"].get<double>(), x.left->thetaDeg, 1e-4);
  EXPECT_NEAR(j["right"]["theta_deg"].get<double>(), x.right->thetaDeg, 1e-4);
  EXPECT_NEAR(j["right"]["theta_deg"].get<double>(), 8.0, 1e-4);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(j["left"]["pixel"][i].get<double>(), x.left->pixel[i], 1e-4);
    EXPECT_NEAR(j["right"]["pixel"][i].get<double>(), x.right->pixel[i], 1e-4);
  }
  // A motion-only scene has no right radiograph: no "right" key.
  XrayFixture mono = xrayFixture(OutputMode::kMonoLeft, Cue::kMotion);
  const MarkerReport one = mono.scene->marker(0, glm::dvec3(16, 14, 16));
  EXPECT_TRUE(one.left);
  EXPECT_FALSE(one.right);
  EXPECT_FALSE(nlohmann::json::parse("{" + markerJson(one) + "}").contains("right"));
}

TEST(ScriptedInput, ParsesEventsAndNamesTheBadLine) {
  // Good scripts give their events; a bad line (absurd numbers too) is bad input at its line.
  const fs::path dir = fs::temp_directory_path() / "depthcue_scripted_input";
  fs::create_directories(dir);
  std::ofstream(dir / "ok.txt") << "# comment\n\n0 move 10.5 20\n0 key enter\n3 click  # inline\n"
                                   "3 scroll -1.5\n7 key escape\n";
  auto ok = loadScriptedInput((dir / "ok.txt").string());
  ASSERT_TRUE(ok) << ok.error().str();
  ASSERT_EQ(ok->size(), 5u);
  EXPECT_EQ((*ok)[0].kind, ScriptedInput::Kind::kMouseMove);
  EXPECT_DOUBLE_EQ((*ok)[0].x, 10.5);
  EXPECT_EQ((*ok)[1].key, Key::kEnter);
  EXPECT_EQ((*ok)[2].kind, ScriptedInput::Kind::kClick);
  EXPECT_DOUBLE_EQ((*ok)[3].x, -1.5);
  EXPECT_EQ((*ok)[4].frame, 7);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"0 jump\n", "unknown event"},
      {"x move 1 2\n", "expected FRAME"},
      {"0 move 1\n", "move needs X Y"},
      {"0 move nan 1\n", "move needs X Y"},
      {"0 key f13\n", "unknown key"},
      {"2 click\n1 click\n", "frames must not decrease"},
      {"-1 click\n", "the frame must be"},
      {"1e300 click\n", "the frame must be a whole number in 0..1e8, not '1e300'"},
      {"1.5 click\n", "the frame must be a whole number in 0..1e8, not '1.5'"},
      {"99999999999999999999 click\n", "the frame must be a whole number in 0..1e8"},
      {"0 move 1e300 2\n", "move needs X Y window pixels in -65536..65536"},
      {"0 move 1 -70000\n", "move needs X Y window pixels in -65536..65536"},
      {"0 scroll inf\n", "scroll needs DY"},
      {"0 scroll 1e9\n", "scroll needs DY"},
      {"0 click extra\n", "unexpected 'extra'"},
  };
  for (const auto& [text, why] : bad) {
    std::ofstream(dir / "bad.txt") << text;
    auto r = loadScriptedInput((dir / "bad.txt").string());
    ASSERT_FALSE(r) << text;
    EXPECT_EQ(r.error().exitStatus(), 2) << text;
    EXPECT_NE(r.error().message.find(why), std::string::npos) << text << ": " << r.error().str();
    EXPECT_GE(r.error().line, 1) << text;
  }
  EXPECT_FALSE(loadScriptedInput((dir / "none.txt").string()));
}

}  // namespace
}  // namespace dc::viewer
