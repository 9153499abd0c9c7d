// The volume scene with seed 000's region enhancement: both eyes show the enhanced region,
// each with its own cone axis, and nothing changes away from it; dual without its second
// volume is refused (two_volume_technique_test.cpp renders it).
#include <gtest/gtest.h>

#include "viewer/volume_scene.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// Faint context: a low-opacity ramp over the phantom's values.
TransferFunction faintTf() {
  return TransferFunction({{-1000, {0.8, 0.8, 0.8}}, {3000, {1, 1, 1}}},
                          {{-1000, 0.0}, {-300, 0.0}, {200, 0.02}, {3000, 0.06}});
}

VolumeSceneParams pairParams() {
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("stereoscope");
  p.mode = OutputMode::kSideBySideFull;
  p.eyeWidthPx = p.eyeHeightPx = 64;
  p.render.sampleStep = 1.0;
  p.render.threads = 2;
  return p;
}

double diffSum(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) s += std::abs(a.at(x, y, c) - b.at(x, y, c));
  return s;
}

TEST(VolumeSceneTechnique, RegionEnhancesBothEyesLocally) {
  // Region enhancement brightens the centre of each eye and leaves the corners as plain DVR.
  auto ph = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(ph);
  VolumeSceneParams plainP = pairParams(), regionP = pairParams();
  regionP.technique.technique = Technique::kRegion;
  regionP.technique.roi.r0 = regionP.technique.roi.a0 = 0.3;
  auto plain = VolumeScene::create(ph->volume, faintTf(), plainP);
  auto region = VolumeScene::create(ph->volume, faintTf(), regionP);
  ASSERT_TRUE(plain && region) << (plain ? region.error().str() : plain.error().str());
  auto a = (*plain)->renderFrame(0), b = (*region)->renderFrame(0);
  ASSERT_TRUE(a && b);
  for (const auto* eyes : {&a->left, &a->right}) ASSERT_GT(eyes->width, 0);
  const int w = a->left.width, h = a->left.height;
  EXPECT_GT(diffSum(a->left, b->left, w / 2 - 4, h / 2 - 4, w / 2 + 4, h / 2 + 4), 0.5);
  EXPECT_GT(diffSum(a->right, b->right, w / 2 - 4, h / 2 - 4, w / 2 + 4, h / 2 + 4), 0.5);
  EXPECT_LT(diffSum(a->left, b->left, 0, 0, 3, 3), 1e-4);
  EXPECT_GT(diffSum(b->left, b->right, 0, 0, w, h), 0.0);  // the eyes see the cone differently
  VolumeSceneParams dual = pairParams();
  dual.technique.technique = Technique::kDual;
  EXPECT_FALSE(VolumeScene::create(ph->volume, faintTf(), dual));
  VolumeSceneParams bad = regionP;
  bad.technique.roi.l = 2.0;
  EXPECT_FALSE(VolumeScene::create(ph->volume, faintTf(), bad));
}

double maxDiff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

// The |difference|-weighted centroid of the columns [x0, x1) of two images.
glm::dvec2 changeCentroid(const Image& a, const Image& b, int x0, int x1) {
  glm::dvec2 sum(0.0);
  double weight = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = x0; x < x1; ++x) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::abs(a.at(x, y, c) - b.at(x, y, c));
      sum += d * glm::dvec2(x + 0.5 - x0, y + 0.5);
      weight += d;
    }
  return weight > 0 ? sum / weight : glm::dvec2(-1.0);
}

