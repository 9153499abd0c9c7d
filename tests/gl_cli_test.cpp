// depthcue bench render driven as a user would: its JSON, its agreement, its errors.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"

namespace dc {
namespace {

TEST(GlCli, BenchRenderJsonHasBothMethodsWithinTarget) {
  // A tiny run prints JSON rows for the texture stack and the ray caster, and the stack's DVR
  // error against the 1/8-voxel reference is within the 0.02 RMSE target.
  auto r =
      runCommand(std::string(DEPTHCUE_EXE) +
                 " bench render --size 48 --phantom-size 24 --ct '' --frames 1 --quick --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["rows"].is_array());
  int stack = 0, cpu = 0, bricked = 0;
  double plainDvr = -1, brickedDvr = -2;
  for (const auto& row : j["rows"]) {
    const double rmse = row["rmse"].get<double>();
    ASSERT_TRUE(std::isfinite(rmse));
    EXPECT_GT(row["median_ms"].get<double>(), 0.0);
    const std::string method = row["method"];
    if (method.starts_with("stack-gl-bricks-")) {
      ++bricked;  // the default setting through bricks of half the volume's side
      brickedDvr = rmse;
      EXPECT_EQ(method, "stack-gl-bricks-13");
    } else if (method == "stack-gl") {
      if (row["mode"] == "dvr" && row["classification"] == "post" && row["shading"] == false)
        plainDvr = rmse;
      ++stack;
      if (row["mode"] == "dvr") {
        EXPECT_LE(rmse, 0.02) << row.dump();
      }
    } else {
      ++cpu;
    }
  }
  EXPECT_EQ(stack, 7);  // 4 DVR (pre/post × shading) + MIP, MinIP, additive
  EXPECT_EQ(cpu, 7);
  EXPECT_EQ(bricked, 1);
  EXPECT_NEAR(brickedDvr, plainDvr, 1e-3) << "bricks draw what one texture draws";
}

TEST(GlCli, BenchRenderRejectsBadArguments) {
  // Bad sizes and an unreadable explicit CT exit 2 with one "depthcue:" line naming the problem.
  auto r = runCommand(std::string(DEPTHCUE_EXE) + " bench render --size 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("depthcue: --size"), std::string::npos) << r.err;
  r = runCommand(std::string(DEPTHCUE_EXE) +
                 " bench render --size 16 --phantom-size 8 --ct /nonexistent/ct.nrrd --quick");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/nonexistent/ct.nrrd"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dc
