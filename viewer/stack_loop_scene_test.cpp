// The live texture-stack scene against the ray-cast scene (offscreen OSMesa, small sizes): the
// 3D cursor's window agrees in DVR, MIP, MinIP and additive, with the cursor inside the head
// (covered by what lies in front of it) and in front of it; the rocking angle changes the frame;
// and the loop scene draws the live frame with the cursor.
#include "viewer/stack_loop_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "viewer/stereo_options.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

struct Case {
  const char* name;
  CompositeMode mode;
};

class StackCursor : public ::testing::TestWithParam<Case> {};

// Transfer functions the two renderers agree on (as volume/gl/stack_vs_raycaster_test.cpp).
TransferFunction tfFor(CompositeMode mode) {
  if (mode == CompositeMode::kAdditive)
    return TransferFunction({{-1000, glm::dvec3(1)}}, {{-1000, 0}, {0, 0.5}, {2500, 1.0}});
  if (mode == CompositeMode::kMinip)
    return TransferFunction({{-2500, {1, 1, 0.5}}, {-1000, {0.6, 0.3, 0.3}}, {0, {0.1, 0.1, 0.2}}},
                            {{-2500, 1.0}, {1000, 0.5}});
  return *TransferFunction::preset("phantom");
}

// How far towards the viewer the cursor is moved from the head's centre to lie before it.
constexpr double kFrontMm = 10.0;

struct WindowError {
  double mean = 0, max = 0;
};

WindowError windowError(const Image& a, const Image& b, const glm::ivec4& w) {
  WindowError e;
  int n = 0;
  for (int y = w.y; y < w.w; ++y)
    for (int x = w.x; x < w.z; ++x)
      for (int c = 0; c < 3; ++c) {
        // As a display shows them: an additive sum beyond 1 is white.
        const double d =
            std::abs(std::clamp(a.at(x, y, c), 0.0f, 1.0f) - std::clamp(b.at(x, y, c), 0.0f, 1.0f));
        e.mean += d;
        e.max = std::max(e.max, d);
        ++n;
      }
  e.mean /= std::max(n, 1);
  return e;
}

TEST_P(StackCursor, CursorWindowAgreesWithTheRayCaster) {
  // In every compositing mode the cursor's window of the stack's eye matches the ray caster's
  // (mean |Δ| ≤ 0.03 per channel) inside the head and in front of it, and the cursor shows.
  const Case& c = GetParam();
  auto ph = makeHeadPhantom({32, 32, 32});
  ASSERT_TRUE(ph);
  if (c.mode == CompositeMode::kMinip) {
    // The head in air has air on every ray; MinIP of the negated head shows its structure.
    for (auto& v : ph->volume.voxels<std::int16_t>()) v = static_cast<std::int16_t>(-v);
  }
  StereoOptions o;
  o.size = 64;
  o.mode = "mono-left";
  auto params = sceneParamsFromOptions(o);
  ASSERT_TRUE(params);
  params->render.mode = c.mode;
  params->cursorStyle.radiusMm = 1.5;
  const TransferFunction tf = tfFor(c.mode);
  auto scene = VolumeScene::create(ph->volume, tf, *params);
  ASSERT_TRUE(scene) << scene.error().str();
  auto ctx = makeOffscreenContext(64, 64);
  ASSERT_TRUE(ctx) << ctx.error().str();
  ASSERT_TRUE((*ctx)->makeCurrent());
  auto live = LiveStackScene::create(**scene, ph->volume, tf);
  ASSERT_TRUE(live) << live.error().str();
  auto frames = (*scene)->precompute();
  ASSERT_TRUE(frames) << frames.error().str();
  auto rig = (*scene)->rigAt(0);
  ASSERT_TRUE(rig);
  const auto b = (*scene)->boundsWorld();
  Cursor3D inside((b[0] + b[1]) * 0.5);
  // Towards the shown eye along its line of sight, before the head's bounding box.
  const glm::dvec3 towardsEye =
      glm::normalize(rig->eyeCamera(Eye::kLeft).eyeWorld() - inside.world());
  Cursor3D front(inside.world() + towardsEye * (0.75 * glm::length(b[1] - b[0])));
  Image stackPlain, none;
  ASSERT_TRUE((*live)->renderEyes(0, nullptr, stackPlain, none));
  double shownBest = 0;
  for (const Cursor3D* cursor : {&inside, &front}) {
    Image cpu, cpuRight, stack, stackRight;
    ASSERT_TRUE((*scene)->presentEyes((*frames)[0], *cursor, cpu, cpuRight));
    ASSERT_TRUE((*live)->renderEyes(0, cursor, stack, stackRight));
    ASSERT_EQ(stack.width, cpu.width);
    ASSERT_EQ(stack.height, cpu.height);
    const glm::ivec4 w =
        cursorWindow(rig->eyeCamera(Eye::kLeft), rig->panPixels(Eye::kLeft), cursor->world(),
                     params->cursorStyle, (*scene)->viewport().pixelsPerMm(),
                     params->display.viewingDistanceMm, cpu.width, cpu.height);
    ASSERT_LT(w.x, w.z);
    const WindowError e = windowError(stack, cpu, w);
    const WindowError shown = windowError(stack, stackPlain, w);
    std::printf(
        "%-8s %s: window %d..%d x %d..%d, stack vs ray caster mean %.4f max %.4f, "
        "cursor changes %.4f\n",
        c.name, cursor == &inside ? "inside" : "front ", w.x, w.z, w.y, w.w, e.mean, e.max,
        shown.mean);
    EXPECT_LE(e.mean, 0.03) << c.name << (cursor == &inside ? " inside" : " in front");
    shownBest = std::max(shownBest, shown.mean);
  }
  EXPECT_GT(shownBest, 0.05) << "the cursor must show somewhere";
}

