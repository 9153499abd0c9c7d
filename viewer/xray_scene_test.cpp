#include "viewer/xray_scene.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "viewer/stereo_compose.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

// A 32³ beads volume (1 mm voxels) and a 96-column detector fitted to it.
struct Fixture {
  Phantom phantom;
  ScannerGeometry geometry;
};

Fixture makeFixture() {
  auto ph = makeBeadsPhantom({32, 32, 32}, glm::dvec3(1.0), {{{10, 12, 10}, 3.0, 1000}});
  EXPECT_TRUE(ph) << ph.error().str();
  auto g = fitGeometryToVolume(ph->volume, ScannerGeometry::statscan(), 96);
  EXPECT_TRUE(g) << g.error().str();
  return {std::move(*ph), *g};
}

XraySceneParams smallParams(Cue cue = Cue::kStereo) {
  XraySceneParams p;
  p.cue = cue;
  p.thetaLeftDeg = 0;
  p.thetaRightDeg = 10;
  p.rockFrames = 5;
  p.drr.stepVoxels = 1.0;
  p.drr.attenuation.kind = AttenuationMap::Kind::kLinear;
  p.cursorColour = {1.0f, 0.85f, 0.1f};
  return p;
}

// The cursor's coverage-weighted centre in an RGB eye image drawn over grey: a = (r − b)/0.9.
std::optional<glm::dvec2> cursorCentroid(const Image& im, int x0 = 0, int x1 = -1, int y0 = 0,
                                         int y1 = -1) {
  if (x1 < 0) x1 = im.width;
  if (y1 < 0) y1 = im.height;
  double sw = 0, su = 0, sv = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const double a = (im.at(x, y, 0) - im.at(x, y, 2)) / 0.9;
      if (a <= 1e-4) continue;
      sw += a;
      su += a * (x + 0.5);
      sv += a * (y + 0.5);
    }
  if (sw <= 0) return std::nullopt;
  return glm::dvec2(su / sw, sv / sw);
}

glm::dvec3 volumeCentre(const Fixture& f) {
  const auto [lo, hi] = f.phantom.volume.worldBounds();
  return 0.5 * (lo + hi);
}

TEST(XrayScene, CursorLandsInEachEyeWhereProjectPointPutsIt) {
  // The drawn cursor's centre in each eye is projectPoint's pixel at θL and θR (< 0.5 px).
  Fixture f = makeFixture();
  const XraySceneParams p = smallParams();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, p);
  ASSERT_TRUE(s) << s.error().str();
  const glm::dmat4 toScanner = scannerFromWorld(f.phantom.volume, f.geometry, p.drr);
  for (const glm::dvec3 d : {glm::dvec3(0), glm::dvec3(-6, 3, 8), glm::dvec3(5, -4, -9)}) {
    Cursor3D c(volumeCentre(f) + d);
    Image l, r;
    ASSERT_TRUE((*s)->presentEyes(0, &c, l, r));
    const glm::dvec3 scanner(toScanner * glm::dvec4(c.world(), 1));
    auto pl = projectPoint(f.geometry, p.thetaLeftDeg, scanner);
    auto pr = projectPoint(f.geometry, p.thetaRightDeg, scanner);
    ASSERT_TRUE(pl && pr);
    auto cl = cursorCentroid(l), cr = cursorCentroid(r);
    ASSERT_TRUE(cl && cr);
    EXPECT_LT(glm::length(*cl - pl->pixel), 0.5) << cl->x << "," << cl->y;
    EXPECT_LT(glm::length(*cr - pr->pixel), 0.5) << cr->x << "," << cr->y;
  }
}

TEST(XrayScene, DisparityChangesWithDepthAsTheModelPredicts) {
  // Along the scanner's z, the measured parallax follows projectToPair and changes monotonically.
  Fixture f = makeFixture();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams());
  ASSERT_TRUE(s);
  const glm::dvec3 centreScanner = (*s)->scannerFromWorld(volumeCentre(f));
  std::vector<double> measured;
  for (double dz : {-12.0, 0.0, 12.0}) {
    Cursor3D c((*s)->worldFromScanner(centreScanner + glm::dvec3(0, 0, dz)));
    Image l, r;
    ASSERT_TRUE((*s)->presentEyes(0, &c, l, r));
    auto pair = (*s)->project(0, c.world());
    ASSERT_TRUE(pair);
    const double parallax = cursorCentroid(r)->x - cursorCentroid(l)->x;
    EXPECT_NEAR(parallax, pair->parallaxPx, 0.5);
    EXPECT_NEAR(cursorCentroid(r)->y, cursorCentroid(l)->y, 0.05);  // no vertical parallax
    measured.push_back(parallax);
  }
  EXPECT_GT(std::abs(measured[2] - measured[0]), 2.0);
  EXPECT_EQ(measured[0] < measured[1], measured[1] < measured[2]);
}

