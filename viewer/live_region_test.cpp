// Live updates of a followed region or probe: the worker drops points superseded before their
// update began, coarse updates while the point moves are refined once it rests, and at rest
// every eye of every frame equals a single-pass render with the region or probe at the cursor.
#include "viewer/live_region.h"

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <gtest/gtest.h>

#include "viewer/probe_follower.h"
#include "viewer/volume_scene.h"
#include "viewer/window_render.h"
#include "volume/base/format.h"
#include "volume/phantom.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// A region whose updates wait at a gate, recording the points they were asked for.
class GatedRegion final : public FollowedRegion {
 public:
  Result<Image> prepare(int, const Camera& c) override { return Image(c.width, c.height, 4); }
  PixelRect footprint(const Camera&, const glm::dvec3&) const override { return {0, 0, 4, 4}; }
  Result<PixelRect> update(int, const Camera&, const glm::dvec3& centre, Image&) override {
    std::unique_lock lock(m_);
    drawn_.push_back(centre);
    entered_.notify_all();
    open_.wait(lock, [&] { return isOpen_; });
    return PixelRect{0, 0, 4, 4};
  }
  Result<PixelRect> updateCoarse(int slot, const Camera& c, const glm::dvec3& centre, int,
                                 Image& out) override {
    return update(slot, c, centre, out);
  }
  Result<FrontLayer> frontLayer(const Camera&, const glm::dvec3&, glm::ivec2, glm::ivec2,
                                double) const override {
    return FrontLayer{};
  }
  std::size_t bytes() const override { return 0; }
  std::string describe() const override { return "gated"; }

  void waitDrawn(std::size_t n) {
    std::unique_lock lock(m_);
    entered_.wait(lock, [&] { return drawn_.size() >= n; });
  }
  void open() {
    {
      const std::lock_guard lock(m_);
      isOpen_ = true;
    }
    open_.notify_all();
  }
  std::vector<glm::dvec3> drawn() {
    const std::lock_guard lock(m_);
    return drawn_;
  }

 private:
  std::mutex m_;
  std::condition_variable entered_, open_;
  bool isOpen_ = false;
  std::vector<glm::dvec3> drawn_;
};

TEST(LiveRegion, DropsPointsSupersededBeforeTheirUpdate) {
  // While the worker is busy, of the points asked for meanwhile only the newest is drawn.
  GatedRegion region;
  const Camera cam = Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 40, 8, 8, 0.1, 10);
  LiveOptions o;
  o.coarseWhileMoving = false;
  LiveRegion live(region, {cam}, 1, 0.0, o);
  const glm::dvec3 a(1, 0, 0), b(2, 0, 0), c(3, 0, 0);
  live.request({a, {}, {}}, 0);
  region.waitDrawn(1);  // the worker is inside a's update
  live.request({b, {}, {}}, 0);
  live.request({c, {}, {}}, 0);
  live.request({c, {}, {}}, 0);  // the same point again asks for nothing new
  region.open();
  auto exact = live.waitExact(30.0);
  ASSERT_TRUE(exact) << exact.error().str();
  EXPECT_TRUE(*exact);
  EXPECT_EQ(region.drawn(), (std::vector<glm::dvec3>{a, c}));
  const LiveStats st = live.stats();
  EXPECT_EQ(st.posesAsked, 3);
  EXPECT_EQ(st.dropped, 1);
  EXPECT_EQ(st.exactUpdates, 2);
  ASSERT_NE(live.latest(0), nullptr);
  EXPECT_EQ(live.latest(0)->pose, 3u);
}

TransferFunction faintTf() {
  return TransferFunction({{-1000, {0.8, 0.8, 0.8}}, {3000, {1, 1, 1}}},
                          {{-1000, 0.0}, {-300, 0.0}, {200, 0.02}, {3000, 0.06}});
}