INSTANTIATE_TEST_SUITE_P(Modes, StackCursor,
                         ::testing::Values(Case{"dvr", CompositeMode::kDvr},
                                           Case{"mip", CompositeMode::kMip},
                                           Case{"minip", CompositeMode::kMinip},
                                           Case{"additive", CompositeMode::kAdditive}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(StackLoopScene, RockingChangesTheLiveFrameAndTheCursorIsDrawn) {
  // With a motion cue the frame at two moments of the rocking differs (no precomputed frames),
  // and the loop scene's patch is the whole composed frame with the cursor in it.
  auto ph = makeHeadPhantom({24, 24, 24});
  ASSERT_TRUE(ph);
  StereoOptions o;
  o.size = 48;
  o.mode = "side-by-side";
  o.cue = "stereo_motion";
  auto params = sceneParamsFromOptions(o);
  ASSERT_TRUE(params) << params.error().str();
  const TransferFunction tf = *TransferFunction::preset("phantom-beads");
  auto scene = VolumeScene::create(ph->volume, tf, *params);
  ASSERT_TRUE(scene) << scene.error().str();
  const glm::ivec2 size = composedSize(OutputMode::kSideBySideFull, 48, 48);
  auto ctx = makeOffscreenContext(size.x, size.y);
  ASSERT_TRUE(ctx);
  ASSERT_TRUE((*ctx)->makeCurrent());
  auto live = LiveStackScene::create(**scene, ph->volume, tf);
  ASSERT_TRUE(live) << live.error().str();
  auto presenter = GlPresenter::create();
  ASSERT_TRUE(presenter);
  auto loop = makeStackLoopScene(**scene, std::move(*live), stderr);
  ASSERT_TRUE(loop->prepare(*presenter));
  const auto b = (*scene)->boundsWorld();
  Cursor3D cursor((b[0] + b[1]) * 0.5);
  std::vector<ImagePatch> atRest, turned, noCursor;
  // t = 0: angle 0; a quarter period: the full amplitude.
  ASSERT_EQ(loop->frameAt(0.0), 0);
  ASSERT_TRUE(loop->patches(0, cursor, atRest));
  (void)loop->frameAt(params->motion.periodS / 4);
  ASSERT_TRUE(loop->patches(0, cursor, turned));
  ASSERT_EQ(atRest.size(), 1u);
  ASSERT_EQ(turned.size(), 1u);
  EXPECT_EQ(atRest[0].image.width, size.x);
  EXPECT_EQ(atRest[0].image.height, size.y);
  double diff = 0;
  for (std::size_t i = 0; i < atRest[0].image.pixels.size(); ++i)
    diff += std::abs(atRest[0].image.pixels[i] - turned[0].image.pixels[i]);
  // (A 10° turn of a 24³ head at 48 px per eye, with one eye separation for every angle.)
  EXPECT_GT(diff / atRest[0].image.pixels.size(), 0.001);
  Cursor3D far((b[0] + b[1]) * 0.5);
  auto rig = (*scene)->rigAt(0);
  ASSERT_TRUE(rig);
  far.moveDepth(*rig, -kFrontMm);
  (void)loop->frameAt(0.0);
  ASSERT_TRUE(loop->patches(0, far, noCursor));
  double cursorDiff = 0;
  for (std::size_t i = 0; i < atRest[0].image.pixels.size(); ++i)
    cursorDiff += std::abs(atRest[0].image.pixels[i] - noCursor[0].image.pixels[i]);
  EXPECT_GT(cursorDiff, 1.0) << "moving the cursor changes the live frame";
  FrameScratch scratch;
  EXPECT_TRUE(drawFrame(*loop, *presenter, **ctx, 0, cursor, scratch));
}

}  // namespace
}  // namespace dc::viewer
