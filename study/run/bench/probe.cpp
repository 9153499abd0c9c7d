// depthcue bench probe: seed 001's focal probe against plain shaded DVR at the same step, on
// the head phantom, CThead and LIDC2 (anterior views): the median time of each and their
// ratio, and each render's error against its own reference at 1/8 voxel per step, beside the
// probe's screen footprint. --out writes the renders for looking at. Both take the packet march
// where the CPU has AVX2 (the probe evaluated in its lanes); more columns give both on the
// scalar march (the probe through its hooks), how far the lanes' probe is from the scalar one,
// and the probe as the viewer draws it, the plain frame with only the probe's screen footprint
// re-rendered (viewer/window_render.h; the same image).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/bench/live_row.h"
#include "study/run/option_checks.h"
#include "study/run/render_view.h"
#include "viewer/window_render.h"
#include "volume/base/format.h"
#include "volume/focal_probe.h"
#include "volume/image.h"
#include "volume/image_compare.h"
#include "volume/raycaster.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
namespace {

struct ProbeOpts {
  int size = 512;  // image edge, pixels
  int frames = 3;
  int threads = 2;
  int phantom = 128;  // phantom edge, voxels (0: none)
  std::string data = "../shared/data/volumes";
  std::string out;  // folder for the renders; empty: none
  double step = 0.5;
  bool json = false;
  bool live = false;  // the viewer's live row (live_row.h) on the phantom
  int liveFrames = 30;
};

struct Case {
  std::string name, source;
  SourceGeometry geometry;
  ProbeParams probe;
};

struct ProbeRow {
  std::string name;
  double plainMs = 0, probeMs = 0, buildMs = 0;
  double plainScalarMs = 0, probeScalarMs = 0;  // both on the scalar march
  double lanesMaxDiff = 0;                      // the packet's probe against the scalar one
  std::string march = "scalar";                 // the march of the probe's render
  double windowMs = 0;                          // plain frame + the probe's footprint re-rendered
  double windowMaxDiff = 0;                     // that image against the probe's whole render
  double plainRmse = 0, probeRmse = 0, probeMax = 0;
  double footprintPercent = 0;
  std::int64_t plainSamples = 0, probeSamples = 0;
};

std::vector<Case> cases(const ProbeOpts& o, std::vector<std::string>& notes) {
  std::vector<Case> out;
  if (o.phantom > 0) out.push_back({"phantom", strf("phantom:head:%d", o.phantom), {}, {}});
  const std::filesystem::path dir(o.data);
  // CThead's slices lack spacing and orientation, LIDC2's orientation (data README).
  Case ct{"CThead", (dir / "CThead").string(), {{1, 1, 2}, "LPI"}, {}};
  ct.probe.centre = {0.5, 0.55, 0.55};
  ct.probe.size = glm::dvec3(0.22);
  Case chest{"LIDC2", (dir / "LIDC2.vti").string(), {{}, "LAS"}, {}};
  chest.probe.centre = {0.5, 0.45, 0.5};
  chest.probe.size = glm::dvec3(0.2);
  for (const Case& c : {ct, chest}) {
    if (std::filesystem::exists(c.source)) {
      out.push_back(c);
    } else {
      notes.push_back(c.source + ": not found; skipped");
    }
  }
  return out;
}

Result<ProbeRow> runCase(const ProbeOpts& o, const Case& c) {
  auto vol = openSource(c.source, c.geometry);
  if (!vol) return std::unexpected(vol.error());
  RenderOptions ro;
  ro.source = c.source;
  ro.sourceGeometry = c.geometry;
  ro.view = c.name == "phantom" ? "auto" : "anterior";
  ro.width = ro.height = o.size;
  ro.shading = true;
  ro.step = o.step;
  ro.threads = o.threads;
  auto view = buildRenderView(ro, *vol);
  if (!view) return std::unexpected(view.error());
  const RayCaster caster(*vol, view->tf, o.threads);
  ProbeRow row{.name = c.name};
  const auto t0 = Clock::now();
  const FocalProbe probe(*vol, c.probe);
  row.buildMs = msSince(t0);
  const Camera& cam = view->camera;
  RenderSettings s = view->settings;
  RayCaster scalar(*vol, view->tf, o.threads);
  scalar.setIsa(RayIsa::kScalar);
  const glm::ivec4 fp = probe.screenFootprint(cam);
  const PixelRect rect{fp.x, fp.y, fp.z, fp.w};
  std::vector<double> plainMs, probeMs, scalarMs, probeScalarMs, windowMs;
  Image plain, withProbe, windowed, probeScalar;
  for (int f = 0; f < o.frames; ++f) {  // interleaved, so load changes hit all alike
    RenderStats a, b, c, d;
    auto p = caster.render(cam, s, {}, &a);
    if (!p) return std::unexpected(p.error());
    auto q = caster.render(cam, s, probe.hooks(cam, s), &b);
    if (!q) return std::unexpected(q.error());
    auto ps = scalar.render(cam, s, {}, &c);
    if (!ps) return std::unexpected(ps.error());
    auto qs = scalar.render(cam, s, probe.hooks(cam, s), &d);
    if (!qs) return std::unexpected(qs.error());
    probeScalarMs.push_back(d.milliseconds);
    probeScalar = std::move(*qs);
    row.march = b.packetRays > 0 ? "avx2" : "scalar";
    const auto w0 = Clock::now();
    auto w = caster.render(cam, s);
    if (!w) return std::unexpected(w.error());
    if (!rect.empty()) {
      auto rays = viewer::renderWindow(caster, cam, rect, 1, s, probe.hooks(cam, s), *w);
      if (!rays) return std::unexpected(rays.error());
    }
    windowMs.push_back(msSince(w0));
    scalarMs.push_back(c.milliseconds);
    windowed = std::move(*w);
    plainMs.push_back(a.milliseconds);
    probeMs.push_back(b.milliseconds);
    row.plainSamples = a.samples;
    row.probeSamples = b.samples;
    plain = std::move(*p);
    withProbe = std::move(*q);
  }
  row.plainMs = median(plainMs);
  row.probeMs = median(probeMs);
  row.plainScalarMs = median(scalarMs);
  row.probeScalarMs = median(probeScalarMs);
  for (std::size_t i = 0; i < probeScalar.pixels.size() && i < withProbe.pixels.size(); ++i)
    row.lanesMaxDiff =
        std::max(row.lanesMaxDiff,
                 static_cast<double>(std::abs(probeScalar.pixels[i] - withProbe.pixels[i])));
  row.windowMs = median(windowMs);
  for (std::size_t i = 0; i < windowed.pixels.size() && i < withProbe.pixels.size(); ++i)
    row.windowMaxDiff = std::max(
        row.windowMaxDiff, static_cast<double>(std::abs(windowed.pixels[i] - withProbe.pixels[i])));
  RenderSettings ref = s;
  ref.sampleStep = 0.125;  // the 1/8-voxel reference of each
  auto plainRef = caster.render(cam, ref);
  if (!plainRef) return std::unexpected(plainRef.error());
  auto probeRef = caster.render(cam, ref, probe.hooks(cam, ref));
  if (!probeRef) return std::unexpected(probeRef.error());
  auto e1 = compareRgb(plain, *plainRef);
  auto e2 = compareRgb(withProbe, *probeRef);
  if (!e1 || !e2) return std::unexpected(!e1 ? e1.error() : e2.error());
  row.plainRmse = e1->rmse;
  row.probeRmse = e2->rmse;
  row.probeMax = e2->max;
  row.footprintPercent =
      100.0 * (fp.z - fp.x) * (fp.w - fp.y) / std::max(1.0, 1.0 * cam.width * cam.height);
  if (!o.out.empty()) {
    for (const auto& [im, what] : {std::pair{&plain, "plain"}, std::pair{&withProbe, "probe"}}) {
      const std::string path =
          (std::filesystem::path(o.out) / (c.name + "_" + what + ".png")).string();
      if (auto w = writeImage(path, *im); !w) return std::unexpected(w.error());
    }
  }
  return row;
}

int runProbe(const ProbeOpts& o) {
  if (o.size < 8 || o.size > 4096)
    return report(badUsage(strf("bench probe --size %d: must lie in [8, 4096]", o.size)).error());
  if (!o.out.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) return report(badInput(o.out, "cannot create the folder: " + ec.message()).error());
  }
  std::vector<std::string> notes;
  std::vector<ProbeRow> rows;
  for (const Case& c : cases(o, notes)) {
    auto r = runCase(o, c);
    if (!r) return report(r.error());
    rows.push_back(*r);
  }
  std::optional<LiveRow> live;
  if (o.live) {
    LiveRowOpts lo;
    lo.technique = Technique::kProbe;
    lo.volume = o.phantom > 0 ? o.phantom : 128;
    lo.eye = o.size;
    lo.frames = o.liveFrames;
    lo.threads = o.threads;
    auto row = liveRow(lo);
    if (!row) return report(row.error());
    live = std::move(*row);
  }
  if (o.json) {
    nlohmann::json j{{"size", o.size},
                     {"step", o.step},
                     {"threads", o.threads},
                     {"frames", o.frames},
                     {"peak_mib", peakRssMiB()},
                     {"notes", notes},
                     {"rows", nlohmann::json::array()}};
    for (const ProbeRow& r : rows)
      j["rows"].push_back({{"case", r.name},
                           {"plain_ms", r.plainMs},
                           {"probe_ms", r.probeMs},
                           {"ratio", r.probeMs / std::max(r.plainMs, 1e-9)},
                           {"probe_build_ms", r.buildMs},
                           {"plain_rmse", r.plainRmse},
                           {"probe_rmse", r.probeRmse},
                           {"probe_max_error", r.probeMax},
                           {"plain_samples", r.plainSamples},
                           {"probe_samples", r.probeSamples},
                           {"footprint_percent", r.footprintPercent},
                           {"probe_march", r.march},
                           {"plain_scalar_ms", r.plainScalarMs},
                           {"probe_scalar_ms", r.probeScalarMs},
                           {"ratio_scalar", r.probeScalarMs / std::max(r.plainScalarMs, 1e-9)},
                           {"probe_lanes_vs_scalar_max_diff", r.lanesMaxDiff},
                           {"probe_window_ms", r.windowMs},
                           {"ratio_window", r.windowMs / std::max(r.plainMs, 1e-9)},
                           {"window_max_diff", r.windowMaxDiff}});
    if (live) j["live"] = liveRowJson(*live);
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf(
      "bench probe (seed 001): %d^2, shaded DVR, step %g voxel, %d threads, median of %d; "
      "error: RMSE against the same render at 1/8 voxel\n",
      o.size, o.step, o.threads, o.frames);
  std::printf("%-9s %10s %10s %7s %11s %11s %11s %10s %9s\n", "case", "plain ms", "probe ms",
              "ratio", "plain RMSE", "probe RMSE", "probe max", "footprint", "build ms");
  for (const ProbeRow& r : rows)
    std::printf("%-9s %10.1f %10.1f %7.2f %11.2e %11.2e %11.2e %9.1f%% %9.1f\n", r.name.c_str(),
                r.plainMs, r.probeMs, r.probeMs / std::max(r.plainMs, 1e-9), r.plainRmse,
                r.probeRmse, r.probeMax, r.footprintPercent, r.buildMs);
  std::printf(
      "\nthe probe's march (avx2: in the packet's lanes); both on the scalar march (the probe "
      "through its hooks), the lanes' probe against that; plain + the footprint re-rendered:\n"
      "%-9s %6s %9s %9s %7s %12s %16s %13s %16s\n",
      "case", "march", "plain sc", "probe sc", "ratio", "lanes diff", "plain+window ms",
      "window ratio", "window max diff");
  for (const ProbeRow& r : rows)
    std::printf("%-9s %6s %9.1f %9.1f %7.2f %12.2e %16.1f %13.2f %16.2e\n", r.name.c_str(),
                r.march.c_str(), r.plainScalarMs, r.probeScalarMs,
                r.probeScalarMs / std::max(r.plainScalarMs, 1e-9), r.lanesMaxDiff, r.windowMs,
                r.windowMs / std::max(r.plainMs, 1e-9), r.windowMaxDiff);
  for (const std::string& n : notes) std::printf("note: %s\n", n.c_str());
  if (live) std::printf("%s", liveRowText("probe", *live).c_str());
  std::printf("peak memory %.0f MiB\n", peakRssMiB());
  return 0;
}

}  // namespace

