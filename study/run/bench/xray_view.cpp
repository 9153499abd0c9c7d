// depthcue bench xray-view: the X-ray scene's cost, error beside time. One radiograph against
// a reference at a quarter of the step, the stereo pair and the rocking sequence synthesised,
// the frames composed for the output mode, and presenting with a moving cursor (patched frames
// checked against a full redraw, the cursor's drawn centre against its LODOX projection).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "study/run/volume_source.h"
#include "viewer/gl/gl_presenter.h"
#include "viewer/gl/render_context.h"
#include "viewer/loop_scene.h"
#include "viewer/stereo_compose.h"
#include "viewer/xray_scene.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/volume_io.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
using namespace dc::xray;
using namespace dc::viewer;
namespace {

struct XrayViewBenchParams {
  int widthPx = 512;        // detector columns of the geometry fitted to the volume
  int frames = 24;          // rocking sequence
  int presentFrames = 240;  // frames presented for the rate
  int reps = 3;
  XraySceneParams scene;
};

// RMSE and max over the first channel of two one-channel images.
struct ImageError {
  double rmse = 0, maxAbs = 0;
};
ImageError imageError(const Image& a, const Image& ref) {
  double se = 0, mx = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = a.pixels[i] - ref.pixels[i];
    se += d * d;
    mx = std::max(mx, std::abs(d));
  }
  return {std::sqrt(se / a.pixels.size()), mx};
}

Result<ViewerBenchResult> runXrayViewBench(const Volume& volume, const XrayViewBenchParams& p) {
  if (p.reps < 1 || p.presentFrames < 1 || p.frames < 2)
    return badUsage("bench xray-view needs reps ≥ 1, present frames ≥ 1 and frames ≥ 2");
  ViewerBenchResult out;
  out.name = "xray-view";
  out.ratioLabel = "x 1 DRR";
  Progress progress("bench xray-view", 5, !progressQuiet());
  auto g = fitGeometryToVolume(volume, ScannerGeometry::statscan(), p.widthPx);
  if (!g) return std::unexpected(g.error());
  out.parallax =
      strf("LODOX geometry fitted to the volume: %d × %d px, %.3f mm pitch; pair %g° / %g°",
           g->widthPx, g->heightPx, g->pixelPitchXMm, p.scene.thetaLeftDeg, p.scene.thetaRightDeg);

  // One radiograph against a reference at a quarter of the step.
  auto drr = DrrRenderer::create(volume, *g, p.scene.drr);
  if (!drr) return std::unexpected(drr.error());
  DrrOptions fine = p.scene.drr;
  fine.stepVoxels *= 0.25;
  auto ref = DrrRenderer::create(volume, *g, fine);
  if (!ref) return std::unexpected(ref.error());
  const Image refImage =
      radiographFromLineIntegral(ref->render(p.scene.thetaLeftDeg), p.scene.radiograph);
  std::vector<double> ms;
  Image one;
  for (int i = 0; i <= p.reps; ++i) {
    const auto t = Clock::now();
    one = radiographFromLineIntegral(drr->render(p.scene.thetaLeftDeg), p.scene.radiograph);
    if (i > 0) ms.push_back(msSince(t));  // the first is a warm-up
  }
  const double drrMs = upperMedian(ms);
  const ImageError e = imageError(one, refImage);
  out.rows.push_back({strf("radiograph, step %.2g voxels", p.scene.drr.stepVoxels),
                      drrMs,
                      0,
                      1.0,
                      0,
                      strf("RMSE %.2e, max %.2e vs step/4", e.rmse, e.maxAbs),
                      {{"rmse_vs_quarter_step", e.rmse}, {"max_vs_quarter_step", e.maxAbs}}});
  progress.step(out.rows.back().what);

  // The scenes a trial builds: the pair, and the rocking sequence of the motion cues.
  XraySceneParams sp = p.scene;
  sp.cue = Cue::kStereo;
  auto t0 = Clock::now();
  auto pair = XrayScene::fromVolume(volume, *g, sp);
  if (!pair) return std::unexpected(pair.error());
  double total = msSince(t0);
  const auto pairRenders = (*pair)->drrRenders();
  out.rows.push_back({"stereo pair scene (2 radiographs)",
                      total / 2,
                      total,
                      total / drrMs,
                      0,
                      strf("%lld radiographs", static_cast<long long>(pairRenders)),
                      {{"radiographs", static_cast<double>(pairRenders)}}});
  progress.step(out.rows.back().what);
  sp.cue = Cue::kStereoMotion;
  sp.rockFrames = p.frames;
  t0 = Clock::now();
  auto seq = XrayScene::fromVolume(volume, *g, sp);
  if (!seq) return std::unexpected(seq.error());
  total = msSince(t0);
  const auto renders = (*seq)->drrRenders();
  out.rows.push_back({strf("rocking sequence, %d frames x 2 eyes", p.frames),
                      total / static_cast<double>(renders),
                      total,
                      total / drrMs,
                      0,
                      strf("%lld radiographs", static_cast<long long>(renders)),
                      {{"radiographs", static_cast<double>(renders)}}});
  progress.step(out.rows.back().what);
  t0 = Clock::now();
  auto composed = (*seq)->composedFrames();
  if (!composed) return std::unexpected(composed.error());
  total = msSince(t0);
  out.rows.push_back({"compose the sequence, " + std::string(toString((*seq)->effectiveMode())),
                      total / static_cast<double>(composed->size()), total, 0, 0,
                      "once per trial (and per mode change)"});
  progress.step(out.rows.back().what);

  // Presenting: the cursor moves every frame; only its patches are uploaded.
  const XrayScene& scene = **seq;
  const glm::ivec2 size = composedSize(scene.effectiveMode(), scene.eyeWidth(), scene.eyeHeight());
  auto ctx = makeOffscreenContext(size.x, size.y);
  if (!ctx) return std::unexpected(ctx.error());
  out.machine = (*ctx)->description();
  auto presenter = GlPresenter::create();
  if (!presenter) return std::unexpected(presenter.error());
  std::vector<const Image*> ptrs;
  for (const Image& f : *composed) ptrs.push_back(&f);
  if (auto ok = presenter->cacheFrames(ptrs); !ok) return std::unexpected(ok.error());
  const auto [lo, hi] = volume.worldBounds();
  const glm::dvec3 centre = 0.5 * (lo + hi), half = 0.3 * (hi - lo);
  std::vector<ImagePatch> patches;
  double worstPatch = 0, worstCentre = 0;
  int patchChecks = 0, centreChecks = 0;  // frames compared (the centre: where the sprite shows)
  Image full, left, right;
  t0 = Clock::now();
  for (int i = 0; i < p.presentFrames; ++i) {
    const double a = 2.0 * M_PI * i / p.presentFrames;
    Cursor3D cursor(
        centre + glm::dvec3(half.x * std::cos(a), half.y * std::sin(a), half.z * std::sin(2 * a)));
    const int f = i % scene.frameCount();
    if (auto ok = scene.presentPatches(f, cursor, patches); !ok) return std::unexpected(ok.error());
    if (auto ok = presenter->drawCached(f, patches, size.x, size.y); !ok)
      return std::unexpected(ok.error());
    if (auto ok = (*ctx)->present(); !ok) return std::unexpected(ok.error());
    if (i % 60 == 0) {  // checks, outside the rate's meaning but inside its time
      Image patched = (*composed)[f];
      applyPatches(patches, patched);
      ++patchChecks;
      if (auto ok = scene.present(f, &cursor, full); !ok) return std::unexpected(ok.error());
      for (std::size_t k = 0; k < full.pixels.size(); ++k)
        worstPatch =
            std::max(worstPatch, static_cast<double>(std::abs(full.pixels[k] - patched.pixels[k])));
      if (auto ok = scene.presentEyes(f, &cursor, left, right); !ok)
        return std::unexpected(ok.error());
      auto pr = scene.project(f, cursor.world());
      auto drawn = spriteCentre(left, scene.frame(f).left);
      if (pr && drawn) {
        worstCentre = std::max(worstCentre, glm::length(*drawn - pr->views[0].pixel));
        ++centreChecks;
      }
    }
  }
  total = msSince(t0);
  out.rows.push_back(
      {strf("present %d frames, moving cursor", p.presentFrames),
       total / p.presentFrames,
       total,
       0,
       1000.0 * p.presentFrames / total,
       strf("patched = full redraw (max %.1e); cursor drawn %.3f px from its projection",
            worstPatch, worstCentre),
       {{"patched_frames_checked", static_cast<double>(patchChecks)},
        {"patched_max_vs_full_redraw", worstPatch},
        {"cursor_frames_checked", static_cast<double>(centreChecks)},
        {"cursor_px_from_projection", worstCentre}}});
  progress.step(out.rows.back().what);
  out.peakRssMb = peakRssMiB();
  return out;
}

