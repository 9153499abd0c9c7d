// depthcue bench stereo: what the stereo viewer costs on this machine, error beside time.
// Mono frame against exact and shared stereo pairs (with the shared pair's image error),
// precomputing a rocking sequence for both eyes, and presenting it with a moving cursor
// through the offscreen GL context at the display's pace.
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "study/run/volume_scene_loader.h"
#include "study/run/volume_source.h"
#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/render_context.h"
#include "viewer/packed_frames.h"
#include "viewer/stereo_compose.h"
#include "viewer/stereo_options.h"
#include "viewer/volume_scene.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
using namespace dc::viewer;
namespace {

struct StereoBenchParams {
  int eyeSize = 512;
  int frames = 60;          // per eye in the sequence
  int presentFrames = 240;  // frames presented for the frame-rate measurement
  int reps = 3;             // repetitions for the median of single renders
  VolumeSceneParams scene;  // display, mode, camera, render settings
};

// User and system CPU time of this process, seconds (all threads).
double processCpuS() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// RMSE and max difference over the RGB channels.
std::pair<double, double> rmseAndMax(const Image& a, const Image& b) {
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
  return {std::sqrt(se / (n * c)), mx};
}

std::string rmseMax(const Image& a, const Image& b) {
  const auto [rmse, mx] = rmseAndMax(a, b);
  return strf("RMSE %.4f, max %.3f", rmse, mx);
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
  medianMs = upperMedian(ms);
  return last;
}

Result<void> benchPairs(const VolumeScene& scene, const VolumeSceneParams& sp, int reps,
                        ViewerBenchResult& out, double& monoMs) {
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
  out.rows.push_back(
      {strf("stereo pair, shared (depth at 1/%d + warp)", kSharedDepthScale), sharedMs, 0,
       sharedMs / monoMs, 0,
       "right eye " + rmseMax(shared->right, exact->right) +
           strf(", %.2f%% px patched; t = %.0f mm (seed 004 eq. 21: the "
                "separation that fills the %.1f deg budget for this scene's depth)",
                100.0 * shared->patchedPixels / pixels, rig->eyeSeparationMm(), sp.budgetDeg)});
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

Result<ViewerBenchResult> runStereoBench(const Volume& volume, const TransferFunction& tf,
                                         const StereoBenchParams& p) {
  ViewerBenchResult out;
  Progress progress("bench stereo", 3, !progressQuiet());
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
  progress.step("mono frame and stereo pairs");
  // Precompute one rocking period for both eyes with the configured strategy, packed to 8 bits
  // as the frames are made (as the viewer does); the float frames at the centre and both
  // turning points are kept aside for their error against exact renders.
  const std::vector<int> checked{0, p.frames / 4, (3 * p.frames) / 4};
  std::vector<std::pair<int, SceneFrame>> floatFrames;
  PackedFrames packed;
  double preMs = 0, packMs = 0;
  const double cpu0 = processCpuS();
  auto frames = (*scene)->precompute(&preMs, [&](SceneFrame& f) {
    const int k = packed.size();
    if (std::find(checked.begin(), checked.end(), k) != checked.end())
      floatFrames.emplace_back(k, f);
    const auto packStart = Clock::now();
    packed.add(f);
    packMs += msSince(packStart);
  });
  const double preCpuS = processCpuS() - cpu0;  // less noisy than the wall time when loaded
  if (!frames) return std::unexpected(frames.error());
  const double peakMiB = peakRssMiB();
  progress.step("rocking sequence precomputed");
  // The stored frames against exact renders (both eyes, no sharing) at the centre and both
  // turning points of the period.
  VolumeSceneParams exactParams = sp;
  exactParams.strategy = PairStrategy::kExact;
  auto exactScene = VolumeScene::create(volume, tf, exactParams);
  if (!exactScene) return std::unexpected(exactScene.error());
  double worstRmse = 0, worstMax = 0, packedRmse = 0, packedMax = 0;
  std::vector<std::pair<int, SceneFrame>> exactFrames;
  for (int k : checked) {
    auto exact = (*exactScene)->renderFrame(packed.spinDeg(k));
    if (!exact) return std::unexpected(exact.error());
    exactFrames.emplace_back(k, std::move(*exact));
  }
  // The worst eye's error of the frames k against the exact ones.
  const auto worst = [&](const auto& frameOf, double& rmseOut, double& maxOut) {
    for (const auto& [k, exact] : exactFrames) {
      const SceneFrame& f = frameOf(k);
      for (const auto& [got, want] :
           {std::pair{&f.left, &exact.left}, std::pair{&f.right, &exact.right}}) {
        if (got->pixels.empty() || want->pixels.empty()) continue;
        const auto [rmse, mx] = rmseAndMax(*got, *want);
        rmseOut = std::max(rmseOut, rmse);
        maxOut = std::max(maxOut, mx);
      }
    }
  };
  // A repeated angle's frame is a copy without images: its first visit's float frame stands in.
  const auto floatFrame = [&](int k) -> const SceneFrame& {
    for (const auto& [j, f] : floatFrames)
      if (j == k && !f.left.pixels.empty()) return f;
    for (const auto& [j, f] : floatFrames)
      if (f.spinDeg == packed.spinDeg(k) && !f.left.pixels.empty()) return f;
    return floatFrames.front().second;
  };
  worst(floatFrame, worstRmse, worstMax);
  worst([&](int k) -> const SceneFrame& { return packed.frame(k); }, packedRmse, packedMax);
  out.rows.push_back(
      {strf("precompute rocking 2 x %d frames (%s)", p.frames,
            std::string(toString(sp.strategy)).c_str()),
       preMs / p.frames,
       preMs,
       preMs / p.frames / monoMs,
       0,
       strf("CPU %.1f s; vs exact frames (3 angles, both eyes): RMSE %.4f, max %.3f; "
            "8-bit: RMSE %.4f, max %.3f (quantisation <= %.4f); stored %.0f MiB as float, "
            "%.0f MiB as 8-bit (%d distinct frames, packed as made in %.0f ms); process peak "
            "%.0f MiB",
            preCpuS, worstRmse, worstMax, packedRmse, packedMax, packed.maxError(),
            packed.floatBytes() / 1048576.0, packed.bytes() / 1048576.0, packed.distinct(), packMs,
            peakMiB),
       {{"precompute_cpu_s", preCpuS},
        {"precompute_rmse", worstRmse},
        {"precompute_max", worstMax},
        {"packed_rmse", packedRmse},
        {"packed_max", packedMax},
        {"quantisation_max", packed.maxError()},
        {"stored_mib", packed.floatBytes() / 1048576.0},
        {"packed_mib", packed.bytes() / 1048576.0},
        {"distinct_frames", static_cast<double>(packed.distinct())},
        {"peak_mib", peakMiB}}});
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
  const auto cacheStart = Clock::now();
  auto cached = presenter->cacheFrames(packed.composedFrames());
  packed.releaseExpanded();
  if (!cached) return std::unexpected(cached.error());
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
    if (auto ok = (*scene)->presentPatches(packed.frame(index), cursor, patches, &rays); !ok) {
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
       upperMedian(frameMs), totalMs, 0, p.presentFrames / (totalMs / 1000.0),
       strf("cursor window %.2f ms/frame, cursor casts <= %lld rays (%.2f%% of a pair): "
            "no volume re-render; frames to GL once %.0f ms",
            upperMedian(cursorMs), static_cast<long long>(maxRays), 100.0 * maxRays / fullRays,
            cacheMs)});
  progress.step("sequence presented");
  out.peakRssMb = peakRssMiB();
  return out;
}

struct BenchOpts {
  std::string source = "phantom:head:128";
  std::string tf;
  StereoOptions stereo;
  SourceGeometry sourceGeometry;  // --spacing, --orientation
  std::string view = "auto";      // --view
  StereoBenchParams bench;
  bool json = false;
};

int runBench(BenchOpts& o) {
  o.stereo.size = o.bench.eyeSize;
  auto loaded = loadVolumeScene(o.source, o.tf, o.stereo, o.sourceGeometry, o.view);
  if (!loaded) return report(loaded.error());
  o.bench.scene = loaded->scene->params();
  o.bench.scene.strategy = parsePairStrategy(o.stereo.strategy).value_or(PairStrategy::kShared);
  const std::string name =
      !o.tf.empty() ? o.tf : (o.source.rfind("phantom:", 0) == 0 ? "phantom" : "ct-bone");
  auto tf = resolveTransferFunction(name);
  if (!tf) return report(tf.error());
  auto r = runStereoBench(*loaded->volume, *tf, o.bench);
  if (!r) return report(r.error());
  std::printf("%s\n", o.json ? formatJson(*r).c_str() : formatTable(*r).c_str());
  return 0;
}

}  // namespace

