#include "viewer/stereo_bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <nlohmann/json.hpp>

#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/render_context.h"
#include "viewer/stereo_compose.h"
#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
using namespace dc::xray;
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::string rmseMax(const Image& a, const Image& b) {
  double se = 0, mx = 0;
  const int c = std::min(3, a.channels);
  const std::size_t n = static_cast<std::size_t>(a.width) * a.height;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < c; ++k) {
      const double d = a.pixels[i * a.channels + k] - b.pixels[i * b.channels + k];
      se += d * d;
      mx = std::max(mx, std::abs(d));
    }
  }
  return strf("RMSE %.4f, max %.3f", std::sqrt(se / (n * c)), mx);
}

double peakRssMb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Times `f` reps times; returns the median in ms and keeps the last result.
template <class F>
auto timed(int reps, F&& f, double& medianMs) -> decltype(f()) {
  std::vector<double> ms;
  decltype(f()) last = f();  // warm-up (tables, page faults), not counted
  for (int i = 0; i < reps; ++i) {
    const auto t = Clock::now();
    last = f();
    ms.push_back(msSince(t));
    if (!last) break;
  }
  medianMs = median(ms);
  return last;
}

Result<void> benchPairs(const VolumeScene& scene, const VolumeSceneParams& sp, int reps,
                        StereoBenchResult& out, double& monoMs) {
  auto rig = scene.rigAt(0);
  if (!rig) return std::unexpected(rig.error());
  out.parallax = rig->parallaxReport().summary();
  const EyeRenderer& r = scene.renderer();
  auto mono = timed(
      reps, [&] { return renderEye(r, *rig, Eye::kCentre); }, monoMs);
  if (!mono) return std::unexpected(mono.error());
  out.rows.push_back({"mono frame (centre eye)", monoMs, 0, 1.0, 0, "reference"});
  double exactMs = 0, sharedMs = 0;
  auto exact = timed(
      reps, [&] { return renderStereoPair(r, *rig, PairStrategy::kExact); }, exactMs);
  if (!exact) return std::unexpected(exact.error());
  out.rows.push_back({"stereo pair, exact (two renders)", exactMs, 0, exactMs / monoMs, 0,
                      "exact (reference for the shared pair)"});
  auto shared = timed(
      reps, [&] { return renderStereoPair(r, *rig, PairStrategy::kShared); }, sharedMs);
  if (!shared) return std::unexpected(shared.error());
  const double pixels = exact->right.width * exact->right.height;
  out.rows.push_back({strf("stereo pair, shared (depth at 1/%d + warp)", kSharedDepthScale),
                      sharedMs, 0, sharedMs / monoMs, 0,
                      "right eye " + rmseMax(shared->right, exact->right) +
                          strf(", %.2f%% px patched; t = %.0f mm",
                               100.0 * shared->patchedPixels / pixels, rig->eyeSeparationMm())});
  // The warp's error grows with the eye separation: the same at the viewer's own eyes.
  StereoRigParams ipd = rig->params();
  ipd.eyeSeparationMm = sp.display.interpupillaryMm;
  auto ipdRig = StereoRig::create(ipd);
  if (!ipdRig) return std::unexpected(ipdRig.error());
  auto ipdExact = renderStereoPair(r, *ipdRig, PairStrategy::kExact);
  if (!ipdExact) return std::unexpected(ipdExact.error());
  auto ipdShared = renderStereoPair(r, *ipdRig, PairStrategy::kShared);
  if (!ipdShared) return std::unexpected(ipdShared.error());
  out.rows.push_back({"stereo pair, shared, t = interpupillary", ipdShared->milliseconds, 0,
                      ipdShared->milliseconds / monoMs, 0,
                      "right eye " + rmseMax(ipdShared->right, ipdExact->right) +
                          strf("; t = %.0f mm", sp.display.interpupillaryMm)});
  (void)sp;
  return {};
}

}  // namespace

