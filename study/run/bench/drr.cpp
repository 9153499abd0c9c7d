// depthcue bench drr: the DRR's step size against a fine reference (1/32 voxel) on the head
// phantom: RMSE and max error of the line integral beside the median time and memory.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "study/run/bench/bench.h"
#include "study/run/option_checks.h"
#include "volume/base/format.h"
#include "volume/volume_io.h"
#include "xray/drr.h"

namespace dc::study::cli::bench {
using namespace dc::volume;
using namespace dc::xray;
namespace {

struct DrrOpts {
  int size = 96, widthPx = 192, repeats = 3;
  double theta = 30;
  bool json = false;
};

// Renders the phantom at each step and at a fine reference step; one JSON row per step.
Result<nlohmann::json> measureBench(const DrrOpts& o) {
  const std::string source = strf("phantom:head:%d", o.size);
  auto vol = openVolume(source);
  if (!vol) return std::unexpected(vol.error());
  auto g = fitGeometryToVolume(*vol, ScannerGeometry::statscan(), o.widthPx);
  if (!g) return std::unexpected(g.error());
  constexpr double kReferenceStep = 1.0 / 32;
  auto render = [&](double step, double& ms) -> Result<Image> {
    DrrOptions opts;
    opts.stepVoxels = step;
    auto r = DrrRenderer::create(*vol, *g, opts);
    if (!r) return std::unexpected(r.error());
    std::vector<double> times;
    Image img;
    for (int k = 0; k < std::max(1, o.repeats); ++k) {
      const auto t0 = Clock::now();
      img = r->render(o.theta);
      times.push_back(msSince(t0));
    }
    ms = upperMedian(times);
    return img;
  };
  double refMs = 0;
  auto ref = render(kReferenceStep, refMs);
  if (!ref) return std::unexpected(ref.error());
  const double workMib =
      (vol->voxelCount() * 4.0 + static_cast<double>(ref->pixels.size()) * 4.0) / (1 << 20);
  nlohmann::json rows = nlohmann::json::array();
  for (double step : {2.0, 1.0, 0.5, 0.25, 0.125}) {
    double ms = 0;
    auto img = render(step, ms);
    if (!img) return std::unexpected(img.error());
    double se = 0, mx = 0;
    for (std::size_t i = 0; i < img->pixels.size(); ++i) {
      const double e = static_cast<double>(img->pixels[i]) - ref->pixels[i];
      se += e * e;
      mx = std::max(mx, std::abs(e));
    }
    rows.push_back({{"step_voxels", step},
                    {"rmse", std::sqrt(se / img->pixels.size())},
                    {"max_error", mx},
                    {"median_ms", ms},
                    {"work_mib", workMib}});
  }
  const float refMax = *std::max_element(ref->pixels.begin(), ref->pixels.end());
  return nlohmann::json{{"bench", "drr"},
                        {"volume", source},
                        {"width_px", g->widthPx},
                        {"height_px", g->heightPx},
                        {"theta_deg", o.theta},
                        {"reference_step_voxels", kReferenceStep},
                        {"reference_ms", refMs},
                        {"reference_max_line_integral", refMax},
                        {"repeats", o.repeats},
                        {"rows", rows},
                        {"peak_rss_mib", peakRssMiB()}};
}

void printBenchTable(const nlohmann::json& j) {
  std::printf(
      "bench drr: %s, %d x %d px, theta %g deg, error of the line integral against "
      "step 1/32 voxel (reference: max %.3f, %.0f ms)\n",
      j["volume"].get<std::string>().c_str(), j["width_px"].get<int>(), j["height_px"].get<int>(),
      j["theta_deg"].get<double>(), j["reference_max_line_integral"].get<double>(),
      j["reference_ms"].get<double>());
  std::printf("%-10s %-12s %-12s %-10s %-9s\n", "step_vox", "rmse", "max_err", "median_ms",
              "work_MiB");
  for (const auto& r : j["rows"]) {
    std::printf("%-10g %-12.3e %-12.3e %-10.1f %-9.1f\n", r["step_voxels"].get<double>(),
                r["rmse"].get<double>(), r["max_error"].get<double>(), r["median_ms"].get<double>(),
                r["work_mib"].get<double>());
  }
  std::printf("median of %d runs; work = attenuation grid + image; process peak RSS %.1f MiB\n",
              j["repeats"].get<int>(), j["peak_rss_mib"].get<double>());
}

int runDrrBench(const DrrOpts& o) {
  auto j = measureBench(o);
  if (!j) return report(j.error());
  if (o.json) {
    std::printf("%s\n", j->dump(2).c_str());
  } else {
    printBenchTable(*j);
  }
  return 0;
}

}  // namespace

void registerDrr(CLI::App& bench, Action& selected) {
  auto b = std::make_shared<DrrOpts>();
  CLI::App* sub = bench.add_subcommand("drr", "DRR step size against a fine reference");
  sub->add_option("--size", b->size, "phantom:head:N")->check(CLI::Range(8, 512));
  sub->add_option("--width-px", b->widthPx, "detector columns")->check(CLI::Range(8, 4096));
  sub->add_option("--theta", b->theta, "gantry angle in degrees")->check(realIn(-180, 180));
  sub->add_option("--repeats", b->repeats, "timed runs per step")->check(CLI::Range(1, 100));
  sub->add_flag("--json", b->json, "JSON instead of a table");
  sub->callback([b, &selected] { selected = [b] { return runDrrBench(*b); }; });
}

}  // namespace dc::study::cli::bench
