#include "viewer/volume_scene.h"

#include <cmath>

#include <gtest/gtest.h>

#include "viewer/packed_frames.h"
#include "viewer/stereo_compose.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// A white, fully opaque (or `alpha`) bead classification on an empty background.
TransferFunction beadTf(double alpha = 1.0) {
  return TransferFunction({{0, {1, 1, 1}}, {1000, {1, 1, 1}}},
                          {{0, 0.0}, {300, 0.0}, {600, alpha}, {1000, alpha}});
}

Phantom bead(const glm::dvec3& centre, double radius = 4) {
  auto ph = makeBeadsPhantom({64, 64, 64}, glm::dvec3(1), {{centre, radius, 1000}});
  EXPECT_TRUE(ph);
  return std::move(*ph);
}

VolumeSceneParams sceneParams(OutputMode mode, CameraModel model = CameraModel::kOffAxis) {
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("stereoscope");
  p.mode = mode;
  p.model = model;
  p.eyeWidthPx = 256;
  p.eyeHeightPx = 256;
  p.render.sampleStep = 0.25;
  return p;
}

// Intensity centroid (x) of the columns [x0, x1) of an image.
double centroidX(const Image& im, int x0, int x1) {
  double sum = 0, wsum = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double v = im.at(x, y, 0);
      sum += v * (x + 0.5);
      wsum += v;
    }
  }
  return wsum > 0 ? sum / wsum : NAN;
}

// A bead at a known depth, rendered side by side, lands at the disparity of eq. 15 in pixels
// (behind the screen uncrossed, in front crossed), for off-axis and on-axis rigs.
TEST(VolumeScene, BeadLandsAtExpectedDisparity) {
  for (auto model : {CameraModel::kOffAxis, CameraModel::kOnAxis}) {
    for (double z : {10.0, 54.0}) {  // world +z points at the viewer (azimuth 0)
      const glm::dvec3 centre(32, 30, z);
      Phantom ph = bead(centre);
      VolumeSceneParams sp = sceneParams(OutputMode::kSideBySideFull, model);
      sp.eyeSeparationMm = 30.0;  // the budget's hyperstereo would pan on-axis eyes off-screen
      auto scene = VolumeScene::create(ph.volume, beadTf(), sp);
      ASSERT_TRUE(scene) << scene.error().str();
      auto frame = (*scene)->renderFrame(0);
      ASSERT_TRUE(frame);
      Image sbs;
      ASSERT_TRUE((*scene)->present(*frame, nullptr, sbs));
      ASSERT_EQ(sbs.width, 512);
      const double measured = centroidX(sbs, 256, 512) - 256 - centroidX(sbs, 0, 256);
      auto rig = (*scene)->rigAt(0);
      const double ppm = rig->params().viewport.pixelsPerMm();
      // The centre of a sphere: eq. 15 at its display depth; on-axis adds the pan rounding.
      double expected =
          rig->closedFormParallaxMm(ph.volume.worldBounds()[0] * 0.0 + centre).x * ppm;
      expected += (rig->panPixels(Eye::kRight) - rig->exactPanPixels(Eye::kRight)) -
                  (rig->panPixels(Eye::kLeft) - rig->exactPanPixels(Eye::kLeft));
      EXPECT_NEAR(measured, expected, 0.25) << toString(model) << " z=" << z;
      EXPECT_GT(z < 32 ? expected : -expected, 1.0);  // far: uncrossed, near: crossed
    }
  }
}

