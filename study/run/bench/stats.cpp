// depthcue bench stats: digits against certified values (NIST StRD) beside run time and
// memory, and the time of a 10^6-trial analysis.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "study/data/csv_analysis.h"
#include "study/data/strd.h"
#include "study/run/bench/bench.h"
#include "volume/base/format.h"
#include "volume/base/progress.h"

namespace dc::study::cli::bench {
namespace {

struct StatsRow {
  std::string name, statistic;
  double digits = 0, naiveDigits = NAN;  // LRE against the certified / reference value
  double medianMs = 0, peakMiB = 0;
  double cpuMs = 0;  // median process CPU time (all threads) of the same runs
};

struct Timing {
  double wallMs = 0, cpuMs = 0;
};

double cpuNowMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

// Median wall and CPU time of `reps` runs of f, in ms (the machine is shared: CPU time is
// the steadier of the two).
Timing medianMs(int reps, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < reps; ++i) {
    const auto a = Clock::now();
    const double c = cpuNowMs();
    f();
    cpu.push_back(cpuNowMs() - c);
    wall.push_back(msSince(a));
  }
  return {upperMedian(wall), upperMedian(cpu)};
}

void nistAnova(const std::string& dir, std::vector<StatsRow>& rows, Progress& progress) {
  for (const char* name : {"SiRstv", "SmLs01", "SmLs02", "SmLs03", "SmLs04", "SmLs05", "SmLs06",
                           "SmLs07", "SmLs08", "SmLs09", "AtmWtAg"}) {
    progress.step(name);
    if (dir.empty()) continue;  // reported once by the caller
    const std::string path = dir + "/nist_anova/" + name + ".dat";
    auto a = readStrdAnova(path);
    if (!a) {
      reportSkipped("stats", name, a.error().str());
      continue;
    }
    StatsRow r{name, "F", 0, 0, 0, 0, 0};
    double f = 0;
    const Timing tm = medianMs(5, [&] {
      auto again = readStrdAnova(path);  // timed from text, as a user would run it
      f = oneWayAnova(groupValues(*again))->f;
    });
    r.digits = logRelativeError(f, a->f);
    r.naiveDigits = logRelativeError(oneWayAnova(groupValues(*a, false))->f, a->f);
    r.peakMiB = peakRssMiB();
    r.medianMs = tm.wallMs;
    r.cpuMs = tm.cpuMs;
    rows.push_back(r);
  }
}

void nistUnivariate(const std::string& dir, std::vector<StatsRow>& rows, Progress& progress) {
  for (const char* name : {"NumAcc1", "NumAcc2", "NumAcc3", "NumAcc4"}) {
    progress.step(name);
    if (dir.empty()) continue;
    const std::string path = dir + "/nist_univariate/" + name + ".dat";
    auto u = readStrdUnivariate(path);
    if (!u) {
      reportSkipped("stats", name, u.error().str());
      continue;
    }
    Descriptive d;
    const Timing ms = medianMs(5, [&] {
      auto again = readStrdUnivariate(path);
      auto s = shiftDecimals(again->values);
      d = *describe(s.values, s.offset);
    });
    std::vector<double> naive;
    for (const auto& v : u->values) naive.push_back(v.approx);
    const Descriptive n = *describe(naive);
    rows.push_back({name, "mean", logRelativeError(d.mean, u->mean),
                    logRelativeError(n.mean, u->mean), ms.wallMs, peakRssMiB(), ms.cpuMs});
    rows.push_back({name, "sd", logRelativeError(d.sd, u->sd), logRelativeError(n.sd, u->sd),
                    ms.wallMs, peakRssMiB(), ms.cpuMs});
  }
}

// 10^6 simulated trials as CSV text: the whole stats path (parse, shift, one-way, Welch,
// Tukey, repeated measures over 40 participants, Pearson), timed. Digits compare F and r to
// a 113-bit (__float128) two-pass reference on the same text.
__extension__ typedef __float128 Quad;

void millionTrials(std::vector<StatsRow>& rows, std::size_t n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const char* cues[] = {"stereo", "motion", "stereo_motion"};
  std::string text = "participant,cue,distance,time_s\n";
  text.reserve(n * 40);
  std::vector<double> dist(n), time(n);
  std::vector<int> cueOf(n);
  // Every participant sees every cue: below 120 trials fewer than 40 participants, and the
  // trials past the last full triple go to participant 0 (an incomplete one has no RM ANOVA).
  const std::size_t participants = std::min<std::size_t>(40, n / 3);
  char line[128];
  for (std::size_t i = 0; i < n; ++i) {
    const int c = static_cast<int>(i % 3);
    const double d = std::fabs(0.05 + 0.002 * c + 0.02 * noise(rng));
    const double t = 40.0 + 5.0 * c + 10.0 * noise(rng) - 100.0 * d;
    std::snprintf(line, sizeof line, "p%02zu,%s,%.6f,%.3f\n", (i / 3) % participants, cues[c], d,
                  t);
    text += line;
    std::sscanf(line + std::string_view(line).find(',', 4) + 1, "%lf,%lf", &dist[i], &time[i]);
    cueOf[i] = c;
  }
  AnovaReport report;
  Pearson pearsonResult;
  const Timing ms = medianMs(3, [&] {
    auto table = parseCsv(text, "million.csv");
    report = *anovaFromCsv(*table, "cue", "distance", std::string_view("participant"));
    pearsonResult = *pearsonFromCsv(*table, "distance", "time_s");
  });
  // Quad-precision reference.
  Quad mean[3] = {0, 0, 0}, cnt[3] = {0, 0, 0}, grand = 0;
  for (std::size_t i = 0; i < n; ++i)
    mean[cueOf[i]] += dist[i], cnt[cueOf[i]] += 1, grand += dist[i];
  grand /= static_cast<Quad>(n);
  for (int c = 0; c < 3; ++c) mean[c] /= cnt[c];
  Quad ssb = 0, ssw = 0, mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
  for (int c = 0; c < 3; ++c) ssb += cnt[c] * (mean[c] - grand) * (mean[c] - grand);
  for (std::size_t i = 0; i < n; ++i) {
    ssw += (dist[i] - mean[cueOf[i]]) * (dist[i] - mean[cueOf[i]]);
    mx += dist[i], my += time[i];
  }
  mx /= static_cast<Quad>(n), my /= static_cast<Quad>(n);
  for (std::size_t i = 0; i < n; ++i)
    sxx += (dist[i] - mx) * (dist[i] - mx), syy += (time[i] - my) * (time[i] - my),
        sxy += (dist[i] - mx) * (time[i] - my);
  const double fRef = static_cast<double>((ssb / 2) / (ssw / static_cast<Quad>(n - 3)));
  // sqrt in double of the quad r²: the sqrt halves the ratio's 1e-16 relative error.
  const double rRef = std::copysign(std::sqrt(static_cast<double>(sxy * sxy / (sxx * syy))),
                                    static_cast<double>(sxy));
  const std::string name = strf("%zu trials", n);
  const double peak = peakRssMiB();
  rows.push_back({name, "F (+Welch, Tukey, RM)", logRelativeError(report.oneWay.f, fRef), NAN,
                  ms.wallMs, peak, ms.cpuMs});
  rows.push_back(
      {name, "Pearson r", logRelativeError(pearsonResult.r, rRef), NAN, ms.wallMs, peak, ms.cpuMs});
}

void printStatsTable(const std::vector<StatsRow>& rows) {
  std::printf(
      "| case | statistic | digits (LRE) | naive digits | median wall ms | median CPU ms | peak "
      "RSS MiB |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|\n");
  for (const auto& r : rows) {
    const std::string naive = std::isnan(r.naiveDigits) ? "-" : strf("%.1f", r.naiveDigits);
    std::printf("| %s | %s | %.1f | %s | %.2f | %.2f | %.0f |\n", r.name.c_str(),
                r.statistic.c_str(), r.digits, naive.c_str(), r.medianMs, r.cpuMs, r.peakMiB);
  }
  std::printf(
      "\ndigits: log relative error against the NIST certified value (capped at 15) or, for\n"
      "simulated trials, a __float128 reference; naive: the same two-pass code on values\n"
      "rounded straight to double (no exact decimal offset). Times are medians of 5 runs (3\n"
      "for the simulated trials) and include reading the text; CPU time sums all threads;\n"
      "peak RSS is the process's (the executable alone starts near 120 MiB).\n");
}

}  // namespace

