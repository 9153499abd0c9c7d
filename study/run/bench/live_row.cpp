#include "study/run/bench/live_row.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "study/run/bench/bench.h"
#include "viewer/probe_follower.h"
#include "viewer/volume_scene.h"
#include "volume/base/format.h"
#include "volume/image_compare.h"
#include "volume/phantom.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())) - 1);
  return v[std::min(k, v.size() - 1)];
}

VolumeSceneParams sceneParams(const LiveRowOpts& o) {
  VolumeSceneParams p;
  p.display = *builtinDisplayProfile("desktop");
  p.mode = OutputMode::kSideBySideFull;
  p.eyeWidthPx = p.eyeHeightPx = o.eye;
  p.cue = Cue::kStereoMotion;
  p.motion.frames = o.frames;
  p.render.threads = o.threads;
  p.render.terminationOpacity = 1.0;  // the two-stage base runs whole rays; so does the reference
  p.technique.technique = o.technique;
  return p;
}

// RMSE and max of RGB over `r` between two camera-sized images.
std::pair<double, double> rectError(const Image& a, const Image& b, const PixelRect& r) {
  double sum = 0, worst = 0, n = 0;
  for (int y = r.y0; y < r.y1; ++y)
    for (int x = r.x0; x < r.x1; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(a.at(x, y, c) - b.at(x, y, c));
        sum += d * d;
        worst = std::max(worst, d);
        n += 1;
      }
  return {n > 0 ? std::sqrt(sum / n) : 0.0, worst};
}

// Coarse against exact footprint updates on a follower of its own (the live worker's is not
// shared): frame 0's left eye, the technique at `centre`.
Result<void> strideErrors(const Volume& v, const TransferFunction& tf, const VolumeSceneParams& p,
                          const Camera& cam, const glm::dvec3& centre, LiveRow& row) {
  const RayCaster caster(v, tf, p.render.threads);
  RenderSettings s = p.render;
  std::string note;
  std::unique_ptr<FocalProbe> probe;
  std::unique_ptr<FocusContext> fc;
  Result<std::unique_ptr<FollowedRegion>> f = nullptr;
  if (p.technique.technique == Technique::kProbe) {
    s.shading = true;
    probe = std::make_unique<FocalProbe>(v, p.technique.probe);
    f = makeProbeFollower({&caster, probe.get(), s}, 1, note);
  } else {
    fc = std::make_unique<FocusContext>(v, tf, raisedOpacity(tf), p.technique.contextThreshold);
    f = makeRegionFollower({&caster, fc.get(), s, p.technique.roi, &v}, 1, cam, 0, kRegionBudgetMiB,
                           note);
  }
  if (!f) return std::unexpected(f.error());
  auto base = (*f)->prepare(0, cam);
  if (!base) return std::unexpected(base.error());
  Image exact = *base;
  auto rect = (*f)->update(0, cam, centre, exact);
  if (!rect) return std::unexpected(rect.error());
  for (int stride : {2, 4}) {
    Image coarse = *base;
    auto r = (*f)->updateCoarse(0, cam, centre, stride, coarse);
    if (!r) return std::unexpected(r.error());
    const auto [rmse, worst] = rectError(coarse, exact, unite(*r, *rect));
    (stride == 2 ? row.stride2Rmse : row.stride4Rmse) = rmse;
    (stride == 2 ? row.stride2Max : row.stride4Max) = worst;
  }
  return {};
}

}  // namespace

