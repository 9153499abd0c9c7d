// depthcue bench twostage: seed 000's two-stage rendering in the paper's Table 1 geometry
// (n² image of an n³ cube, face-on, 40° field of view, the front face just filling the image,
// one sample per voxel spacing, ROI centred): the supplemental samples as a percentage of a
// single pass beside the paper's cells, the base storage per partial storage factor, and the
// supplemental update's time against a full single-pass render with its error.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/bench/live_row.h"
#include "study/run/option_checks.h"
#include "viewer/volume_scene.h"
#include "volume/base/format.h"
#include "volume/focus_context.h"
#include "volume/image_compare.h"
#include "volume/phantom.h"
#include "volume/two_stage.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
namespace {

struct TwoStageOpts {
  int size = 384;
  int image = 0;  // the timed rows' image edge; 0: --size
  int frames = 3;
  int threads = 2;
  double maxStorageMiB = 2048;
  int viewerFrames = 0;    // rocking frames of the viewer row (0: no viewer row)
  int viewerVolume = 256;  // its phantom's edge in voxels
  int viewerEye = 512;     // its eye images' edge in pixels
  int viewerMoves = 60;    // cursor moves simulated
  bool live = false;       // the viewer row's live updates too (live_row.h)
  bool json = false;
};

constexpr int kFactors[] = {1, 4, 16};
constexpr double kRadii[] = {0.5, 0.25, 0.125};
// seed 000 Table 1: percentages of the single pass's samples, rows n = 1, 4, 16.
constexpr double kPaper[3][3] = {{23.7, 2.96, 0.370}, {24.2, 3.10, 0.404}, {26.4, 3.65, 0.543}};

struct Cell {
  int n;
  double r, percent, paper, deviation;
};
struct Timing {
  int n;
  double storageMiB = 0;
  bool timed = false;
  double baseMs = 0, updateMs = 0, updateSamplesPercent = 0, maxError = 0, rmse = 0;
  double footprintPercent = 0;  // pixels of the region's screen footprint (the rays cast)
};

Camera tableCamera(const Volume& v, int pixels) {
  const auto box = v.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]);
  const double dist = 0.5 * (box[1].x - box[0].x) / std::tan(glm::radians(20.0));
  const glm::dvec3 eye(c.x, c.y, box[1].z + dist);
  return Camera::lookAt(eye, c, {0, 1, 0}, 40.0, pixels, pixels, 0.25 * dist,
                        dist + 4.0 * (box[1].z - box[0].z));
}

void printText(const TwoStageOpts& o, int image, const std::vector<Cell>& cells,
               const std::vector<Timing>& times, double fullMs, std::int64_t fullSamples) {
  std::printf("Table 1 (seed 000): %d^2 image of a %d^3 cube, face-on, fov 40, 1 sample/voxel\n",
              o.size, o.size);
  std::printf("supplemental samples, %% of a single pass (paper; deviation)\n");
  std::printf("%-4s", "n");
  for (double r : kRadii) std::printf("  r0=a0=%-22g", r);
  std::printf("\n");
  for (int i = 0; i < 3; ++i) {
    std::printf("%-4d", kFactors[i]);
    for (int j = 0; j < 3; ++j) {
      const Cell& c = cells[i * 3 + j];
      std::printf("  %7.3f%% (%6.3f; %+5.1f%%)     ", c.percent, c.paper, c.deviation);
    }
    std::printf("\n");
  }
  std::printf(
      "\nfull single-pass render at %d^2 (r0=a0=0.25, no early termination): median %.1f ms, "
      "%lld samples, %d threads, median of %d\n",
      image, fullMs, static_cast<long long>(fullSamples), o.threads, o.frames);
  std::printf("update: the supplemental pass over the region's screen footprint only\n");
  std::printf("%-4s %-12s %-10s %-12s %-10s %-10s %-12s %-11s %s\n", "n", "storage MiB", "base ms",
              "update ms", "speed-up", "samples %", "footprint %", "max error", "RMSE");
  for (const Timing& t : times) {
    if (!t.timed) {
      std::printf("%-4d %-12.1f (not timed: storage above --max-storage-mib %g)\n", t.n,
                  t.storageMiB, o.maxStorageMiB);
      continue;
    }
    std::printf("%-4d %-12.1f %-10.1f %-12.2f %-10.1f %-10.3f %-12.2f %-11.2e %.2e\n", t.n,
                t.storageMiB, t.baseMs, t.updateMs, fullMs / std::max(t.updateMs, 1e-9),
                t.updateSamplesPercent, t.footprintPercent, t.maxError, t.rmse);
  }
}