TEST(XrayScene, CursorAppearsInEveryOutputModeWhereTheLayoutPutsIt) {
  // For each output mode, the cursor changes only pixels composedRects maps its eye window
  // to, and in full side-by-side / top-bottom / mono its centre sits at the eye's offset.
  Fixture f = makeFixture();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams());
  ASSERT_TRUE(s);
  const int w = (*s)->eyeWidth(), h = (*s)->eyeHeight();
  Cursor3D c(volumeCentre(f) + glm::dvec3(3, 2, -5));
  auto pair = (*s)->project(0, c.world());
  ASSERT_TRUE(pair);
  const glm::dvec2 ul = pair->views[0].pixel, ur = pair->views[1].pixel;
  const double rad = (*s)->params().cursorRadiusPx + 2;
  const glm::ivec4 eyeRect(
      int(std::floor(std::min(ul.x, ur.x) - rad)), int(std::floor(std::min(ul.y, ur.y) - rad)),
      int(std::ceil(std::max(ul.x, ur.x) + rad)), int(std::ceil(std::max(ul.y, ur.y) + rad)));
  for (const std::string& name : outputModeNames()) {
    const OutputMode mode = *parseOutputMode(name);
    if (mode == OutputMode::kQuadBuffer) continue;
    (*s)->setMode(mode);
    Image plain, withCursor;
    ASSERT_TRUE((*s)->present(0, nullptr, plain));
    ASSERT_TRUE((*s)->present(0, &c, withCursor)) << name;
    const glm::ivec2 size = composedSize(mode, w, h);
    ASSERT_EQ(withCursor.width, size.x);
    ASSERT_EQ(withCursor.height, size.y);
    const auto rects = composedRects(mode, w, h, eyeRect);
    int changed = 0;
    for (int y = 0; y < size.y; ++y)
      for (int x = 0; x < size.x; ++x) {
        bool differs = false;
        for (int ch = 0; ch < plain.channels; ++ch)
          differs |= plain.at(x, y, ch) != withCursor.at(x, y, ch);
        if (!differs) continue;
        ++changed;
        bool inside = false;
        for (const glm::ivec4& rc : rects) inside |= x >= rc.x && x < rc.z && y >= rc.y && y < rc.w;
        EXPECT_TRUE(inside) << name << " changed pixel " << x << "," << y;
      }
    EXPECT_GT(changed, 0) << name;
    auto near = [&](std::optional<glm::dvec2> got, glm::dvec2 want) {
      ASSERT_TRUE(got) << name;
      EXPECT_LT(glm::length(*got - want), 0.5) << name;
    };
    if (mode == OutputMode::kSideBySideFull) {
      near(cursorCentroid(withCursor, 0, w), ul);
      near(cursorCentroid(withCursor, w, 2 * w), ur + glm::dvec2(w, 0));
    } else if (mode == OutputMode::kTopBottom) {
      near(cursorCentroid(withCursor, 0, w, 0, h), ul);
      near(cursorCentroid(withCursor, 0, w, h, 2 * h), ur + glm::dvec2(0, h));
    } else if (mode == OutputMode::kMonoLeft) {
      near(cursorCentroid(withCursor), ul);
    } else if (mode == OutputMode::kMonoRight) {
      near(cursorCentroid(withCursor), ur);
    }
  }
}