Result<LiveRow> liveRow(const LiveRowOpts& o) {
  if (o.technique != Technique::kRegion && o.technique != Technique::kProbe)
    return makeError(ErrorCode::kInternal, "the live row follows a region or a probe");
  auto ph = makeHeadPhantom({o.volume, o.volume, o.volume});
  if (!ph) return std::unexpected(ph.error());
  auto tf = TransferFunction::preset("phantom");
  if (!tf) return std::unexpected(tf.error());
  VolumeSceneParams p = sceneParams(o);
  p.regionFollowsCursor = true;
  auto scene = VolumeScene::create(ph->volume, *tf, p);
  if (!scene) return std::unexpected(scene.error());
  (*scene)->followLive(LiveOptions{});
  LiveRow row;
  row.eye = o.eye;
  row.volume = o.volume;
  auto frames = (*scene)->precompute(&row.precomputeMs);
  if (!frames) return std::unexpected(frames.error());
  LiveRegion* live = (*scene)->liveRegion();
  if (!live) return makeError(ErrorCode::kInternal, "the live row's scene made no live worker");
  row.how = (*scene)->regionNote();
  row.frames = static_cast<int>(frames->size());
  const auto box = ph->volume.worldBounds();
  const auto cursorAt = [&](double tS) {
    const double a = 2.0 * tS;  // radians: a circle about every 3 s
    Cursor3D c;
    c.setWorld(box[0] + glm::dvec3(0.5 + 0.12 * std::cos(a), 0.5 + 0.12 * std::sin(a), 0.55) *
                            (box[1] - box[0]));
    return c;
  };
  std::vector<ImagePatch> patches;
  std::vector<double> presentMs;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.displayHz));
  const auto started = Clock::now();
  auto tick = started;
  int shown = 0;
  Cursor3D cursor;
  for (;; ++shown) {
    const double t = std::chrono::duration<double>(Clock::now() - started).count();
    if (t >= o.moveS) break;
    cursor = cursorAt(t);
    const int f = frameAt(p.motion, t) % row.frames;
    const auto t0 = Clock::now();
    if (auto ok = (*scene)->presentPatches((*frames)[f], cursor, patches); !ok)
      return std::unexpected(ok.error());
    presentMs.push_back(msSince(t0));
    tick += period;  // the display's refresh: the next frame waits for it (vsync)
    std::this_thread::sleep_until(tick);
  }
  const double movedS = std::chrono::duration<double>(Clock::now() - started).count();
  const LiveStats moving = live->stats();
  // The coarse updates standing for the last point when the cursor stopped.
  std::map<int, std::shared_ptr<const LiveUpdate>> coarse;
  std::uint64_t lastPose = 0;
  const int slots = row.frames * 2;
  for (int s = 0; s < slots; ++s)
    if (auto u = live->latest(s)) lastPose = std::max(lastPose, u->pose);
  for (int s = 0; s < slots; ++s)
    if (auto u = live->latest(s); u && u->pose == lastPose && u->stride > 1) coarse[s] = u;
  // At rest: the display goes on presenting the resting cursor until the worker is exact.
  const auto restStart = Clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(Clock::now() - started).count();
    const int f = frameAt(p.motion, t) % row.frames;
    if (auto ok = (*scene)->presentPatches((*frames)[f], cursor, patches); !ok)
      return std::unexpected(ok.error());
    auto exact = (*scene)->settle(1.0 / o.displayHz);
    if (!exact) return std::unexpected(exact.error());
    if (*exact) break;
    if (msSince(restStart) > 600000.0)
      return makeError(ErrorCode::kInternal, "the live worker did not finish within 600 s");
  }
  row.restSettleMs = msSince(restStart);
  const LiveStats st = live->stats();
  row.displayFps = shown / std::max(movedS, 1e-9);
  row.presentMedianMs = median(presentMs);
  row.updatesPerS = static_cast<double>(moving.presented) / std::max(movedS, 1e-9);
  row.latencyMedianMs = median(moving.latencyMs);
  row.latencyP95Ms = percentile(moving.latencyMs, 0.95);
  row.poses = st.posesAsked;
  row.dropped = st.dropped;
  row.coarse = st.coarseUpdates;
  row.exact = st.exactUpdates;
  row.coarseMedianMs = median(st.coarseMs);
  row.exactMedianMs = median(st.exactMs);
  std::vector<double> strides(st.strides.begin(), st.strides.end());
  row.medianStride = median(strides);
  double sum = 0, count = 0;
  for (const auto& [s, c] : coarse) {
    const auto e = live->latest(s);
    if (!e || e->pose != c->pose || e->rect != c->rect) continue;
    for (std::size_t i = 0; i < c->pixels.pixels.size(); ++i) {
      if (i % 4 == 3) continue;  // RGB, as compareRgb
      const double d = std::abs(c->pixels.pixels[i] - e->pixels.pixels[i]);
      sum += d * d;
      count += 1;
      row.coarseMax = std::max(row.coarseMax, d);
    }
    ++row.coarseCompared;
  }
  row.coarseRmse = count > 0 ? std::sqrt(sum / count) : 0.0;
  auto rig0 = (*scene)->rigAt((*frames)[0].spinDeg);
  if (!rig0) return std::unexpected(rig0.error());
  if (auto ok =
          strideErrors(ph->volume, *tf, p, rig0->renderCamera(Eye::kLeft), cursor.world(), row);
      !ok)
    return std::unexpected(ok.error());
  // The rest error: a few frames against the technique fixed at the cursor, in one pass.
  VolumeSceneParams fixed = sceneParams(o);
  const glm::dvec3 unit = (cursor.world() - box[0]) / (box[1] - box[0]);
  fixed.technique.roi.centre = fixed.technique.probe.centre = unit;
  auto ref = VolumeScene::create(ph->volume, *tf, fixed);
  if (!ref) return std::unexpected(ref.error());
  for (int f : {0, row.frames / 3, row.frames - 1}) {
    const SceneFrame& frame = (*frames)[f];
    Image shownImage, want;
    if (auto ok = (*scene)->present(frame, &cursor, shownImage); !ok)
      return std::unexpected(ok.error());
    auto rf = (*ref)->renderFrame(frame.spinDeg);
    if (!rf) return std::unexpected(rf.error());
    if (auto ok = (*ref)->present(*rf, &cursor, want); !ok) return std::unexpected(ok.error());
    auto e = compareRgb(shownImage, want);
    if (!e) return std::unexpected(e.error());
    row.restMax = std::max(row.restMax, e->max);
  }
  return row;
}

