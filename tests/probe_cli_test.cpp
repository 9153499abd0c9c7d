// depthcue render --technique probe and bench probe (seed 001) driven as a user would.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"
#include "volume/image.h"

namespace dc {
using namespace dc::volume;
namespace {

std::string exe() {
  return std::string(DEPTHCUE_EXE);
}
std::filesystem::path tmp(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("depthcue_probe_" + name);
}

double pixelSum(const Image& im, int x0, int y0, int x1, int y1) {
  double s = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) s += im.at(x, y, 0) + im.at(x, y, 1) + im.at(x, y, 2);
  return s;
}

// The probe changes the image around its projection and leaves the corners as shaded DVR
// draws them; its parameters and footprint are reported.
TEST(ProbeCli, ProbeRendersInsideItsFootprintOnly) {
  const auto plain = tmp("plain.png"), probe = tmp("probe.png");
  const std::string common =
      " render phantom:head:40 --width 48 --height 48 --azimuth 0 --elevation 0 --step 1 ";
  ASSERT_EQ(runCommand(exe() + common + "--shading --out " + plain.string()).status, 0);
  auto r = runCommand(exe() + common +
                      "--technique probe --probe-centre 0.5,0.5,0.5 --probe-size 0.2 --p 4 --q 4 "
                      "--rho 0.5 --beta -2 --probe-rotation 0,30,0 --out " +
                      probe.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("probe p 4 q 4 rho 0.5 beta -2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("footprint"), std::string::npos) << r.err;
  const auto a = readImage(plain.string()), b = readImage(probe.string());
  ASSERT_TRUE(a && b);
  EXPECT_GT(std::abs(pixelSum(*b, 20, 20, 28, 28) - pixelSum(*a, 20, 20, 28, 28)), 1.0);
  EXPECT_EQ(pixelSum(*b, 0, 0, 4, 4), pixelSum(*a, 0, 0, 4, 4));
  // Both eyes of a stereo pair carry the probe.
  r = runCommand(exe() + common + "--technique probe --stereo side-by-side --out " +
                 probe.string());
  EXPECT_EQ(r.status, 0) << r.err;
}

// Bad probe options exit 2 with one line naming the option.
TEST(ProbeCli, BadProbeOptionsExitTwoNamingThem) {
  const auto out = tmp("bad.png");
  const std::string base =
      exe() + " render phantom:head:16 --width 8 --height 8 --out " + out.string() + " ";
  struct Case {
    std::string opts, mentions;
  };
  for (const Case& c : std::vector<Case>{
           {"--technique probe --rho 1.5", "--rho"},
           {"--technique probe --p 0.5", "--p"},
           {"--technique probe --q 5000", "--q"},
           {"--technique probe --beta -1000", "--beta"},
           {"--technique probe --probe-size 0", "--probe-size"},
           {"--technique probe --probe-size 0.1,0.2", "--probe-size"},
           {"--technique probe --probe-centre 0.5,0.5", "--probe-centre"},
           {"--technique probe --probe-centre 0.5,0.5,nan", "--probe-centre"},
           {"--technique probe --probe-rotation 0,0,720", "--probe-rotation"},
           {"--technique region --rho 0.5", "--technique probe"},
           {"--probe-size 0.2", "--technique probe"},
           {"--technique probe --mode mip", "--mode"},
       }) {
    auto r = runCommand(base + c.opts);
    EXPECT_EQ(r.status, 2) << c.opts << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << c.opts << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.opts << ": " << r.err;
  }
}

// bench probe at a small size on the phantom alone: time beside error, a finite ratio, the
// probe's error against its 1/8-voxel reference of the order of plain DVR's.
TEST(ProbeCli, BenchProbeSmall) {
  auto r = runCommand(exe() +
                      " bench probe --size 32 --phantom 32 --data /nonexistent --frames 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["rows"].size(), 1u);
  const auto& row = j["rows"][0];
  EXPECT_EQ(row["case"], "phantom");
  EXPECT_GT(row["probe_ms"].get<double>(), 0.0);
  EXPECT_GT(row["ratio"].get<double>(), 0.0);
  EXPECT_TRUE(std::isfinite(row["probe_rmse"].get<double>()));
  EXPECT_LT(row["probe_rmse"].get<double>(), 0.1);
  EXPECT_GT(row["footprint_percent"].get<double>(), 0.0);
  EXPECT_EQ(j["notes"].size(), 2u);  // CThead and LIDC2 skipped
  r = runCommand(exe() + " bench probe --size 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
}

// bench probe --live at a small size: the probe's live row reports updates presented with
// their latency, the coarse updates' error and an exact image at rest.
TEST(ProbeCli, BenchProbeLiveRow) {
  auto r = runCommand(exe() +
                      " bench probe --size 48 --phantom 32 --data /nonexistent --frames 1 --live "
                      "--live-frames 3 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("live")) << r.out;
  const auto& live = j["live"];
  EXPECT_EQ(live["frames"], 3);
  EXPECT_EQ(live["eye_px"], 48);
  EXPECT_GT(live["updates_per_s"].get<double>(), 0.0);
  EXPECT_GT(live["display_fps"].get<double>(), 10.0);
  EXPECT_GT(live["latency_median_ms"].get<double>(), 0.0);
  EXPECT_GE(live["latency_p95_ms"].get<double>(), live["latency_median_ms"].get<double>());
  EXPECT_GT(live["points"].get<long long>(), 10);
  EXPECT_LT(live["rest_max_error"].get<double>(), 1e-4);
  EXPECT_NE(live["how"].get<std::string>().find("probe follows the cursor"), std::string::npos);
  // Coarser is further from exact, and never exact.
  EXPECT_GT(live["stride2_rmse"].get<double>(), 0.0);
  EXPECT_GT(live["stride4_rmse"].get<double>(), live["stride2_rmse"].get<double>());
  r = runCommand(exe() + " bench probe --live --live-frames 1");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--live-frames"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dc