Result<StereoBenchResult> runStereoBench(const Volume& volume, const TransferFunction& tf,
                                         const StereoBenchParams& p) {
  StereoBenchResult out;
  VolumeSceneParams sp = p.scene;
  sp.eyeWidthPx = sp.eyeHeightPx = p.eyeSize;
  sp.cue = Cue::kStereoMotion;
  sp.motion.frames = p.frames;
  sp.motion.kind = MotionKind::kRocking;
  auto scene = VolumeScene::create(volume, tf, sp);
  if (!scene) return std::unexpected(scene.error());
  double monoMs = 0;
  if (auto ok = benchPairs(**scene, sp, p.reps, out, monoMs); !ok)
    return std::unexpected(ok.error());
  // Precompute one rocking period for both eyes with the configured strategy.
  double preMs = 0;
  auto frames = (*scene)->precompute(&preMs);
  if (!frames) return std::unexpected(frames.error());
  out.rows.push_back({strf("precompute rocking 2 x %d frames (%s)", p.frames,
                           std::string(toString(sp.strategy)).c_str()),
                      preMs / p.frames, preMs, preMs / p.frames / monoMs, 0,
                      sp.strategy == PairStrategy::kShared ? "as the shared pair" : "exact"});
  // Present the sequence through GL with the cursor moving every frame.
  const glm::ivec2 size = composedSize((*scene)->effectiveMode(), p.eyeSize, p.eyeSize);
  auto ctx = makeOffscreenContext(size.x, size.y);
  if (!ctx) return std::unexpected(ctx.error());
  out.machine = (*ctx)->description();
  auto presenter = GlPresenter::create();
  if (!presenter) return std::unexpected(presenter.error());
  const auto bounds = volume.worldBounds();
  const glm::dvec3 centre = (bounds[0] + bounds[1]) * 0.5, half = (bounds[1] - bounds[0]) * 0.5;
  Cursor3D cursor(centre);
  std::vector<const Image*> composedFrames;
  for (const auto& f : *frames) composedFrames.push_back(&f.composed);
  const auto cacheStart = Clock::now();
  if (auto ok = presenter->cacheFrames(composedFrames); !ok) return std::unexpected(ok.error());
  const double cacheMs = msSince(cacheStart);
  std::vector<ImagePatch> patches;
  std::vector<double> frameMs, cursorMs;
  std::int64_t rays = 0, maxRays = 0;
  const auto start = Clock::now();
  for (int i = 0; i < p.presentFrames; ++i) {
    const auto t = Clock::now();
    const double s = i / 60.0;  // the frame the display would show at 60 Hz
    cursor.setWorld(centre +
                    half * 0.4 * glm::dvec3(std::cos(s * 3), std::sin(s * 2), std::sin(s)));
    const int index = frameAt(sp.motion, s);
    if (auto ok = (*scene)->presentPatches((*frames)[index], cursor, patches, &rays); !ok) {
      return std::unexpected(ok.error());
    }
    cursorMs.push_back(msSince(t));
    maxRays = std::max(maxRays, rays);
    if (auto ok = presenter->drawCached(index, patches, size.x, size.y); !ok) {
      return std::unexpected(ok.error());
    }
    if (auto ok = (*ctx)->present(); !ok) return std::unexpected(ok.error());
    frameMs.push_back(msSince(t));
  }
  const double totalMs = msSince(start);
  const double fullRays = 2.0 * p.eyeSize * p.eyeSize;
  out.rows.push_back(
      {strf("present rocking stereo + moving cursor (%s)",
            std::string(toString((*scene)->effectiveMode())).c_str()),
       median(frameMs), totalMs, 0, p.presentFrames / (totalMs / 1000.0),
       strf("cursor window %.2f ms/frame, cursor casts <= %lld rays (%.2f%% of a pair): "
            "no volume re-render; frames to GL once %.0f ms",
            median(cursorMs), static_cast<long long>(maxRays), 100.0 * maxRays / fullRays,
            cacheMs)});
  out.peakRssMb = peakRssMb();
  return out;
}

std::string formatTable(const StereoBenchResult& r) {
  std::string s = "bench " + r.name + " -- " + r.machine + "\n" + r.parallax + "\n";
  s += strf("%-52s %11s %11s %7s %8s  %s\n", "case", "median ms", "total ms", r.ratioLabel.c_str(),
            "fps", "error / check");
  for (const auto& row : r.rows) {
    s += strf("%-52s %11.2f %11s %7s %8s  %s\n", row.what.c_str(), row.medianMs,
              row.totalMs > 0 ? strf("%.1f", row.totalMs).c_str() : "-",
              row.ratio > 0 ? strf("%.2f", row.ratio).c_str() : "-",
              row.fps > 0 ? strf("%.1f", row.fps).c_str() : "-", row.error.c_str());
  }
  s += strf("peak memory %.0f MB\n", r.peakRssMb);
  return s;
}

std::string formatJson(const StereoBenchResult& r) {
  nlohmann::json j;
  j["bench"] = r.name;
  j["machine"] = r.machine;
  j["parallax"] = r.parallax;
  j["peak_rss_mb"] = r.peakRssMb;
  for (const auto& row : r.rows) {
    j["rows"].push_back({{"case", row.what},
                         {"median_ms", row.medianMs},
                         {"total_ms", row.totalMs},
                         {"ratio_to_mono", row.ratio},
                         {"fps", row.fps},
                         {"error", row.error}});
  }
  return j.dump(2);
}

}  // namespace dc::viewer