nlohmann::json liveRowJson(const LiveRow& r) {
  return {{"frames", r.frames},
          {"eye_px", r.eye},
          {"volume", r.volume},
          {"precompute_ms", r.precomputeMs},
          {"display_fps", r.displayFps},
          {"present_median_ms", r.presentMedianMs},
          {"updates_per_s", r.updatesPerS},
          {"latency_median_ms", r.latencyMedianMs},
          {"latency_p95_ms", r.latencyP95Ms},
          {"points", r.poses},
          {"dropped", r.dropped},
          {"coarse_updates", r.coarse},
          {"exact_updates", r.exact},
          {"coarse_median_ms", r.coarseMedianMs},
          {"exact_median_ms", r.exactMedianMs},
          {"median_stride", r.medianStride},
          {"coarse_rmse", r.coarseRmse},
          {"coarse_max_error", r.coarseMax},
          {"coarse_compared", r.coarseCompared},
          {"stride2_rmse", r.stride2Rmse},
          {"stride2_max_error", r.stride2Max},
          {"stride4_rmse", r.stride4Rmse},
          {"stride4_max_error", r.stride4Max},
          {"rest_max_error", r.restMax},
          {"rest_settle_ms", r.restSettleMs},
          {"how", r.how}};
}

std::string liveRowText(const std::string& what, const LiveRow& r) {
  return strf(
      "\nlive: %s following the cursor over %d rocking frames (stereo + motion), %d^2 per eye, "
      "phantom %d^3\n%s\nprecompute %.0f ms; display %.1f frames/s (median %.2f ms of display "
      "work each); %.1f updates/s presented, latency median %.0f ms, p95 %.0f ms; %lld points "
      "asked, %lld dropped; %lld coarse frame updates (median %.1f ms, stride %.0f), %lld exact "
      "(median %.1f ms); coarse against exact: RMSE %.2e, max %.2e over %d eye footprints (at "
      "the resting point, frame 0's left eye: every 2nd ray RMSE %.2e, max %.2e; every 4th RMSE "
      "%.2e, max %.2e); at rest exact after %.0f ms, max error %.2e against the single pass\n",
      what.c_str(), r.frames, r.eye, r.volume, r.how.c_str(), r.precomputeMs, r.displayFps,
      r.presentMedianMs, r.updatesPerS, r.latencyMedianMs, r.latencyP95Ms, r.poses, r.dropped,
      r.coarse, r.coarseMedianMs, r.medianStride, r.exact, r.exactMedianMs, r.coarseRmse,
      r.coarseMax, r.coarseCompared, r.stride2Rmse, r.stride2Max, r.stride4Rmse, r.stride4Max,
      r.restSettleMs, r.restMax);
}

}  // namespace dc::study::cli::bench