struct XrayBenchOpts {
  std::string source = "phantom:head:128";
  SourceGeometry sourceGeometry;  // --spacing, --orientation
  XrayViewBenchParams bench;
  bool json = false;
};

int runXrayBench(XrayBenchOpts& o) {
  auto vol = openSource(o.source, o.sourceGeometry);
  if (!vol) return report(vol.error());
  auto r = runXrayViewBench(*vol, o.bench);
  if (!r) return report(r.error());
  std::printf("%s\n", o.json ? formatJson(*r).c_str() : formatTable(*r).c_str());
  return 0;
}

}  // namespace

void registerXrayView(CLI::App& bench, Action& selected) {
  auto x = std::make_shared<XrayBenchOpts>();
  x->bench.scene.mode = OutputMode::kAnaglyphDubois;
  x->bench.scene.thetaRightDeg = 4;
  x->bench.scene.rockAmplitudeDeg = 10;
  x->bench.scene.drr.stepVoxels = 1.0;
  CLI::App* xb = bench.add_subcommand(
      "xray-view", "the X-ray scene: radiograph error and time, pair and sequence, presenting");
  xb->add_option("--source", x->source, "volume or phantom")->capture_default_str();
  addGeometryOptions(xb, x->sourceGeometry);
  xb->add_option("--width-px", x->bench.widthPx, "detector columns")
      ->check(CLI::Range(8, 4096))
      ->capture_default_str();
  xb->add_option("--frames", x->bench.frames, "rocking sequence frames")
      ->check(CLI::Range(2, 720))
      ->capture_default_str();
  xb->add_option("--present-frames", x->bench.presentFrames, "frames presented for the rate")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  xb->add_option("--reps", x->bench.reps, "repetitions of the single radiograph")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  xb->add_option("--step", x->bench.scene.drr.stepVoxels, "DRR step in voxels")
      ->check(realIn(0.05, 8.0))
      ->capture_default_str();
  xb->add_flag("--json", x->json, "JSON instead of a table");
  xb->callback([x, &selected] { selected = [x] { return runXrayBench(*x); }; });
}

}  // namespace dc::study::cli::bench