TEST(XrayScene, PatchesOverTheCachedFrameGiveThePresentedImage) {
  // In every output mode, applying the cursor's patches to the cached composition equals
  // present(); the patches cover only a small part of the image.
  Fixture f = makeFixture();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams(Cue::kStereoMotion));
  ASSERT_TRUE(s);
  Cursor3D c(volumeCentre(f) + glm::dvec3(-4, 3, 6));
  c.confirm();
  c.setWorld(volumeCentre(f) + glm::dvec3(5, -2, -7));
  for (const std::string& name : outputModeNames()) {
    const OutputMode mode = *parseOutputMode(name);
    if (mode == OutputMode::kQuadBuffer) continue;
    (*s)->setMode(mode);
    auto cached = (*s)->composedFrames();
    ASSERT_TRUE(cached);
    for (int i : {0, 3}) {
      std::vector<ImagePatch> patches;
      ASSERT_TRUE((*s)->presentPatches(i, c, patches)) << name;
      ASSERT_FALSE(patches.empty()) << name;
      Image patched = (*cached)[i], full;
      applyPatches(patches, patched);
      ASSERT_TRUE((*s)->present(i, &c, full));
      EXPECT_EQ(patched.pixels, full.pixels) << name << " frame " << i;
      std::size_t area = 0;
      for (const auto& p : patches) area += std::size_t(p.image.width) * p.image.height;
      EXPECT_LT(area, std::size_t(full.width) * full.height / 2) << name;
    }
  }
}

TEST(XrayScene, MotionOnlyBuildsNoSecondEyeAndStereoOnlyNoSequence) {
  // Each condition synthesises only the radiographs it shows.
  Fixture f = makeFixture();
  auto motion = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams(Cue::kMotion));
  ASSERT_TRUE(motion);
  EXPECT_EQ((*motion)->frameCount(), 5);
  EXPECT_EQ((*motion)->drrRenders(), 5);
  EXPECT_EQ((*motion)->effectiveMode(), OutputMode::kMonoLeft);
  for (int i = 0; i < 5; ++i) {
    EXPECT_TRUE((*motion)->frame(i).right.pixels.empty());
    EXPECT_NEAR((*motion)->frame(i).thetaLeftDeg, 5.0 - 5.0 + 2.5 * i, 1e-12);  // mid ± 5°
  }
  auto stereo = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams(Cue::kStereo));
  ASSERT_TRUE(stereo);
  EXPECT_EQ((*stereo)->frameCount(), 1);
  EXPECT_EQ((*stereo)->drrRenders(), 2);
  auto both = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams(Cue::kStereoMotion));
  ASSERT_TRUE(both);
  EXPECT_EQ((*both)->frameCount(), 5);
  EXPECT_EQ((*both)->drrRenders(), 10);
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR((*both)->frame(i).thetaRightDeg - (*both)->frame(i).thetaLeftDeg, 10.0, 1e-12);
}

TEST(XrayScene, MovingTheCursorDoesNotRecomputeRadiographs) {
  // Cursor moves and presents leave the DRR count and the cached radiographs unchanged.
  Fixture f = makeFixture();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams(Cue::kStereoMotion));
  ASSERT_TRUE(s);
  const std::int64_t before = (*s)->drrRenders();
  const std::vector<float> cached = (*s)->frame(2).left.pixels;
  Cursor3D c(volumeCentre(f));
  Image out;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE((*s)->moveCursorToPixel(i % 5, glm::dvec2(30 + i, 15), c));
    ASSERT_TRUE((*s)->moveCursorDepth(i % 5, 0.5, c));
    if (i % 4 == 0) c.confirm();
    ASSERT_TRUE((*s)->present(i % 5, &c, out));
  }
  EXPECT_EQ((*s)->drrRenders(), before);
  EXPECT_EQ((*s)->frame(2).left.pixels, cached);
}

TEST(XrayScene, CursorInputFollowsTheFanRays) {
  // moveCursorToPixel puts the cursor under that left pixel; moveCursorDepth keeps the left
  // pixel and changes only the parallax.
  Fixture f = makeFixture();
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, smallParams());
  ASSERT_TRUE(s);
  Cursor3D c(volumeCentre(f));
  const double depthBefore = (*s)->project(0, c.world())->views[0].depthPx;
  ASSERT_TRUE((*s)->moveCursorToPixel(0, glm::dvec2(40.3, 20.7), c));
  auto a = (*s)->project(0, c.world());
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->views[0].pixel.x, 40.3, 1e-6);
  EXPECT_NEAR(a->views[0].pixel.y, 20.7, 1e-6);
  EXPECT_NEAR(a->views[0].depthPx, depthBefore, 1e-6 * depthBefore);
  ASSERT_TRUE((*s)->moveCursorDepth(0, 10.0, c));
  auto b = (*s)->project(0, c.world());
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->views[0].pixel.x, 40.3, 1e-6);
  EXPECT_NEAR(b->views[0].pixel.y, 20.7, 1e-6);
  EXPECT_GT(std::abs(b->parallaxPx - a->parallaxPx), 1.0);
  // In the right eye, the pixel is the right view's.
  ASSERT_TRUE((*s)->moveCursorToPixel(0, glm::dvec2(50.2, 18.4), c, true));
  auto r = (*s)->project(0, c.world());
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->views[1].pixel.x, 50.2, 1e-6);
  EXPECT_NEAR(r->views[1].pixel.y, 18.4, 1e-6);
  // Moving it onto or behind the source is refused and leaves it where it was.
  const glm::dvec3 kept = c.world();
  EXPECT_FALSE((*s)->moveCursorDepth(0, -1e4, c));
  EXPECT_EQ(c.world(), kept);
}