void registerStereo(CLI::App& bench, Action& selected) {
  auto b = std::make_shared<BenchOpts>();
  b->stereo.strategy = "shared";
  CLI::App* sub = bench.add_subcommand(
      "stereo",
      "rocking stereo presented with a moving cursor, precompute time, stereo pair vs mono");
  sub->add_option("--source", b->source, "volume or phantom")->capture_default_str();
  sub->add_option("--tf", b->tf, "transfer function preset or JSON file");
  addGeometryOptions(sub, b->sourceGeometry);
  addViewOption(sub, b->view);
  sub->add_option("--size", b->bench.eyeSize, "pixels per eye side")
      ->check(integerIn(8, 8192))
      ->capture_default_str();
  sub->add_option("--frames", b->bench.frames, "frames per eye in the rocking sequence")
      ->check(integerIn(2, 720))
      ->capture_default_str();
  sub->add_option("--present-frames", b->bench.presentFrames, "frames presented for the rate")
      ->check(integerIn(1, 100000))
      ->capture_default_str();
  sub->add_option("--reps", b->bench.reps, "repetitions per single render")
      ->check(integerIn(1, 100))
      ->capture_default_str();
  sub->add_option("--mode", b->stereo.mode, "output mode (default: the display's)");
  sub->add_option("--display", b->stereo.display, "display profile")->capture_default_str();
  sub->add_option("--camera", b->stereo.camera, "stereo camera")->capture_default_str();
  sub->add_option("--strategy", b->stereo.strategy, "sequence pairs: exact or shared")
      ->capture_default_str();
  sub->add_flag("--json", b->json, "JSON instead of a table");
  sub->callback([b, &selected] { selected = [b] { return runBench(*b); }; });
}

}  // namespace dc::study::cli::bench