double maxDiff(const Image& a, const Image& b) {
  if (a.pixels.size() != b.pixels.size()) return 1e30;
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

TEST(ProbeFollower, EqualsASinglePassProbeRenderAtThePointInEachEye) {
  // Each eye's update equals the probe rendered in one pass at the point, and the plain shaded
  // base elsewhere; a reshaped probe likewise.
  auto ph = makeHeadPhantom({40, 40, 40});
  ASSERT_TRUE(ph);
  const RayCaster caster(ph->volume, faintTf(), 2);
  RenderSettings s;
  s.shading = true;
  s.threads = 2;
  ProbeParams pp;
  pp.size = glm::dvec3(0.2);
  const FocalProbe probe(ph->volume, pp);
  std::string note;
  auto follower = makeProbeFollower({&caster, &probe, s}, 2, note);
  ASSERT_TRUE(follower) << follower.error().str();
  const auto box = ph->volume.worldBounds();
  const glm::dvec3 mid = (box[0] + box[1]) * 0.5;
  const double dist = 2.5 * glm::length(box[1] - box[0]);
  const Camera eyes[2] = {orbitCamera(mid, dist, -3, 0, 30, 72, 64),
                          orbitCamera(mid, dist, 3, 0, 30, 72, 64)};
  for (const FocusShape shape :
       {FocusShape{glm::dvec3(0.2), glm::dvec3(0)}, FocusShape{{0.3, 0.15, 0.2}, {0, 30, 45}}}) {
    (*follower)->reshape(shape);
    for (int e = 0; e < 2; ++e) {
      auto base = (*follower)->prepare(e, eyes[e]);
      ASSERT_TRUE(base) << base.error().str();
      const glm::dvec3 unit(0.4, 0.55, 0.5);
      const glm::dvec3 at = box[0] + unit * (box[1] - box[0]);
      Image shown = *base;
      auto rect = (*follower)->update(e, eyes[e], at, shown);
      ASSERT_TRUE(rect) << rect.error().str();
      EXPECT_GT(rect->area(), 0);
      ProbeParams want = pp;
      want.centre = unit;
      want.size = shape.size;
      want.rotationDeg = shape.rotationDeg;
      const FocalProbe fixed(ph->volume, want);
      auto ref = caster.render(eyes[e], s, fixed.hooks(eyes[e], s));
      ASSERT_TRUE(ref);
      EXPECT_LT(maxDiff(shown, *ref), 1e-5) << "eye " << e;
      EXPECT_GT(maxDiff(shown, *base), 1e-3) << "the probe changes the eye";
    }
  }
}

VolumeSceneParams liveParams(Technique t, OutputMode mode, Cue cue) {
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("stereoscope");
  p.mode = mode;
  p.eyeWidthPx = p.eyeHeightPx = 56;
  p.cue = cue;
  p.motion.frames = 3;
  p.render.sampleStep = 1.0;
  p.render.threads = 2;
  p.render.terminationOpacity = 1.0;  // the two-stage base runs whole rays: compare alike
  p.technique.technique = t;
  p.technique.roi.r0 = p.technique.roi.a0 = 0.2;
  p.technique.probe.size = glm::dvec3(0.2);
  return p;
}

TEST(LiveRegion, AtRestEveryEyeEqualsTheTechniqueAtTheCursor) {
  // After the cursor moves along a path and stops, once the worker is done every frame of the
  // motion sequence shows the region, dual's region or the probe at the cursor in each eye and
  // output mode, as a single-pass render with it fixed there does.
  auto ph = makeHeadPhantom({40, 40, 40});
  ASSERT_TRUE(ph);
  auto second = openSecondVolume(kTumourSource, ph->volume);
  ASSERT_TRUE(second) << second.error().str();
  const Volume& tumour = *second;
  const auto box = ph->volume.worldBounds();
  struct Case {
    Technique t;
    OutputMode mode;
    Cue cue;
  };
  for (const Case c : {Case{Technique::kProbe, OutputMode::kSideBySideFull, Cue::kStereoMotion},
                       Case{Technique::kProbe, OutputMode::kAnaglyphDubois, Cue::kStereoMotion},
                       Case{Technique::kProbe, OutputMode::kMonoRight, Cue::kStereoMotion},
                       Case{Technique::kProbe, OutputMode::kRowInterlaced, Cue::kMotion},
                       Case{Technique::kRegion, OutputMode::kSideBySideFull, Cue::kStereoMotion},
                       Case{Technique::kDual, OutputMode::kSideBySideFull, Cue::kStereoMotion}}) {
    const std::string what =
        strf("technique %d mode %s cue %s", static_cast<int>(c.t),
             std::string(toString(c.mode)).c_str(), std::string(toString(c.cue)).c_str());
    VolumeSceneParams p = liveParams(c.t, c.mode, c.cue);
    // Dual's other modality: seed 003's tumour on the phantom's grid.
    if (c.t == Technique::kDual) p.second = {&tumour, "tumour", "head", std::nullopt};
    p.regionFollowsCursor = true;
    auto scene = VolumeScene::create(ph->volume, faintTf(), p);
    ASSERT_TRUE(scene) << scene.error().str();
    LiveOptions o;
    o.restMs = 50;
    (*scene)->followLive(o);
    auto frames = (*scene)->precompute();
    ASSERT_TRUE(frames) << frames.error().str();
    ASSERT_NE((*scene)->liveRegion(), nullptr) << what;
    Cursor3D cursor;
    Image shown;
    for (int k = 0; k < 12; ++k) {  // a path, one presented frame per step
      const double a = 0.5 * k;
      const glm::dvec3 unit(0.5 + 0.15 * std::cos(a), 0.5 + 0.15 * std::sin(a), 0.5);
      cursor.setWorld(box[0] + unit * (box[1] - box[0]));
      ASSERT_TRUE((*scene)->present((*frames)[k % frames->size()], &cursor, shown));
    }
    auto exact = (*scene)->settle(60.0);
    ASSERT_TRUE(exact) << exact.error().str();
    ASSERT_TRUE(*exact) << what;
    VolumeSceneParams fixed = liveParams(c.t, c.mode, c.cue);
    fixed.second = p.second;
    const glm::dvec3 unit = (cursor.world() - box[0]) / (box[1] - box[0]);
    fixed.technique.roi.centre = fixed.technique.probe.centre = unit;
    auto ref = VolumeScene::create(ph->volume, faintTf(), fixed);
    ASSERT_TRUE(ref);
    auto refFrames = (*ref)->precompute();
    ASSERT_TRUE(refFrames);
    ASSERT_EQ(refFrames->size(), frames->size());
    for (std::size_t f = 0; f < frames->size(); ++f) {
      Image want;
      ASSERT_TRUE((*scene)->present((*frames)[f], &cursor, shown));
      ASSERT_TRUE((*ref)->present((*refFrames)[f], &cursor, want));
      EXPECT_LT(maxDiff(shown, want), 1e-4) << what << " frame " << f;
      EXPECT_GT(maxDiff(shown, (*frames)[f].composed), 1e-3) << what << " frame " << f;
    }
    const LiveStats st = (*scene)->liveRegion()->stats();
    EXPECT_GT(st.presented, 0) << what;
  }
}

TEST(LiveRegion, ACursorIsDrawnOverTheLayerOfTheUpdateItShows) {
  // While the worker lags behind the cursor, a presented frame shows the region (or probe) and
  // the cursor together at one point the worker finished, as a single-pass render with both
  // there, never a cursor layer of another region position; the display casts no ray.
  auto ph = makeHeadPhantom({40, 40, 40});
  ASSERT_TRUE(ph);
  const auto box = ph->volume.worldBounds();
  const auto at = [&](const glm::dvec3& unit) { return box[0] + unit * (box[1] - box[0]); };
  const glm::dvec3 a(0.4, 0.45, 0.5), b(0.62, 0.55, 0.45);
  for (const Technique t : {Technique::kRegion, Technique::kProbe}) {
    VolumeSceneParams p = liveParams(t, OutputMode::kSideBySideFull, Cue::kStereo);
    p.regionFollowsCursor = true;
    auto scene = VolumeScene::create(ph->volume, faintTf(), p);
    ASSERT_TRUE(scene) << scene.error().str();
    LiveOptions o;
    o.restMs = 50;
    (*scene)->followLive(o);
    auto frames = (*scene)->precompute();
    ASSERT_TRUE(frames) << frames.error().str();
    const auto want = [&](const glm::dvec3& unit, const Cursor3D& cursor) {
      VolumeSceneParams fixed = liveParams(t, OutputMode::kSideBySideFull, Cue::kStereo);
      fixed.technique.roi.centre = fixed.technique.probe.centre = unit;
      auto ref = VolumeScene::create(ph->volume, faintTf(), fixed);
      EXPECT_TRUE(ref);
      auto f = (*ref)->precompute();
      EXPECT_TRUE(f);
      Image im;
      EXPECT_TRUE((*ref)->present(f->at(0), &cursor, im));
      return im;
    };
    Cursor3D cursorA, cursorB;
    cursorA.setWorld(at(a));
    cursorB.setWorld(at(b));
    const Image wantA = want(a, cursorA), wantB = want(b, cursorB);
    ASSERT_GT(maxDiff(wantA, wantB), 1e-2);
    Image shown;
    std::int64_t rays = -1;
    ASSERT_TRUE((*scene)->present(frames->at(0), &cursorA, shown, &rays));
    auto exact = (*scene)->settle(60.0);
    ASSERT_TRUE(exact && *exact);
    ASSERT_TRUE((*scene)->present(frames->at(0), &cursorA, shown, &rays));
    EXPECT_EQ(rays, 0);
    EXPECT_LT(maxDiff(shown, wantA), 1e-4);
    // The cursor jumps: the worker has not finished b when this frame is presented (or has).
    ASSERT_TRUE((*scene)->present(frames->at(0), &cursorB, shown, &rays));
    EXPECT_EQ(rays, 0);
    EXPECT_LT(std::min(maxDiff(shown, wantA), maxDiff(shown, wantB)), 1e-4);
    exact = (*scene)->settle(60.0);
    ASSERT_TRUE(exact && *exact);
    ASSERT_TRUE((*scene)->present(frames->at(0), &cursorB, shown, &rays));
    EXPECT_EQ(rays, 0);
    EXPECT_LT(maxDiff(shown, wantB), 1e-4);
  }
}

TEST(LiveRegion, CoarseWhileMovingIsRefinedAtRest) {
  // With a tiny frame budget a moving point's updates are coarse (stride > 1) and near the
  // exact one; once the point rests the same slots are exact.
  auto ph = makeHeadPhantom({40, 40, 40});
  ASSERT_TRUE(ph);
  const RayCaster caster(ph->volume, faintTf(), 2);
  RenderSettings s;
  s.shading = true;
  s.threads = 2;
  const FocalProbe probe(ph->volume, {});
  std::string note;
  auto follower = makeProbeFollower({&caster, &probe, s}, 1, note);
  ASSERT_TRUE(follower);
  const auto box = ph->volume.worldBounds();
  const glm::dvec3 mid = (box[0] + box[1]) * 0.5;
  const Camera cam = orbitCamera(mid, 2.5 * glm::length(box[1] - box[0]), 0, 0, 30, 64, 64);
  auto base = (*follower)->prepare(0, cam);
  ASSERT_TRUE(base);
  LiveOptions o;
  o.frameBudgetMs = 1e-6;
  o.restMs = 400;
  LiveRegion live(**follower, {cam}, 1, 0.0, o);
  live.request({mid, {}, {}}, 0);
  std::shared_ptr<const LiveUpdate> first;
  for (int i = 0; i < 4000 && !first; ++i) {
    first = live.latest(0);
    if (!first) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_NE(first, nullptr);
  EXPECT_GT(first->stride, 1);
  auto exact = live.waitExact(60.0);
  ASSERT_TRUE(exact);
  ASSERT_TRUE(*exact);
  const auto done = live.latest(0);
  ASSERT_NE(done, nullptr);
  EXPECT_EQ(done->stride, 1);
  EXPECT_EQ(done->rect, first->rect);
  // The coarse update differs from the exact one, but not by much on average.
  double sum = 0, worst = 0;
  for (std::size_t i = 0; i < done->pixels.pixels.size(); ++i) {
    const double d = std::abs(done->pixels.pixels[i] - first->pixels.pixels[i]);
    sum += d * d;
    worst = std::max(worst, d);
  }
  const double rmse = std::sqrt(sum / static_cast<double>(done->pixels.pixels.size()));
  EXPECT_GT(worst, 0.0);
  EXPECT_LT(rmse, 0.1);
  const LiveStats st = live.stats();
  EXPECT_GE(st.coarseUpdates, 1);
  EXPECT_EQ(st.exactUpdates, 1);
}

}  // namespace
}  // namespace dc::viewer