TEST(XrayScene, QuadBufferGivesBothEyesAndComposesNothing) {
  // Quad-buffer: each eye with its sprites for its own back buffer, no composed cache.
  Fixture f = makeFixture();
  XraySceneParams p = smallParams();
  p.mode = OutputMode::kQuadBuffer;
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, p);
  ASSERT_TRUE(s) << s.error().str();
  EXPECT_EQ((*s)->effectiveMode(), OutputMode::kQuadBuffer);
  EXPECT_FALSE((*s)->composedFrames());
  Cursor3D cursor(glm::dvec3(0));
  Image l, r;
  ASSERT_TRUE((*s)->presentEyes(0, &cursor, l, r));
  EXPECT_EQ(l.width, f.geometry.widthPx);
  EXPECT_EQ(r.width, f.geometry.widthPx);
  double dl = 0, dr = 0;  // the cursor drawn into each eye
  for (std::size_t i = 0; i < l.pixels.size(); ++i) {
    dl += std::abs(l.pixels[i] - (*s)->frame(0).left.pixels[i]);
    dr += std::abs(r.pixels[i] - (*s)->frame(0).right.pixels[i]);
  }
  EXPECT_GT(dl, 0.5);
  EXPECT_GT(dr, 0.5);
}

TEST(XrayScene, DisplayWindowIsOneForAllFrames) {
  // Auto: the range of every radiograph of the sequence maps to black..white, the same for
  // all frames (the motion cue does not flicker); a given window clamps; a reversed one is
  // refused.
  Fixture f = makeFixture();
  XraySceneParams p = smallParams(Cue::kMotion);
  auto s = XrayScene::fromVolume(f.phantom.volume, f.geometry, p);
  ASSERT_TRUE(s) << s.error().str();
  float lo = 1, hi = 0;
  std::vector<float> framesMax;
  for (int i = 0; i < (*s)->frameCount(); ++i) {
    const Image& im = (*s)->frame(i).left;
    float m = 0;
    for (float v : im.pixels) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      m = std::max(m, v);
    }
    framesMax.push_back(m);
  }
  EXPECT_FLOAT_EQ(lo, 0.0f);
  EXPECT_FLOAT_EQ(hi, 1.0f);
  EXPECT_GT((*s)->displayWindow().y, (*s)->displayWindow().x);
  // One window: not every frame reaches white on its own.
  EXPECT_LT(*std::min_element(framesMax.begin(), framesMax.end()), 1.0f);

  p.displayWindow = glm::dvec2(0.0, 1e-3);  // nearly everything above: clamped to white
  auto clamped = XrayScene::fromVolume(f.phantom.volume, f.geometry, p);
  ASSERT_TRUE(clamped);
  auto white = [](const Image& im) { return std::count(im.pixels.begin(), im.pixels.end(), 1.0f); };
  EXPECT_GT(white((*clamped)->frame(0).left), 10 * std::max<long>(1, white((*s)->frame(0).left)));
  p.displayWindow = glm::dvec2(0.5, 0.5);
  EXPECT_FALSE(XrayScene::fromVolume(f.phantom.volume, f.geometry, p));
  p.displayWindow = glm::dvec2(NAN, 1.0);
  EXPECT_FALSE(XrayScene::fromVolume(f.phantom.volume, f.geometry, p));
}

