// exportStudy writes every file a paper needs, and they read back.
#include "study/run/study_export.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "study/data/csv.h"
#include "study/data/study_test_data.h"
#include "study/data/two_way_analysis.h"
#include "volume/image.h"

namespace dc::study {
using namespace dc::volume;
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(StudyExport, WritesAllFiles) {
  // CSV (one row per trial), Tables 4/5 in Markdown and LaTeX, ANOVA JSON/text and the two
  // box plots in PNG and SVG; the CSV, JSON and PNG read back.
  const fs::path dir = fs::temp_directory_path() / ("dc_export_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto trials = test::syntheticTrials(4, 4);
  auto ok = exportStudy(trials, dir.string());
  ASSERT_TRUE(ok) << ok.error().str();
  for (const char* f : {"trials.csv", "table4.md", "table4.tex", "table5.md", "table5.tex",
                        "anova.json", "anova.txt", "accuracy_boxplot.svg", "accuracy_boxplot.png",
                        "time_boxplot.svg", "time_boxplot.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  auto csv = readCsv((dir / "trials.csv").string());
  ASSERT_TRUE(csv) << csv.error().str();
  EXPECT_EQ(csv->rows(), trials.size());
  EXPECT_EQ(csv->header().size(), 31u);
  EXPECT_EQ(csv->header()[16], "target_cue");
  EXPECT_EQ(csv->header()[18], "technique_params");
  EXPECT_EQ(csv->header()[19], "dataset");
  EXPECT_EQ(csv->header()[28], "station");
  EXPECT_EQ(csv->header().back(), "renderer");
  auto j = nlohmann::json::parse(slurp(dir / "anova.json"));
  ASSERT_EQ(j["anovas"].size(), 4u);
  EXPECT_EQ(j["anovas"][0]["anova"]["df_between"], 2.0);
  EXPECT_TRUE(j["anovas"][0]["anova"].contains("epsilon_gg"));
  EXPECT_EQ(j["cells"].size(), 6u);
  auto png = readImage((dir / "time_boxplot.png").string());
  ASSERT_TRUE(png) << png.error().str();
  EXPECT_EQ(png->width, 900);
  EXPECT_EQ(png->channels, 3);
  EXPECT_NE(slurp(dir / "table4.md").find("Stereo & Motion"), std::string::npos);
  EXPECT_NE(slurp(dir / "anova.txt").find("Greenhouse-Geisser"), std::string::npos);
  fs::remove_all(dir);
}

TEST(StudyExport, SystemByCueTwoWayAnovaMatchesTheCommandLineAnalysis) {
  // anova.json and anova.txt carry the system x cue two-way repeated-measures ANOVA of
  // accuracy and time over the counted trials, equal to `stats anova --within system,cue`
  // on trials.csv without the practice rows.
  const fs::path dir = fs::temp_directory_path() / ("dc_export2_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto trials = test::syntheticTrials(5, 4);
  ASSERT_TRUE(exportStudy(trials, dir.string()));
  auto j = nlohmann::json::parse(slurp(dir / "anova.json"));
  ASSERT_EQ(j["system_by_cue"].size(), 2u);
  const auto& accuracy = j["system_by_cue"][0];
  EXPECT_EQ(accuracy["metric"], "accuracy");
  ASSERT_FALSE(accuracy["anova"].is_null()) << accuracy["note"];
  ASSERT_EQ(accuracy["anova"]["effects"].size(), 3u);
  EXPECT_EQ(accuracy["anova"]["effects"][2]["effect"], "system x cue");
  auto csv = readCsv((dir / "trials.csv").string());
  ASSERT_TRUE(csv);
  const std::vector<RowFilter> counted = {{"is_practice", "0"}};
  auto table = csv->where(counted);
  ASSERT_TRUE(table) << table.error().str();
  auto direct = twoWayFromCsv(*table, "system", "cue", "participant_id", "distance");
  ASSERT_TRUE(direct) << direct.error().str();
  for (std::size_t e = 0; e < 3; ++e) {
    const double f = accuracy["anova"]["effects"][e]["F"].get<double>();
    EXPECT_NEAR(f, direct->anova.effects[e].f, 1e-12 * std::fabs(f)) << e;
  }
  EXPECT_NE(slurp(dir / "anova.txt").find("== system x cue, time =="), std::string::npos);
  fs::remove_all(dir);
}

TEST(StudyExport, SourcesAreNeverPooled) {
  std::vector<TrialRecord> all(5);
  for (int i = 0; i < 5; ++i) {
    all[i].source = i < 2 ? "human" : "scripted";
    all[i].trialIndex = i;
  }
  auto mixed = trialsOfSource(all, "");
  ASSERT_FALSE(mixed);
  EXPECT_EQ(mixed.error().exitStatus(), 2);
  EXPECT_NE(mixed.error().message.find("2 human and 3 scripted"), std::string::npos);
  auto human = trialsOfSource(all, "human");
  ASSERT_TRUE(human);
  ASSERT_EQ(human->size(), 2u);
  EXPECT_EQ(human->back().trialIndex, 1);
  EXPECT_EQ(trialsOfSource(all, "scripted")->size(), 3u);
  all.resize(2);  // human only: taken without asking
  EXPECT_EQ(trialsOfSource(all, "")->size(), 2u);
  EXPECT_FALSE(trialsOfSource(all, "robot"));
  EXPECT_TRUE(trialsOfSource({}, "")->empty());
}

TEST(StudyExport, UnwritableFolderIsAnError) {
  // A folder that cannot be created is reported, not a crash.
  auto ok = exportStudy(test::syntheticTrials(1, 2), "/proc/no_such_dir/out");
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().file.find("/proc/no_such_dir"), std::string::npos);
}

}  // namespace
}  // namespace dc::study