TEST(VolumeSceneTechnique, RegionFollowsTheCursorInBothEyes) {
  // The region follows the cursor: each eye shows it where that eye sees the cursor, equal to
  // a render with the region fixed there, by two-stage updates within the budget and by
  // single-pass footprint updates beyond it.
  auto ph = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(ph);
  VolumeSceneParams fp = pairParams();
  fp.render.terminationOpacity = 1.0;  // the two-stage base runs whole rays: compare alike
  fp.technique.technique = Technique::kRegion;
  fp.technique.roi.r0 = fp.technique.roi.a0 = 0.2;
  fp.regionFollowsCursor = true;
  const auto box = ph->volume.worldBounds();
  for (const double budget : {kRegionBudgetMiB, 1e-6}) {
    fp.regionBudgetMiB = budget;
    auto follow = VolumeScene::create(ph->volume, faintTf(), fp);
    ASSERT_TRUE(follow) << follow.error().str();
    auto frames = (*follow)->precompute();
    ASSERT_TRUE(frames) << frames.error().str();
    ASSERT_EQ(frames->size(), 1u);
    ASSERT_NE((*follow)->followedRegion(), nullptr);
    const bool single = (*follow)->regionNote().find("single-pass") != std::string::npos;
    EXPECT_EQ(single, budget < 1.0) << (*follow)->regionNote();
    auto rig = (*follow)->rigAt(0);
    ASSERT_TRUE(rig);
    for (const glm::dvec3 unit : {glm::dvec3(0.3, 0.6, 0.5), glm::dvec3(0.7, 0.4, 0.55)}) {
      Cursor3D cursor;
      cursor.setWorld(box[0] + unit * (box[1] - box[0]));
      Image shown;
      ASSERT_TRUE((*follow)->present((*frames)[0], &cursor, shown));
      VolumeSceneParams fixed = fp;
      fixed.regionFollowsCursor = false;
      fixed.technique.roi.centre = unit;
      auto ref = VolumeScene::create(ph->volume, faintTf(), fixed);
      ASSERT_TRUE(ref);
      auto refFrames = (*ref)->precompute();
      ASSERT_TRUE(refFrames);
      Image want;
      ASSERT_TRUE((*ref)->present((*refFrames)[0], &cursor, want));
      EXPECT_LT(maxDiff(shown, want), 1e-4) << "budget " << budget;
      // Side by side: the left eye in the left half. The change sits at the cursor's pixel.
      const int w = (*frames)[0].left.width;
      for (const Eye eye : {Eye::kLeft, Eye::kRight}) {
        const int x0 = eye == Eye::kLeft ? 0 : w;
        const glm::dvec2 c = changeCentroid(shown, (*frames)[0].composed, x0, x0 + w);
        const glm::dvec3 at = rig->eyeCamera(eye).pixelFromWorld(cursor.world());
        EXPECT_LT(glm::length(c - glm::dvec2(at.x + rig->panPixels(eye), at.y)), 3.0)
            << "eye " << static_cast<int>(eye) << " centroid " << c.x << "," << c.y << " cursor "
            << at.x << "," << at.y;
      }
    }
    // The same point again is served from the last update: no rays re-marched.
    const std::int64_t before = (*follow)->followedRegion()->updates();
    Cursor3D again;
    again.setWorld(box[0] + glm::dvec3(0.7, 0.4, 0.55) * (box[1] - box[0]));
    Image shown;
    ASSERT_TRUE((*follow)->present((*frames)[0], &again, shown));
    EXPECT_EQ((*follow)->followedRegion()->updates(), before);
  }
}

}  // namespace
}  // namespace dc::viewer

namespace dc::viewer {
using namespace dc::volume;
namespace {

TEST(VolumeSceneTechnique, ProbeShowsInBothEyesOfEveryFrame) {
  // Seed 001's probe changes the centre of both eyes of every precomputed motion frame, leaves
  // the corners as shaded DVR draws them, and gives no NaN; a bad ρ is refused.
  auto ph = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(ph);
  VolumeSceneParams plainP = pairParams(), probeP = pairParams();
  plainP.render.shading = true;
  plainP.cue = Cue::kStereoMotion;
  probeP.cue = Cue::kStereoMotion;
  plainP.motion.frames = probeP.motion.frames = 4;
  probeP.technique.technique = Technique::kProbe;
  probeP.technique.probe.size = glm::dvec3(0.2);
  auto plain = VolumeScene::create(ph->volume, faintTf(), plainP);
  auto probe = VolumeScene::create(ph->volume, faintTf(), probeP);
  ASSERT_TRUE(plain && probe) << (plain ? probe.error().str() : plain.error().str());
  auto a = (*plain)->precompute(), b = (*probe)->precompute();
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->size(), b->size());
  ASSERT_GT(b->size(), 1u);
  for (std::size_t f = 0; f < b->size(); f += b->size() / 2) {
    const SceneFrame &pf = (*a)[f], &qf = (*b)[f];
    const int w = pf.left.width, h = pf.left.height;
    for (const auto& [x, y] : {std::pair{&pf.left, &qf.left}, std::pair{&pf.right, &qf.right}}) {
      EXPECT_GT(diffSum(*x, *y, w / 2 - 4, h / 2 - 4, w / 2 + 4, h / 2 + 4), 0.5) << f;
      EXPECT_EQ(diffSum(*x, *y, 0, 0, 3, 3), 0.0) << f;
      for (const float v : y->pixels) ASSERT_TRUE(std::isfinite(v));
    }
  }
  VolumeSceneParams bad = probeP;
  bad.technique.probe.rho = 1.5;
  EXPECT_FALSE(VolumeScene::create(ph->volume, faintTf(), bad));
}

}  // namespace
}  // namespace dc::viewer
