// depthcue bench visibility: seed 003's Tables I–III on the head phantom with its synthetic PET
// tumour: the cost of 1, 2 and 3 iterations of visibility-guided rendering relative to plain
// rendering at two step sizes (the paper's 0.01 and 0.002, a ratio of 5), beside the ROI's
// visibility and the context kept after each iteration and the image error against a fine
// reference (the same technique at a fifth of the smaller step).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "volume/base/format.h"
#include "volume/image_compare.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"
#include "volume/tumour_phantom.h"
#include "volume/visibility_guided.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
namespace {

struct VisibilityOpts {
  int size = 128;
  int frames = 3;
  int threads = 2;
  double exponent = 1.0;
  std::string histogram = "roi";
  bool json = false;
};

// seed 003 Tables I–III, frame-rate ratios plain / N iterations (lymphoma, mouse, breast).
constexpr double kVisibilityPaper[2][3][3] = {{{26.7 / 17.0, 26.7 / 14.0, 26.7 / 13.0},
                                               {25.0 / 17.8, 25.0 / 17.4, 25.0 / 16.8},
                                               {24.3 / 18.1, 24.3 / 14.2, 24.3 / 13.3}},
                                              {{8.9 / 6.1, 8.9 / 5.1, 8.9 / 4.8},
                                               {10.3 / 7.0, 10.3 / 6.3, 10.3 / 5.8},
                                               {8.5 / 7.6, 8.5 / 5.9, 8.5 / 4.9}}};
constexpr double kSteps[2] = {1.0, 0.2};  // voxels: 5 to 1 as the paper's 0.01 and 0.002
constexpr double kFineStep = 0.04;

struct Row {
  double step = 0;
  int iterations = 0;  // 0: plain
  double ms = 0, cpuMs = 0, ratio = 1, paperLo = 0, paperHi = 0;
  double visibility = 0, contextKept = 1, rmse = 0, maxError = 0;
};

Camera benchCamera(const Volume& v, int w, int h) {
  const auto box = v.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]);
  const double dist = 2.2 * (box[1].x - box[0].x);
  return Camera::lookAt({c.x, c.y, box[1].z + dist}, c, {0, 1, 0}, 30.0, w, h, 0.1 * dist,
                        4.0 * dist);
}