struct ViewerRow {
  int frames = 0, moves = 0, updates = 0;
  double updatesPerS = 0, medianMs = 0, precomputeMs = 0, maxError = 0, baseMiB = 0;
  std::string how;
};

// The viewer's region following the cursor (seed 000 with the motion cue): a stereo pair per
// rocking frame, the cursor moved on a small circle between presented frames, each move
// presented on the next frame of the sequence (both eyes' footprints redrawn), against the
// same frame rendered in one pass with the region fixed at the cursor.
Result<ViewerRow> viewerRow(const TwoStageOpts& o) {
  using namespace dc::viewer;
  auto ph = makeHeadPhantom({o.viewerVolume, o.viewerVolume, o.viewerVolume});
  if (!ph) return std::unexpected(ph.error());
  auto tf = TransferFunction::preset("phantom");
  if (!tf) return std::unexpected(tf.error());
  VolumeSceneParams p;
  auto display = builtinDisplayProfile("desktop");
  if (!display) return std::unexpected(display.error());
  p.display = *display;
  p.mode = OutputMode::kSideBySideFull;
  p.eyeWidthPx = p.eyeHeightPx = o.viewerEye;
  p.cue = Cue::kStereoMotion;
  p.motion.frames = o.viewerFrames;
  p.render.threads = o.threads;
  p.render.terminationOpacity = 1.0;  // the two-stage base runs whole rays; so does the reference
  p.technique.technique = Technique::kRegion;
  p.regionFollowsCursor = true;
  auto scene = VolumeScene::create(ph->volume, *tf, p);
  if (!scene) return std::unexpected(scene.error());
  ViewerRow row;
  auto frames = (*scene)->precompute(&row.precomputeMs);
  if (!frames) return std::unexpected(frames.error());
  const FollowedRegion* region = (*scene)->followedRegion();
  if (!region) return makeError(ErrorCode::kInternal, "the viewer row's region does not follow");
  row.how = (*scene)->regionNote();
  row.baseMiB = static_cast<double>(region->bytes()) / (1024.0 * 1024.0);
  row.frames = static_cast<int>(frames->size());
  const auto box = ph->volume.worldBounds();
  const auto cursorAt = [&](int k) {
    const double a = 0.7 * k;
    Cursor3D c;
    c.setWorld(box[0] + glm::dvec3(0.5 + 0.12 * std::cos(a), 0.5 + 0.12 * std::sin(a), 0.55) *
                            (box[1] - box[0]));
    return c;
  };
  std::vector<ImagePatch> patches;
  std::vector<double> ms;
  const auto started = std::chrono::steady_clock::now();
  for (int k = 0; k < o.viewerMoves; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const Cursor3D c = cursorAt(k);
    if (auto ok = (*scene)->presentPatches((*frames)[k % row.frames], c, patches); !ok)
      return std::unexpected(ok.error());
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  const double totalS =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  row.moves = o.viewerMoves;
  row.updates = static_cast<int>(region->updates());
  row.updatesPerS = o.viewerMoves / std::max(totalS, 1e-9);
  row.medianMs = median(ms);
  // The error of two presented moves against the frame rendered with the region fixed there.
  for (int k : {0, o.viewerMoves - 1}) {
    const Cursor3D c = cursorAt(k);
    const SceneFrame& f = (*frames)[k % row.frames];
    Image shown;
    if (auto ok = (*scene)->present(f, &c, shown); !ok) return std::unexpected(ok.error());
    VolumeSceneParams fixed = p;
    fixed.regionFollowsCursor = false;
    fixed.technique.roi.centre = (c.world() - box[0]) / (box[1] - box[0]);
    auto ref = VolumeScene::create(ph->volume, *tf, fixed);
    if (!ref) return std::unexpected(ref.error());
    auto rf = (*ref)->renderFrame(f.spinDeg);
    if (!rf) return std::unexpected(rf.error());
    Image want;
    if (auto ok = (*ref)->present(*rf, &c, want); !ok) return std::unexpected(ok.error());
    auto e = compareRgb(shown, want);
    if (!e) return std::unexpected(e.error());
    row.maxError = std::max(row.maxError, e->max);
  }
  return row;
}

int runTwoStage(const TwoStageOpts& o) {
  if (o.size < 8 || o.size > 1024)
    return report(
        badUsage(strf("bench twostage --size %d: must lie in [8, 1024]", o.size)).error());
  if (o.frames < 1 || o.frames > 100)
    return report(
        badUsage(strf("bench twostage --frames %d: must lie in [1, 100]", o.frames)).error());
  if (!(o.maxStorageMiB >= 0.0))
    return report(badUsage("bench twostage --max-storage-mib: must be at least 0").error());
  auto ph = makeHeadPhantom({o.size, o.size, o.size});
  if (!ph) return report(ph.error());
  const Volume& v = ph->volume;
  auto context = TransferFunction::preset("phantom");
  auto focus = TransferFunction::preset("ct-bone");
  if (!context || !focus) return report(Error{ErrorCode::kInternal, "missing preset", ""});
  RenderSettings s;
  s.sampleStep = 1.0;  // one sample per voxel spacing (Table 1)
  s.threads = o.threads;
  const RayCaster caster(v, *context, o.threads);
  const FocusContext fc(v, *context, *focus, 0.0);
  const TwoStageRenderer r(caster, fc, s);
  const Camera table = tableCamera(v, o.size);
  // The timed rows may use another image size (a viewer's eye) over the same view.
  const int image = o.image > 0 ? o.image : o.size;
  const Camera cam = tableCamera(v, image);

  std::vector<Cell> cells;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      RoiParams p;
      p.r0 = p.a0 = kRadii[j];
      auto c = r.countSupplemental(table, DoubleConeRoi::forCamera(p, v, table), kFactors[i]);
      if (!c) return report(c.error());
      const double pct = 100.0 * c->samples / std::max<std::int64_t>(1, c->totalSamples);
      cells.push_back(
          {kFactors[i], kRadii[j], pct, kPaper[i][j], 100.0 * (pct / kPaper[i][j] - 1.0)});
    }
  }

  // The timed case: r0 = a0 = 0.25, moved around the centre between updates.
  RoiParams p;
  const auto roiAt = [&](int f) {
    RoiParams q = p;
    q.centre = glm::dvec3(0.5 + 0.05 * std::cos(f), 0.5 + 0.05 * std::sin(f), 0.5);
    return DoubleConeRoi::forCamera(q, v, cam);
  };
  std::vector<double> fullMs;
  std::int64_t fullSamples = 0;
  std::vector<Image> singles;
  for (int f = 0; f < o.frames; ++f) {
    RenderStats st;
    auto im = r.singlePass(cam, roiAt(f), &st);
    if (!im) return report(im.error());
    fullMs.push_back(st.milliseconds);
    fullSamples = st.samples;
    singles.push_back(std::move(*im));
  }
  auto counts = r.sampleCounts(cam);
  if (!counts) return report(counts.error());
  std::vector<Timing> times;
  for (int n : kFactors) {
    Timing t{.n = n};
    std::int64_t positions = 0;
    for (int c : *counts) positions += storedPositions(c, n);
    t.storageMiB = (2.0 * positions * sizeof(glm::vec4) +
                    counts->size() * (sizeof(std::int32_t) + sizeof(std::int64_t))) /
                   (1024.0 * 1024.0);
    if (t.storageMiB <= o.maxStorageMiB) {
      RenderStats bst;
      auto base = r.base(cam, n, 0.0f, &bst);
      if (!base) return report(base.error());
      t.baseMs = bst.milliseconds;
      std::vector<double> ms;
      const Image plain = r.baseImage(*base);
      for (int f = 0; f < o.frames; ++f) {
        SupplementalStats st;
        Image im = plain;  // a viewer keeps the base image and restores the old footprint
        auto rect = r.supplementalInto(*base, cam, roiAt(f), im, &st);
        if (!rect) return report(rect.error());
        ms.push_back(st.milliseconds);
        t.updateSamplesPercent = 100.0 * st.samples / std::max<std::int64_t>(1, st.totalSamples);
        t.footprintPercent = 100.0 * static_cast<double>(rect->area()) / (image * image);
        auto e = compareRgb(im, singles[f]);
        if (!e) return report(e.error());
        t.maxError = std::max(t.maxError, e->max);
        t.rmse = std::max(t.rmse, e->rmse);
      }
      t.updateMs = median(ms);
      t.timed = true;
    }
    times.push_back(t);
  }
  const double full = median(fullMs);
  std::optional<ViewerRow> viewer;
  if (o.viewerFrames > 0) {
    auto row = viewerRow(o);
    if (!row) return report(row.error());
    viewer = std::move(*row);
  }
  std::optional<LiveRow> live;
  if (o.live) {
    LiveRowOpts lo;
    lo.technique = Technique::kRegion;
    lo.volume = o.viewerVolume;
    lo.eye = o.viewerEye;
    lo.frames = o.viewerFrames > 0 ? o.viewerFrames : 30;
    lo.threads = o.threads;
    auto row = liveRow(lo);
    if (!row) return report(row.error());
    live = std::move(*row);
  }
  if (o.json) {
    nlohmann::json j{{"size", o.size},
                     {"image", image},
                     {"threads", o.threads},
                     {"frames", o.frames},
                     {"full_ms", full},
                     {"full_samples", fullSamples},
                     {"peak_mib", peakRssMiB()},
                     {"table1", nlohmann::json::array()},
                     {"updates", nlohmann::json::array()}};
    for (const Cell& c : cells)
      j["table1"].push_back({{"n", c.n},
                             {"r0", c.r},
                             {"a0", c.r},
                             {"percent", c.percent},
                             {"paper", c.paper},
                             {"deviation_percent", c.deviation}});
    for (const Timing& t : times) {
      nlohmann::json row{{"n", t.n}, {"storage_mib", t.storageMiB}, {"timed", t.timed}};
      if (t.timed) {
        row["base_ms"] = t.baseMs;
        row["update_ms"] = t.updateMs;
        row["speedup"] = full / std::max(t.updateMs, 1e-9);
        row["update_samples_percent"] = t.updateSamplesPercent;
        row["footprint_percent"] = t.footprintPercent;
        row["max_error"] = t.maxError;
        row["rmse"] = t.rmse;
      }
      j["updates"].push_back(row);
    }
    if (viewer)
      j["viewer"] = {{"frames", viewer->frames},
                     {"eye_px", o.viewerEye},
                     {"volume", o.viewerVolume},
                     {"moves", viewer->moves},
                     {"updates", viewer->updates},
                     {"updates_per_s", viewer->updatesPerS},
                     {"median_ms", viewer->medianMs},
                     {"precompute_ms", viewer->precomputeMs},
                     {"base_mib", viewer->baseMiB},
                     {"max_error", viewer->maxError},
                     {"how", viewer->how}};
    if (live) j["live"] = liveRowJson(*live);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    printText(o, image, cells, times, full, fullSamples);
    if (viewer) {
      std::printf(
          "\nviewer: region following the cursor over %d rocking frames (stereo + motion), "
          "%d^2 per eye, phantom %d^3\n%s\nprecompute %.0f ms; %d cursor moves, each on the "
          "next frame: %.1f updates/s presented (median %.1f ms), %d re-marched eye updates, "
          "max error %.2e against the single pass\n",
          viewer->frames, o.viewerEye, o.viewerVolume, viewer->how.c_str(), viewer->precomputeMs,
          viewer->moves, viewer->updatesPerS, viewer->medianMs, viewer->updates, viewer->maxError);
    }
    if (live) std::printf("%s", liveRowText("region", *live).c_str());
    std::printf("peak memory %.0f MiB\n", peakRssMiB());
  }
  return 0;
}

}  // namespace

