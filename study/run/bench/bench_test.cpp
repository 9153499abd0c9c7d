#include "study/run/bench/bench.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dc::study::cli::bench {
namespace {

TEST(BenchMedian, EvenCountsAverageTheMiddlePairOddCountsTakeTheMiddle) {
  // median() is the statistical median, whatever the input order; none gives 0.
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(median({}), 0.0);
}

TEST(BenchMedian, UpperMedianTakesTheUpperOfTheMiddlePair) {
  // upperMedian() is the sorted value at n/2, as the raycast, stereo, drr and stats tables report.
  EXPECT_DOUBLE_EQ(upperMedian({4, 1, 3, 2}), 3.0);
  EXPECT_DOUBLE_EQ(upperMedian({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(upperMedian({}), 0.0);
}

TEST(ViewerBenchTable, RowsShowDashesForCasesWithoutTotalRatioOrRate) {
  // A row's missing columns print as "-" and the title names the bench and the machine.
  ViewerBenchResult r;
  r.name = "xray-view";
  r.ratioLabel = "x 1 DRR";
  r.machine = "softpipe";
  r.parallax = "pair 0 / 4";
  r.rows.push_back({"radiograph", 1.5, 0, 1.0, 0, "RMSE 0"});
  r.peakRssMb = 12;
  const std::string t = formatTable(r);
  EXPECT_EQ(t.rfind("bench xray-view -- softpipe\npair 0 / 4\n", 0), 0u) << t;
  EXPECT_NE(t.find("x 1 DRR"), std::string::npos) << t;
  EXPECT_NE(t.find("        1.50           -    1.00        -  RMSE 0\n"), std::string::npos) << t;
  EXPECT_NE(t.find("peak memory 12 MB\n"), std::string::npos) << t;
}

TEST(ViewerBenchJson, ChecksAreNumbersBesideTheErrorTextAndStayOutOfTheTable) {
  // A row's checks reach the JSON as numbers by name next to its error text; a row without
  // checks has no "checks" key, and the table reads the same with or without them.
  ViewerBenchResult r;
  r.rows.push_back({"present",
                    2.0,
                    40.0,
                    0,
                    50.0,
                    "cursor drawn 0.010 px",
                    {{"cursor_px_from_projection", 0.01}, {"cursor_frames_checked", 3}}});
  r.rows.push_back({"compose", 1.0, 0, 0, 0, "once per trial"});
  const auto j = nlohmann::json::parse(formatJson(r));
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(j["rows"][0]["error"], "cursor drawn 0.010 px");
  EXPECT_DOUBLE_EQ(j["rows"][0]["checks"]["cursor_px_from_projection"].get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(j["rows"][0]["checks"]["cursor_frames_checked"].get<double>(), 3.0);
  EXPECT_EQ(j["rows"][0]["checks"].size(), 2u);
  EXPECT_FALSE(j["rows"][1].contains("checks")) << j["rows"][1].dump();
  ViewerBenchResult bare = r;
  bare.rows[0].checks.clear();
  EXPECT_EQ(formatTable(r), formatTable(bare));
}

}  // namespace
}  // namespace dc::study::cli::bench
