// depthcue bench NAME: one file per benchmark in this folder, each with its register function
// below, all added by registerBenches (bench.cpp). What the benches share: timing, medians,
// peak memory, and the case/time/error table of the viewer benches (stereo, xray-view).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "study/run/commands.h"

namespace dc::study::cli::bench {

// Each adds its benchmark as a subcommand of `depthcue bench`; listed in registerBenches'
// order, which is the order of `depthcue bench --help`.
void registerRaycast(CLI::App& bench, Action& selected);     // raycast.cpp
void registerRender(CLI::App& bench, Action& selected);      // render.cpp
void registerStereo(CLI::App& bench, Action& selected);      // stereo.cpp
void registerXrayView(CLI::App& bench, Action& selected);    // xray_view.cpp
void registerDrr(CLI::App& bench, Action& selected);         // drr.cpp
void registerStats(CLI::App& bench, Action& selected);       // stats.cpp
void registerTwoStage(CLI::App& bench, Action& selected);    // twostage.cpp
void registerProbe(CLI::App& bench, Action& selected);       // probe.cpp
void registerVisibility(CLI::App& bench, Action& selected);  // visibility.cpp

using Clock = std::chrono::steady_clock;

// Milliseconds since `start`.
[[nodiscard]] double msSince(Clock::time_point start);
// The median: for an even count the mean of the two middle values (bench render); 0 for none.
[[nodiscard]] double median(std::vector<double> values);
// The value at index n/2 of the sorted values: for an even count the upper of the two middle
// ones, as the other benches' tables have always reported it; 0 for none.
[[nodiscard]] double upperMedian(std::vector<double> values);
// Peak resident memory of this process, MiB (ru_maxrss).
[[nodiscard]] double peakRssMiB();

// The shared data folder (what the tests call ../shared/data): `given` (--data DIR) when not
// empty, else ../shared/data beside the source tree this executable was built from, else
// ../shared/data from the current directory; empty when none of them exists.
[[nodiscard]] std::string sharedDataDir(const std::string& given);
// Says loudly on stderr that a bench left a row out, and why (stdout keeps only the results).
void reportSkipped(const std::string& bench, const std::string& row, const std::string& why);
// --quiet of `depthcue bench`: no progress lines on stderr.
[[nodiscard]] bool progressQuiet();

// A number behind a row's error text, by name (snake_case): what scripts read from the JSON.
struct BenchCheck {
  std::string name;
  double value = 0;
};

// The viewer benches' table: one row per case, time beside error.
struct ViewerBenchRow {
  std::string what;
  double medianMs = 0;  // per item
  double totalMs = 0;   // where it is a batch (precompute, presenting)
  double ratio = 0;     // against the reference case (0: not applicable)
  double fps = 0;       // presented frames per second (0: not applicable)
  std::string error;    // RMSE/max against the exact render, or what was checked
  // The error's numbers, in the JSON only (the table shows `error`).
  std::vector<BenchCheck> checks{};
};

struct ViewerBenchResult {
  std::string name = "stereo";        // the bench's name in the table's title
  std::string ratioLabel = "x mono";  // what the ratio column is against
  std::vector<ViewerBenchRow> rows;
  std::string machine;   // the GL renderer that presented
  std::string parallax;  // the scene's parallax report
  double peakRssMb = 0;
};

[[nodiscard]] std::string formatTable(const ViewerBenchResult& r);
[[nodiscard]] std::string formatJson(const ViewerBenchResult& r);

}  // namespace dc::study::cli::bench
