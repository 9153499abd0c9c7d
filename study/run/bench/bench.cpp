#include "study/run/bench/bench.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/base/progress.h"

namespace dc::study::cli {

namespace {
bool gQuiet = false;  // --quiet: one process runs one bench
}  // namespace

void registerBenches(Registry& r) {
  CLI::App& bench = *r.app.add_subcommand("bench", "error-against-run-time benchmarks");
  bench.require_subcommand(1);
  // Accepted after the bench's name too (depthcue bench raycast --quiet).
  bench.fallthrough();
  bench.add_flag("--quiet", gQuiet, "no progress lines on stderr");
  bench.parse_complete_callback([] { setLoadProgress(!gQuiet); });  // volume reads too
  bench::registerRaycast(bench, r.selected);
  bench::registerRender(bench, r.selected);
  bench::registerStereo(bench, r.selected);
  bench::registerXrayView(bench, r.selected);
  bench::registerDrr(bench, r.selected);
  bench::registerStats(bench, r.selected);
  bench::registerTwoStage(bench, r.selected);
  bench::registerProbe(bench, r.selected);
  bench::registerVisibility(bench, r.selected);
}

namespace bench {

double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n == 0 ? 0.0 : (n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]));
}

double upperMedian(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values.empty() ? 0.0 : values[values.size() / 2];
}

bool progressQuiet() {
  return gQuiet;
}

std::string sharedDataDir(const std::string& given) {
  namespace fs = std::filesystem;
  if (!given.empty()) return fs::is_directory(given) ? given : "";
  std::error_code ec;
  // DEPTHCUE_SOURCE_DIR: the source tree, compiled into this file (study/run/CMakeLists.txt).
  for (const fs::path& p : {fs::path(DEPTHCUE_SOURCE_DIR) / ".." / "shared" / "data",
                            fs::path("..") / "shared" / "data"}) {
    if (fs::is_directory(p, ec)) return fs::weakly_canonical(p, ec).string();
  }
  return "";
}

void reportSkipped(const std::string& bench, const std::string& row, const std::string& why) {
  std::fprintf(stderr, "depthcue: bench %s: SKIPPED %s: %s\n", bench.c_str(), row.c_str(),
               why.c_str());
}

double peakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

std::string formatTable(const ViewerBenchResult& r) {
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

std::string formatJson(const ViewerBenchResult& r) {
  nlohmann::json j;
  j["bench"] = r.name;
  j["machine"] = r.machine;
  j["parallax"] = r.parallax;
  j["peak_rss_mb"] = r.peakRssMb;
  for (const auto& row : r.rows) {
    nlohmann::json jr = {{"case", row.what},        {"median_ms", row.medianMs},
                         {"total_ms", row.totalMs}, {"ratio_to_mono", row.ratio},
                         {"fps", row.fps},          {"error", row.error}};
    if (!row.checks.empty()) {
      nlohmann::json checks = nlohmann::json::object();
      for (const BenchCheck& c : row.checks) checks[c.name] = c.value;
      jr["checks"] = std::move(checks);
    }
    j["rows"].push_back(std::move(jr));
  }
  return j.dump(2);
}

}  // namespace bench
}  // namespace dc::study::cli