void registerTwoStage(CLI::App& bench, Action& selected) {
  auto o = std::make_shared<TwoStageOpts>();
  CLI::App* sub = bench.add_subcommand(
      "twostage", "seed 000 two-stage rendering: Table 1, storage per n, update vs full render");
  sub->add_option("--size", o->size, "cube edge in voxels and image edge in pixels")
      ->check(integerIn(8, 1024))
      ->capture_default_str();
  sub->add_option("--image", o->image,
                  "image edge of the timed rows in pixels (0: --size; Table 1 stays at --size)")
      ->check(integerIn(0, 4096))
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "timed renders per case")
      ->check(integerIn(1, 100))
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "worker threads (0: all)")
      ->check(integerIn(0, 256))
      ->capture_default_str();
  sub->add_option("--max-storage-mib", o->maxStorageMiB,
                  "time only partial storage factors whose base fits in this")
      ->check(realIn(0, 1e6))
      ->capture_default_str();
  sub->add_option("--viewer-frames", o->viewerFrames,
                  "rocking frames of the viewer row (region following the cursor; 0: none)")
      ->check(integerIn(0, 1000))
      ->capture_default_str();
  sub->add_option("--viewer-volume", o->viewerVolume, "the viewer row's phantom edge in voxels")
      ->check(integerIn(8, 1024))
      ->capture_default_str();
  sub->add_option("--viewer-eye", o->viewerEye, "the viewer row's eye image edge in pixels")
      ->check(integerIn(8, 4096))
      ->capture_default_str();
  sub->add_option("--viewer-moves", o->viewerMoves, "cursor moves the viewer row simulates")
      ->check(integerIn(2, 100000))
      ->capture_default_str();
  sub->add_flag("--live", o->live,
                "the viewer's live row: the region moved by a scripted cursor at 60 Hz over "
                "--viewer-frames rocking frames (30 if 0), updated by the live worker");
  sub->add_flag("--json", o->json, "JSON instead of a table");
  sub->callback([o, &selected] { selected = [o] { return runTwoStage(*o); }; });
}

}  // namespace dc::study::cli::bench