int runVisibility(const VisibilityOpts& o) {
  if (o.size < 16 || o.size > 512)
    return report(
        badUsage(strf("bench visibility --size %d: must lie in [16, 512]", o.size)).error());
  if (o.frames < 1 || o.frames > 100)
    return report(
        badUsage(strf("bench visibility --frames %d: must lie in [1, 100]", o.frames)).error());
  const auto scope = parseName(kHistogramScopeNames, o.histogram);
  if (!scope)
    return report(
        badUsage("bench visibility --histogram must be " + nameList(kHistogramScopeNames, " or "))
            .error());
  auto ph = makeHeadPhantom({o.size, o.size, o.size});
  if (!ph) return report(ph.error());
  const Volume& head = ph->volume;
  auto pet = makeTumourPet(head);
  if (!pet) return report(pet.error());
  auto pair = VolumePair::make(head, *pet, "phantom:head", "phantom:tumour");
  if (!pair) return report(pair.error());
  auto tf = TransferFunction::preset("phantom");
  if (!tf) return report(tf.error());
  const TransferFunction petTf({{0, {0.1, 1.0, 0.2}}, {kTumourPeak, {0.6, 1.0, 0.3}}},
                               {{0, 0}, {0.4 * kTumourPeak, 0.3}, {kTumourPeak, 0.8}});
  const RayCaster caster(head, *tf, o.threads);
  // The paper's 400×600 frame with the ROI about a tenth of it.
  const int w = 2 * o.size, h = 3 * o.size;
  const Camera cam = benchCamera(head, w, h);

  std::vector<Row> rows;
  std::int64_t footprint = 0, roiRays = 0;
  for (int si = 0; si < 2; ++si) {
    RenderSettings s;
    s.sampleStep = kSteps[si];
    s.threads = o.threads;
    RenderSettings fine = s;
    fine.sampleStep = kFineStep;
    std::vector<double> plainMs, plainCpu;
    Image plain;
    for (int f = 0; f < o.frames; ++f) {
      RenderStats st;
      auto im = caster.render(cam, s, {}, &st);
      if (!im) return report(im.error());
      plainMs.push_back(st.milliseconds);
      plainCpu.push_back(st.cpuMilliseconds);
      plain = std::move(*im);
    }
    auto finePlain = caster.render(cam, fine);
    if (!finePlain) return report(finePlain.error());
    auto plainErr = compareRgb(plain, *finePlain);
    if (!plainErr) return report(plainErr.error());
    Row base{.step = kSteps[si], .ms = median(plainMs), .cpuMs = median(plainCpu)};
    base.rmse = plainErr->rmse;
    base.maxError = plainErr->max;
    for (int n = 1; n <= 3; ++n) {
      VisibilityParams p;
      p.window = {0.5 * kTumourPeak, 2.0 * kTumourPeak, 0.0};
      p.visibility = 1.0;  // never reached: every case runs its n iterations
      p.iterations = n;
      p.exponent = o.exponent;
      p.scope = *scope;
      auto vg = VisibilityGuided::make(caster, &*pair, petTf, p);
      if (!vg) return report(vg.error());
      std::vector<double> ms, cpu;
      std::optional<VisibilityResult> last;
      for (int f = 0; f < o.frames; ++f) {
        auto r = vg->render(cam, s, plain);
        if (!r) return report(r.error());
        double t = 0, c = 0;
        for (const auto& it : r->iterations) {
          t += it.milliseconds;
          c += it.cpuMilliseconds;
        }
        ms.push_back(t);
        cpu.push_back(c);
        last = std::move(*r);
      }
      auto ref = vg->render(cam, fine, *finePlain);
      if (!ref) return report(ref.error());
      auto err = compareRgb(last->image, ref->image);
      if (!err) return report(err.error());
      if (n == 1) {
        base.visibility = last->iterations[0].visibility;
        rows.push_back(base);
      }
      footprint = last->footprintPixels;
      roiRays = last->roiRays;
      Row row{.step = kSteps[si], .iterations = n};
      row.ms = base.ms + median(ms);  // the plain pass is part of the technique's frame
      row.cpuMs = base.cpuMs + median(cpu);
      row.ratio = row.cpuMs / std::max(base.cpuMs, 1e-9);
      row.paperLo = std::min({kVisibilityPaper[si][0][n - 1], kVisibilityPaper[si][1][n - 1],
                              kVisibilityPaper[si][2][n - 1]});
      row.paperHi = std::max({kVisibilityPaper[si][0][n - 1], kVisibilityPaper[si][1][n - 1],
                              kVisibilityPaper[si][2][n - 1]});
      row.visibility = last->iterations.back().visibility;
      row.contextKept = last->iterations.back().contextKept;
      row.rmse = err->rmse;
      row.maxError = err->max;
      rows.push_back(row);
    }
  }
  const double pct = 100.0 * static_cast<double>(footprint) / (static_cast<double>(w) * h);
  if (o.json) {
    nlohmann::json j{{"size", o.size},
                     {"width", w},
                     {"height", h},
                     {"threads", o.threads},
                     {"frames", o.frames},
                     {"footprint_pixels", footprint},
                     {"roi_rays", roiRays},
                     {"fine_step", kFineStep},
                     {"peak_mib", peakRssMiB()},
                     {"rows", nlohmann::json::array()}};
    for (const Row& r : rows) {
      nlohmann::json row{{"step", r.step},
                         {"iterations", r.iterations},
                         {"ms", r.ms},
                         {"cpu_ms", r.cpuMs},
                         {"ratio", r.ratio},
                         {"visibility", r.visibility},
                         {"context_kept", r.contextKept},
                         {"rmse", r.rmse},
                         {"max_error", r.maxError}};
      if (r.iterations > 0) row["paper_ratio"] = {r.paperLo, r.paperHi};
      j["rows"].push_back(row);
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf(
      "visibility (seed 003 Tables I-III): head phantom %d^3 with a PET tumour, %dx%d image, "
      "ROI footprint %lld px (%.1f%%), %lld ROI rays; %d threads, median of %d; ratio of CPU "
      "time against plain (the plain pass is reused and counted); error against step %g\n",
      o.size, w, h, static_cast<long long>(footprint), pct, static_cast<long long>(roiRays),
      o.threads, o.frames, kFineStep);
  std::printf("%-6s %-13s %-9s %-9s %-8s %-13s %-9s %-9s %-10s %s\n", "step", "case", "ms",
              "cpu ms", "x plain", "paper", "ROI vis", "context", "RMSE", "max error");
  for (const Row& r : rows) {
    const std::string what =
        r.iterations == 0 ? "plain"
                          : strf("%d iteration%s", r.iterations, r.iterations == 1 ? "" : "s");
    const std::string paper = r.iterations == 0 ? "-" : strf("%.2f-%.2f", r.paperLo, r.paperHi);
    std::printf("%-6g %-13s %-9.1f %-9.1f %-8.2f %-13s %-9.3f %-9.3f %-10.2e %.2e\n", r.step,
                what.c_str(), r.ms, r.cpuMs, r.ratio, paper.c_str(), r.visibility, r.contextKept,
                r.rmse, r.maxError);
  }
  std::printf("peak memory %.0f MiB\n", peakRssMiB());
  return 0;
}

}  // namespace

void registerVisibility(CLI::App& bench, Action& selected) {
  auto o = std::make_shared<VisibilityOpts>();
  CLI::App* sub = bench.add_subcommand(
      "visibility", "seed 003 visibility-guided rendering: 1-3 iterations vs plain, 2 steps");
  sub->add_option("--size", o->size, "phantom edge in voxels (image 2N x 3N)")
      ->check(integerIn(16, 512))
      ->capture_default_str();
  sub->add_option("--frames", o->frames, "timed renders per case")
      ->check(integerIn(1, 100))
      ->capture_default_str();
  sub->add_option("--threads", o->threads, "worker threads (0: all)")
      ->check(integerIn(0, 256))
      ->capture_default_str();
  sub->add_option("--exponent", o->exponent, "e of eq. 5")
      ->check(realIn(0, 100))
      ->capture_default_str();
  sub->add_option("--histogram", o->histogram, "roi|ray")->capture_default_str();
  sub->add_flag("--json", o->json, "JSON instead of a table");
  sub->callback([o, &selected] { selected = [o] { return runVisibility(*o); }; });
}

}  // namespace dc::study::cli::bench