void registerStats(CLI::App& bench, Action& selected) {
  struct Opts {
    std::string data;  // empty: sharedDataDir's search
    std::size_t trials = 1000000;
    bool json = false;
  };
  auto o = std::make_shared<Opts>();
  CLI::App* sub = bench.add_subcommand(
      "stats", "ANOVA/univariate digits against NIST StRD certified values, and 10^6 trials");
  sub->add_option("--data", o->data,
                  "folder holding nist_anova/ and nist_univariate/ (default: ../shared/data "
                  "beside the source tree, else from the current directory)");
  sub->add_option("--trials", o->trials, "simulated trials for the timing case")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{100}, std::size_t{20000000}));
  sub->add_flag("--json", o->json, "print JSON rows instead of a table");
  sub->callback([o, &selected] {
    selected = [o] {
      const std::string data = sharedDataDir(o->data);
      if (data.empty())
        reportSkipped("stats", "all NIST rows (15)",
                      o->data.empty() ? "no ../shared/data beside the source tree or the current "
                                        "directory; give --data DIR"
                                      : "--data " + o->data + " is not a folder");
      std::vector<StatsRow> rows;
      Progress progress("bench stats", 16, !progressQuiet());
      nistAnova(data, rows, progress);
      nistUnivariate(data, rows, progress);
      millionTrials(rows, o->trials);
      progress.step("10^6 simulated trials");
      progress.finish();
      if (!o->json) {
        printStatsTable(rows);
        return 0;
      }
      nlohmann::json j = nlohmann::json::array();
      for (const auto& row : rows)
        j.push_back({{"case", row.name},
                     {"statistic", row.statistic},
                     {"digits", row.digits},
                     {"naive_digits", jsonNumber(row.naiveDigits)},
                     {"median_ms", row.medianMs},
                     {"median_cpu_ms", row.cpuMs},
                     {"peak_rss_mib", row.peakMiB}});
      std::printf("%s\n", j.dump(2).c_str());
      return 0;
    };
  });
}

}  // namespace dc::study::cli::bench