void registerProbe(CLI::App& bench, Action& selected) {
  auto o = std::make_shared<ProbeOpts>();
  CLI::App* sub = bench.add_subcommand(
      "probe", "seed 001 focal probe: cost against plain shaded DVR, error against 1/8 voxel");
  sub->add_option("--size", o->size, "image edge in pixels")
      ->check(integerIn(8, 4096))
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "timed renders per case")
      ->check(integerIn(1, 100))
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "worker threads (0: all)")
      ->check(integerIn(0, 256))
      ->capture_default_str();
  sub->add_option("--phantom", o->phantom, "head phantom edge in voxels (0: none)")
      ->check(integerIn(0, 512))
      ->capture_default_str();
  sub->add_option("--data", o->data, "folder with CThead and LIDC2.vti (missing ones skipped)")
      ->capture_default_str();
  sub->add_option("--step", o->step, "sample step, fraction of the smallest voxel spacing")
      ->check(realIn(0.125, 4))
      ->capture_default_str();
  sub->add_option("--out", o->out, "folder for the plain and probe renders (PNG)");
  sub->add_flag("--live", o->live,
                "the viewer's live row: the probe moved by a scripted cursor at 60 Hz over "
                "--live-frames rocking frames of the phantom at --size per eye, stereo + motion");
  sub->add_option("--live-frames", o->liveFrames, "rocking frames of the live row")
      ->check(integerIn(2, 1000))
      ->capture_default_str();
  sub->add_flag("--json", o->json, "JSON instead of a table");
  sub->callback([o, &selected] { selected = [o] { return runProbe(*o); }; });
}

}  // namespace dc::study::cli::bench