// The cursor is hidden by an opaque bead in front of it, visible in front of the bead, and
// partly covered by a translucent one; drawing it casts only the rays under it.
TEST(VolumeScene, CursorIsOccludedByTheVolumeInFront) {
  const glm::dvec3 centre(32, 32, 32);
  Phantom ph = bead(centre, 8);
  for (double alpha : {1.0, 0.02}) {
    VolumeSceneParams sp = sceneParams(OutputMode::kMonoLeft);
    sp.cue = Cue::kMotion;  // the centre eye: cursor and bead centre share a pixel
    auto scene = VolumeScene::create(ph.volume, beadTf(alpha), sp);
    ASSERT_TRUE(scene);
    auto frame = (*scene)->renderFrame(0);
    ASSERT_TRUE(frame);
    auto rig = (*scene)->rigAt(0);
    const glm::dvec3 px = rig->project(Eye::kCentre, centre);
    const int x = static_cast<int>(px.x), y = static_cast<int>(px.y);
    Image out;
    std::int64_t rays = 0;
    Cursor3D behind(centre - glm::dvec3(0, 0, 20));  // farther from the viewer
    ASSERT_TRUE((*scene)->present(*frame, &behind, out, &rays));
    EXPECT_GT(rays, 0);
    EXPECT_LT(rays, 256 * 256 / 20);
    // The bead is white, the cursor yellow (blue 0.1 of its red): compare red and blue.
    const float baseR = frame->left.at(x, y, 0), baseB = frame->left.at(x, y, 2);
    const float hiddenR = out.at(x, y, 0), hiddenB = out.at(x, y, 2);
    Cursor3D front(centre + glm::dvec3(0, 0, 20));
    ASSERT_TRUE((*scene)->present(*frame, &front, out, &rays));
    const float shownR = out.at(x, y, 0), shownB = out.at(x, y, 2);
    EXPECT_GT(shownR, 0.9f);  // in front: the cursor itself, whatever lies behind
    EXPECT_LT(shownB, 0.2f);
    if (alpha == 1.0) {
      EXPECT_NEAR(hiddenR, baseR, 1e-3) << "an opaque bead hides the cursor behind it";
      EXPECT_NEAR(hiddenB, baseB, 1e-3);
    } else {
      // A faint bead in front: the cursor shows through, dimmed by the bead's transmittance.
      EXPECT_GT(hiddenR, baseR + 0.3f) << "a faint bead lets the cursor behind show through";
      EXPECT_GT(hiddenB, shownB + 0.1f);  // the bead in front adds its white
    }
  }
}

// The shared pair (left rendered, right warped) stays close to the exact pair.
TEST(VolumeScene, SharedPairApproximatesExactPair) {
  Phantom ph = bead({28, 34, 20}, 6);
  VolumeSceneParams sp = sceneParams(OutputMode::kSideBySideFull);
  sp.eyeSeparationMm = 30.0;
  auto exact = VolumeScene::create(ph.volume, beadTf(0.6), sp);
  sp.strategy = PairStrategy::kShared;
  auto shared = VolumeScene::create(ph.volume, beadTf(0.6), sp);
  ASSERT_TRUE(exact && shared);
  auto a = (*exact)->renderFrame(0);
  auto b = (*shared)->renderFrame(0);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->left.pixels, b->left.pixels);
  double se = 0;
  for (std::size_t i = 0; i < a->right.pixels.size(); ++i) {
    se += std::pow(a->right.pixels[i] - b->right.pixels[i], 2);
  }
  EXPECT_LT(std::sqrt(se / a->right.pixels.size()), 0.02);
  // The warped bead sits where the exact render puts it.
  EXPECT_NEAR(centroidX(b->right, 0, 256), centroidX(a->right, 0, 256), 0.3);
}

// Conditions get only what they need: motion-only renders one eye per frame of a period,
// stereo-only one pair and no sequence.
TEST(VolumeScene, ConditionsRenderOnlyWhatTheyNeed) {
  Phantom ph = bead({32, 32, 32});
  VolumeSceneParams p = sceneParams(OutputMode::kAnaglyphDubois);
  p.eyeWidthPx = p.eyeHeightPx = 32;
  p.cue = Cue::kMotion;
  p.motion.frames = 4;
  auto motion = VolumeScene::create(ph.volume, beadTf(), p);
  ASSERT_TRUE(motion);
  auto seq = (*motion)->precompute();
  ASSERT_TRUE(seq);
  ASSERT_EQ(seq->size(), 4u);
  EXPECT_TRUE((*seq)[1].right.pixels.empty());
  EXPECT_EQ((*seq)[1].left.width, 32);
  EXPECT_NEAR((*seq)[1].spinDeg, p.motion.amplitudeDeg, 1e-9);  // t = T/4: the turning point
  Image out;
  ASSERT_TRUE((*motion)->present((*seq)[0], nullptr, out));
  EXPECT_EQ(out.width, 32);
  p.cue = Cue::kStereo;
  auto stereo = VolumeScene::create(ph.volume, beadTf(), p);
  auto one = (*stereo)->precompute();
  ASSERT_TRUE(one);
  ASSERT_EQ(one->size(), 1u);
  EXPECT_FALSE((*one)[0].right.pixels.empty());
  p.cue = Cue::kStereoMotion;
  p.motion.periodS = -1;
  EXPECT_FALSE(VolumeScene::create(ph.volume, beadTf(), p));
}