TEST(XrayScene, PlannedPairMeetsTheParallaxBudget) {
  // The planned second angle gives the budget's parallax at the volume box's worst corner
  // region (within the planner's tolerance); an unreachable budget says so with the most the
  // gantry gives.
  Fixture f = makeFixture();
  ParallaxBudget b;
  b.kind = ParallaxBudget::Kind::kImagePx;
  b.value = 3.0;
  auto plan = planPairForVolume(f.phantom.volume, f.geometry, DrrOptions{}, 0.0, b);
  ASSERT_TRUE(plan) << plan.error().str();
  ASSERT_TRUE(plan->met) << plan->message;
  EXPECT_GT(plan->secondThetaDeg, 0.0);
  EXPECT_NEAR(plan->maxParallaxPx, 3.0, 1e-3);
  // The corners of the volume's box through the pair: none beyond the budget.
  const glm::dmat4 toScanner = scannerFromWorld(f.phantom.volume, f.geometry, DrrOptions{});
  const auto [lo, hi] = f.phantom.volume.worldBounds();
  double worst = 0;
  for (int k = 0; k < 8; ++k) {
    const glm::dvec3 c(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
    auto pr = projectToPair(f.geometry, 0.0, plan->secondThetaDeg,
                            glm::dvec3(toScanner * glm::dvec4(c, 1.0)));
    ASSERT_TRUE(pr);
    worst = std::max(worst, std::abs(pr->parallaxPx));
  }
  EXPECT_LE(worst, 3.0 + 1e-3);
  b.value = 1e6;
  auto far = planPairForVolume(f.phantom.volume, f.geometry, DrrOptions{}, 0.0, b);
  ASSERT_TRUE(far);
  EXPECT_FALSE(far->met);
  EXPECT_FALSE(far->message.empty());
}

TEST(XrayScene, SpriteCentreFindsTheDrawnCursor) {
  // The drawn ring-and-cross is symmetric: its centre is the continuous position it was drawn
  // at, to a small fraction of a pixel; nothing drawn, no centre.
  Image plain(64, 40, 3, 0.4f);
  for (int y = 0; y < plain.height; ++y)  // a grey ramp under the sprite, as in a radiograph
    for (int x = 0; x < plain.width; ++x)
      for (int c = 0; c < 3; ++c) plain.at(x, y, c) = 0.15f + 0.8f * x / plain.width;
  for (const glm::dvec2 at : {glm::dvec2(20.3, 10.7), glm::dvec2(40.5, 30.5)}) {
    Image drawn = plain;
    drawXrayCursor(drawn, at, 5.0, {1.0f, 0.85f, 0.1f});
    auto c = spriteCentre(drawn, plain);
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->x, at.x, 0.05);
    EXPECT_NEAR(c->y, at.y, 0.05);
  }
  EXPECT_FALSE(spriteCentre(plain, plain));
}

TEST(XrayScene, RefusesBadInput) {
  // Empty rocking, mismatched images and same-angle pairs are refused; a
  // cursor behind the source is an error, not a drawing.
  Fixture f = makeFixture();
  XraySceneParams p = smallParams(Cue::kMotion);
  p.rockFrames = 0;
  EXPECT_FALSE(XrayScene::fromVolume(f.phantom.volume, f.geometry, p));
  const Image im(f.geometry.widthPx, f.geometry.heightPx, 1, 0.5f);
  EXPECT_FALSE(XrayScene::fromImages({im, im, im}, {0, 5, 10}, f.geometry, smallParams()));
  EXPECT_FALSE(XrayScene::fromImages({im, im}, {5, 5}, f.geometry, smallParams()));
  EXPECT_FALSE(XrayScene::fromImages({Image(3, 3, 1), im}, {0, 5}, f.geometry, smallParams()));
  auto s = XrayScene::fromImages({im, im}, {0, 5}, f.geometry, smallParams());
  ASSERT_TRUE(s) << s.error().str();
  Cursor3D behind(glm::dvec3(0, 0, -50));  // loaded images: world is the scanner frame
  Image out;
  EXPECT_FALSE((*s)->present(0, &behind, out));
}

TEST(XrayScene, LoadedSequenceFormsPairsFramesApart) {
  // A loaded sequence in stereo-motion pairs frame i with i + framesApart, at their angles.
  Fixture f = makeFixture();
  std::vector<Image> images(4, Image(f.geometry.widthPx, f.geometry.heightPx, 1, 0.3f));
  auto s =
      XrayScene::fromImages(images, {0, 2, 4, 6}, f.geometry, smallParams(Cue::kStereoMotion), 2);
  ASSERT_TRUE(s) << s.error().str();
  ASSERT_EQ((*s)->frameCount(), 2);
  EXPECT_EQ((*s)->frame(1).thetaLeftDeg, 2);
  EXPECT_EQ((*s)->frame(1).thetaRightDeg, 6);
  EXPECT_EQ((*s)->drrRenders(), 0);
}

}  // namespace
}  // namespace dc::viewer
