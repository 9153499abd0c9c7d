// depthcue render and bench raycast driven as a user would.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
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
  return std::filesystem::temp_directory_path() / ("depthcue_render_" + name);
}

// A phantom renders to PNG, TIFF and EXR with the requested size and non-empty content.
TEST(RenderCli, WritesImagesInEachFormat) {
  for (const char* ext : {".png", ".tif", ".exr"}) {
    const auto out = tmp(std::string("head") + ext);
    std::filesystem::remove(out);
    auto r =
        runCommand(exe() + " render phantom:head:32 --width 40 --height 30 --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.err;
    auto im = readImage(out.string());
    ASSERT_TRUE(im) << ext;
    EXPECT_EQ(im->width, 40);
    EXPECT_EQ(im->height, 30);
    double sum = 0;
    for (float v : im->pixels) sum += v;
    EXPECT_GT(sum, 40.0 * 30.0) << ext;  // more than the opaque black background's alpha
  }
}

// Every mode, shading, classification and depth cue option is accepted and renders.
TEST(RenderCli, AllModesAndCues) {
  const auto out = tmp("modes.png");
  for (const std::string opts :
       {"--mode mip", "--mode minip --tf ct-soft-tissue", "--mode additive --tf ct-xray",
        "--shading --classification pre", "--depth-cue chromo", "--depth-cue atmos --step 1",
        "--azimuth 90 --elevation 90 --fov 60 --distance 100"}) {
    auto r = runCommand(exe() + " render phantom:head:24 --width 24 --height 24 " + opts +
                        " --out " + out.string());
    EXPECT_EQ(r.status, 0) << opts << ": " << r.err;
  }
}

// A transfer function from a JSON file is used; a broken one is reported with its name.
TEST(RenderCli, TransferFunctionFiles) {
  const auto good = tmp("tf.json"), bad = tmp("bad_tf.json"), out = tmp("tf.png");
  std::ofstream(good) << R"({"colour":[[-1000,0,1,0],[3000,0,1,0]],"opacity":[[-1000,0],[0,1]]})";
  std::ofstream(bad) << R"({"colour":[[0,0,0]],"opacity":[[0,0]]})";
  auto r = runCommand(exe() + " render phantom:head:24 --width 16 --height 16 --tf " +
                      good.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  auto im = readImage(out.string());
  ASSERT_TRUE(im);
  EXPECT_GT(im->at(8, 8, 1), 0.5f);  // green
  EXPECT_LT(im->at(8, 8, 0), 0.01f);
  r = runCommand(exe() + " render phantom:head:24 --tf " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(bad.string()), std::string::npos) << r.err;
}

// Bad usage exits 2 with one line naming the problem, and writes nothing.
TEST(RenderCli, BadUsageIsReported) {
  const auto out = tmp("never.png");
  std::filesystem::remove(out);
  for (const std::string opts :
       {"--mode sideways", "--step 0", "--width 0", "--classification both", "--depth-cue fog",
        "--tf no-such-preset", "--fov 200"}) {
    auto r = runCommand(exe() + " render phantom:head:16 " + opts + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << opts;
    EXPECT_NE(r.err.find("depthcue:"), std::string::npos) << opts;
    EXPECT_FALSE(std::filesystem::exists(out)) << opts;
  }
  auto r = runCommand(exe() + " render /nonexistent/vol.nrrd --out " + out.string());
  EXPECT_EQ(r.status, 2);
  r = runCommand(exe() + " render phantom:head:16 --out /nonexistent/dir/x.png");
  EXPECT_NE(r.status, 0);
}

// The bench prints its table (and JSON) with the reference and each step's error.
TEST(RenderCli, BenchRaycastSmall) {
  auto r = runCommand(exe() + " bench raycast --size 24 --width 32 --frames 1 --steps 1 --ct none");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("RMSE"), std::string::npos);
  EXPECT_NE(r.out.find("head24-u8"), std::string::npos);
  r = runCommand(exe() +
                 " bench raycast --size 24 --width 32 --frames 1 --steps 1,0.5 --ct none --json");
  ASSERT_EQ(r.status, 0) << r.err;
  // Every row: the phantom, a finite error against the reference, a time; both steps present.
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["rows"].is_array()) << r.out;
  std::set<double> steps;
  for (const auto& row : j["rows"]) {
    EXPECT_EQ(row["dataset"], "head24-u8") << row.dump();
    const double rmse = row["rmse"].get<double>();
    EXPECT_TRUE(std::isfinite(rmse) && rmse >= 0.0) << row.dump();
    EXPECT_GT(row["median_ms"].get<double>(), 0.0) << row.dump();
    if (!row["reference"].get<bool>()) steps.insert(row["step"].get<double>());
  }
  EXPECT_EQ(steps, (std::set<double>{0.5, 1.0})) << r.out;
}

// Rows per march and thread count, each beside its speed-up over the first combination and
// the same error (the marches agree); an unknown march is refused in one line, exit 2.
TEST(RenderCli, BenchRaycastMarchesAndThreads) {
  // Where the CPU lacks AVX2 the bench refuses that march, so the second one is scalar again.
  const std::string second = __builtin_cpu_supports("avx2") ? "avx2" : "scalar";
  auto r = runCommand(exe() +
                      " bench raycast --size 24 --width 32 --frames 1 --steps 1 --ct none"
                      " --threads 1,2 --isa scalar," +
                      second + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  std::set<std::pair<std::string, int>> combos;
  std::map<std::string, double> rmseOf;  // per case, the first combination's error
  for (const auto& row : j["rows"]) {
    if (row["reference"].get<bool>()) continue;
    combos.insert({row["isa"].get<std::string>(), row["threads"].get<int>()});
    EXPECT_GT(row["speedup"].get<double>(), 0.0) << row.dump();
    const std::string key =
        row["coverage"].get<std::string>() + (row["shading"].get<bool>() ? "s" : "u");
    if (!rmseOf.contains(key)) rmseOf[key] = row["rmse"].get<double>();
    EXPECT_NEAR(row["rmse"].get<double>(), rmseOf[key], 1e-9) << row.dump();
  }
  EXPECT_EQ(combos.size(), second == "avx2" ? 4u : 2u) << r.out;
  r = runCommand(exe() + " bench raycast --size 24 --width 32 --frames 1 --ct none --isa sse9");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--isa"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace dc