// Packing the frames as precompute makes them gives the store packing them afterwards gives,
// byte for byte, while never more than one new frame's float images are held: each frame
// reaches the callback as it is made, and a repeated angle's copy arrives without images.
TEST(VolumeScene, PrecomputePacksFramesAsTheyAreMade) {
  Phantom ph = bead({32, 32, 32});
  VolumeSceneParams p = sceneParams(OutputMode::kAnaglyphDubois);
  p.eyeWidthPx = p.eyeHeightPx = 32;
  p.cue = Cue::kStereoMotion;
  p.motion.frames = 8;
  auto scene = VolumeScene::create(ph.volume, beadTf(), p);
  ASSERT_TRUE(scene);
  auto whole = (*scene)->precompute();
  ASSERT_TRUE(whole);
  const PackedFrames after(std::move(*whole));
  PackedFrames asMade;
  int withImages = 0;
  auto frames = (*scene)->precompute(nullptr, [&](SceneFrame& f) {
    withImages += f.left.pixels.empty() ? 0 : 1;
    asMade.add(f);
    EXPECT_TRUE(f.left.pixels.empty() && f.right.pixels.empty() && f.composed.pixels.empty());
  });
  ASSERT_TRUE(frames);
  ASSERT_EQ(frames->size(), 8u);
  EXPECT_EQ(withImages, after.distinct());
  EXPECT_LT(after.distinct(), 8) << "a rocking period repeats angles";
  ASSERT_EQ(asMade.size(), after.size());
  EXPECT_EQ(asMade.distinct(), after.distinct());
  EXPECT_EQ(asMade.bytes(), after.bytes());
  EXPECT_EQ(asMade.floatBytes(), after.floatBytes());
  for (int i = 0; i < after.size(); ++i) {
    const std::vector<float> want = after.frame(i).composed.pixels;
    EXPECT_EQ(asMade.frame(i).composed.pixels, want) << i;
    EXPECT_EQ(asMade.spinDeg(i), after.spinDeg(i));
  }
}

// Recomposing only the cursor's window of a cached frame gives the same image as drawing the
// cursor into whole eye copies and composing them, in every layout family.
TEST(VolumeScene, WindowedCursorCompositeEqualsFullComposite) {
  Phantom ph = bead({30, 32, 34}, 6);
  for (auto mode :
       {OutputMode::kSideBySideFull, OutputMode::kSideBySideHalf, OutputMode::kAnaglyphDubois,
        OutputMode::kCheckerboard, OutputMode::kMonoRight}) {
    VolumeSceneParams p = sceneParams(mode);
    p.eyeWidthPx = p.eyeHeightPx = 96;
    auto scene = VolumeScene::create(ph.volume, beadTf(0.3), p);
    ASSERT_TRUE(scene);
    auto frames = (*scene)->precompute();
    ASSERT_TRUE(frames);
    Cursor3D c({28, 30, 40});
    c.confirm();
    c.setWorld({34, 33, 26});
    Image windowed, left, right;
    ASSERT_TRUE((*scene)->present((*frames)[0], &c, windowed));
    ASSERT_TRUE((*scene)->presentEyes((*frames)[0], c, left, right));
    auto full = composeStereo(left, right, mode);
    ASSERT_TRUE(full);
    EXPECT_EQ(windowed.pixels, full->pixels) << toString(mode);
    EXPECT_NE(windowed.pixels, (*frames)[0].composed.pixels) << "the cursor must show";
  }
}

// Moving the cursor with the mouse keeps its depth and puts it under the pointer; the wheel
// moves it in depth; confirming leaves a marker.
// The largest of |crossed| and uncrossed parallax of a rig, in degrees.
double worstParallaxDeg(const StereoRig& rig) {
  const ParallaxReport r = rig.parallaxReport();
  return std::max(-r.crossedDeg, r.uncrossedDeg);
}

TEST(VolumeScene, MotionSequenceKeepsOneEyeSeparationWithinTheBudget) {
  // With the budget's eye separation (none given), every frame of a rocking sequence of a
  // flat volume uses one separation: the largest that keeps every frame within the budget
  // (one angle at it). Stereo alone uses its one angle's; a given separation is kept; a cue
  // showing one eye has none.
  auto ph = makeBeadsPhantom({96, 64, 16}, glm::dvec3(1), {{{48, 32, 8}, 4, 1000}});
  ASSERT_TRUE(ph);
  VolumeSceneParams sp = sceneParams(OutputMode::kAnaglyphDubois);
  sp.cue = Cue::kStereoMotion;
  sp.motion.amplitudeDeg = 40;
  sp.motion.frames = 24;
  auto scene = VolumeScene::create(ph->volume, beadTf(), sp);
  ASSERT_TRUE(scene) << scene.error().str();
  const std::optional<double> t = (*scene)->eyeSeparationMm();
  ASSERT_TRUE(t);
  double worst = 0;
  for (double a : sequenceAngles(sp.motion)) {
    auto rig = (*scene)->rigAt(a);
    ASSERT_TRUE(rig);
    EXPECT_EQ(rig->eyeSeparationMm(), *t) << a;
    EXPECT_FALSE(rig->parallaxReport().overBudget) << a;
    worst = std::max(worst, worstParallaxDeg(*rig));
  }
  EXPECT_NEAR(worst, sp.budgetDeg, 1e-6);
  // Face-on, the flat volume alone would allow more separation than the sequence's.
  sp.cue = Cue::kStereo;
  auto still = VolumeScene::create(ph->volume, beadTf(), sp);
  ASSERT_TRUE(still);
  auto rig0 = (*still)->rigAt(0);
  ASSERT_TRUE(rig0);
  EXPECT_EQ((*still)->eyeSeparationMm(), rig0->eyeSeparationMm());
  EXPECT_NEAR(worstParallaxDeg(*rig0), sp.budgetDeg, 1e-6);
  EXPECT_GT(*(*still)->eyeSeparationMm(), *t * 1.01);
  // Switching the cue re-derives it.
  (*still)->setCue(Cue::kStereoMotion);
  EXPECT_EQ((*still)->eyeSeparationMm(), t);
  (*still)->setCue(Cue::kMotion);
  EXPECT_FALSE((*still)->eyeSeparationMm());
  sp.eyeSeparationMm = 12.5;
  sp.cue = Cue::kStereoMotion;
  auto given = VolumeScene::create(ph->volume, beadTf(), sp);
  ASSERT_TRUE(given);
  EXPECT_EQ((*given)->eyeSeparationMm(), 12.5);
  EXPECT_EQ((*given)->rigAt(sequenceAngles(sp.motion)[3])->eyeSeparationMm(), 12.5);
}

TEST(Cursor, MouseAndDepthMoves) {
  Phantom ph = bead({32, 32, 32});
  auto scene = VolumeScene::create(ph.volume, beadTf(), sceneParams(OutputMode::kSideBySideFull));
  ASSERT_TRUE(scene);
  auto rig = (*scene)->rigAt(0);
  Cursor3D c({32, 32, 32});
  const double z0 = rig->displayFromWorld(c.world()).z;
  c.moveToPixel(*rig, Eye::kRight, {100.5, 80.25});
  const glm::dvec3 px = rig->project(Eye::kRight, c.world());
  EXPECT_NEAR(px.x, 100.5, 1e-6);
  EXPECT_NEAR(px.y, 80.25, 1e-6);
  EXPECT_NEAR(rig->displayFromWorld(c.world()).z, z0, 1e-9);
  c.moveDepth(*rig, 5.0);
  EXPECT_NEAR(rig->displayFromWorld(c.world()).z, z0 + 5.0, 1e-9);
  const glm::dvec3 m = c.confirm();
  ASSERT_EQ(c.markers().size(), 1u);
  EXPECT_EQ(c.markers()[0], m);
}

}  // namespace
}  // namespace dc::viewer
