// depthcue stats anova|pearson and bench stats driven as a user would: JSON keys, numbers,
// and bad CSVs exiting 2 with file:line.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/run_command.h"
#include "volume/base/format.h"

namespace dc {
namespace {

namespace fs = std::filesystem;

class StatsCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("dc_stats_cli_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  static CommandResult run(const std::string& args) {
    return runCommand(std::string(DEPTHCUE_EXE) + " " + args);
  }
  fs::path dir_;
};

const char* kTwoGroups = "cue,value\nA,1\nA,2\nA,3\nB,4\nB,5\nB,6\n";

TEST_F(StatsCli, AnovaJsonHasDesignKeys) {
  // The JSON carries exactly DESIGN.md's keys with the right numbers: F = 13.5 on 1 and 4 df.
  const std::string f = write("two.csv", kTwoGroups);
  auto r = run("stats anova --csv " + f + " --group cue --value value --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k :
       {"F", "df_between", "df_within", "p", "ss_between", "ss_within", "eta_squared", "p_bound"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["F"].get<double>(), 13.5);
  EXPECT_EQ(j["df_between"].get<double>(), 1.0);
  EXPECT_EQ(j["df_within"].get<double>(), 4.0);
  EXPECT_NEAR(j["p"].get<double>(), 0.02131164112875672, 1e-14);
  EXPECT_DOUBLE_EQ(j["ss_between"].get<double>(), 13.5);
  EXPECT_TRUE(j["p_bound"].is_null());
  EXPECT_FALSE(j.contains("epsilon_gg"));
}

TEST_F(StatsCli, AnovaTextOutput) {
  // Without --json a readable summary names F with its degrees of freedom.
  auto r = run("stats anova --csv " + write("t.csv", kTwoGroups) + " --group cue --value value");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("F(1, 4) = 13.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Tukey HSD"), std::string::npos);
}

TEST_F(StatsCli, RepeatedMeasuresWithSubject) {
  // --subject adds the within-subject fields: RM F, GG/HF epsilons and corrected p, Mauchly.
  std::string csv = "subject,cue,value\n";
  const double v[5][3] = {{10, 12, 15}, {8, 9, 14}, {11, 15, 14}, {9, 11, 17}, {12, 12, 13}};
  for (int s = 0; s < 5; ++s)
    for (int c = 0; c < 3; ++c) csv += strf("s%d,c%d,%g\n", s, c, v[s][c]);
  auto r = run("stats anova --csv " + write("rm.csv", csv) +
               " --group cue --value value --subject subject --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"rm_F", "rm_df_conditions", "rm_df_error", "rm_p", "epsilon_gg", "p_gg",
                        "epsilon_hf", "p_hf", "mauchly_w", "mauchly_p", "partial_eta_squared",
                        "generalized_eta_squared", "paired_holm", "paired_bonferroni"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["rm_df_conditions"].get<double>(), 2.0);
  EXPECT_EQ(j["rm_df_error"].get<double>(), 8.0);
  EXPECT_GE(j["p_gg"].get<double>(), j["rm_p"].get<double>());
  EXPECT_EQ(j["paired_holm"].size(), 3u);
}

TEST_F(StatsCli, PearsonJson) {
  // stats pearson prints r, n, t, df and p (plus the bound and CI).
  auto r = run("stats pearson --csv " + write("p.csv", "x,y\n1,2\n2,1\n3,4\n4,3\n5,5\n") +
               " --x x --y y --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"r", "n", "t", "df", "p"}) EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_DOUBLE_EQ(j["r"].get<double>(), 0.8);
  EXPECT_EQ(j["n"].get<int>(), 5);
  EXPECT_EQ(j["df"].get<double>(), 3.0);
  EXPECT_NEAR(j["p"].get<double>(), 0.10408803866182785, 1e-14);
}

TEST_F(StatsCli, BadCsvExitsTwoWithFileAndLine) {
  // Malformed input gives exit 2 and one line "depthcue: FILE:LINE: problem".
  struct Case {
    const char* name;
    const char* text;
    const char* expect;  // after the file name
  } cases[] = {
      {"nonnum.csv", "cue,value\nA,1\nB,x2\n", ":3: column 'value': 'x2' is not a number"},
      {"ragged.csv", "cue,value\nA,1\nB\n", ":3: row has 1 fields but the header has 2"},
      {"quote.csv", "cue,value\nA,1\n\"B,2\n", ":3: quoted field is never closed"},
      {"nan.csv", "cue,value\nA,1\nA,2\nB,nan\nB,3\n",
       ":4: column 'value': value 'nan' is not finite"},
      {"inf.csv", "cue,value\nA,1\nA,-inf\nB,2\nB,3\n",
       ":3: column 'value': value '-inf' is not finite"},
      {"nocol.csv", "cue,val\nA,1\n", ":1: no column 'value' (columns: cue, val)"},
      {"huge.csv", "cue,value\nA,1\nA,2\nB,1e400\nB,3\n",
       ":4: column 'value': value '1e400' is beyond the range of a double (+-1.8e308)"},
      {"nhuge.csv", "cue,value\nA,-1e400\nA,2\nB,1\nB,3\n",
       ":2: column 'value': value '-1e400' is beyond the range of a double (+-1.8e308)"},
  };
  for (const auto& c : cases) {
    const std::string f = write(c.name, c.text);
    auto r = run("stats anova --csv " + f + " --group cue --value value");
    EXPECT_EQ(r.status, 2) << c.name;
    EXPECT_EQ(r.err, "depthcue: " + f + c.expect + "\n") << c.name;
    EXPECT_TRUE(r.out.empty()) << c.name;
  }
}

TEST_F(StatsCli, DegenerateDataExitsTwoWithReason) {
  // A single group, singleton groups, a missing file, and n < 3 for r: exit 2 naming the file.
  const std::string one = write("one.csv", "cue,value\nA,1\nA,2\n");
  auto r = run("stats anova --csv " + one + " --group cue --value value");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "depthcue: " + one + ": ANOVA needs at least two groups, got 1\n");
  const std::string singles = write("s.csv", "cue,value\nA,1\nB,2\n");
  r = run("stats anova --csv " + singles + " --group cue --value value");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("single value"), std::string::npos);
  r = run("stats anova --csv " + (dir_ / "missing.csv").string() + " --group g --value v");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("missing.csv: file does not exist"), std::string::npos);
  const std::string two = write("two_rows.csv", "x,y\n1,2\n3,4\n");
  r = run("stats pearson --csv " + two + " --x x --y y");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("at least 3 pairs"), std::string::npos);
  r = run("stats anova --csv " + one);
  EXPECT_EQ(r.status, 2);  // missing required options: usage error
  const std::string gap = write("gap.csv", "s,g,v\na,X,1\na,Y,2\nb,X,3\n");
  r = run("stats anova --csv " + gap + " --group g --value v --subject s");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(gap + ": subject 'b' has no value for 'Y'"), std::string::npos) << r.err;
}

TEST_F(StatsCli, AllEqualAndPerfectCases) {
  // All values equal: F and p are null (documented NaN) with a note; r = 1: p_bound is set.
  auto r = run("stats anova --csv " + write("eq.csv", "g,v\nA,2\nA,2\nB,2\nB,2\n") +
               " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["F"].is_null());
  EXPECT_TRUE(j["p"].is_null());
  EXPECT_FALSE(j["note"].get<std::string>().empty());
  r = run("stats pearson --csv " + write("r1.csv", "x,y\n1,3\n2,5\n3,7\n4,9\n") +
          " --x x --y y --json");
  ASSERT_EQ(r.status, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["r"].get<double>(), 1.0);
  EXPECT_EQ(j["t"], "inf");  // JSON has no inf: the string, so it differs from NaN's null
  EXPECT_EQ(j["p_bound"].get<double>(), 1e-300);
}

TEST_F(StatsCli, UnderflowingPReportsBound) {
  // An F so large that p underflows: p is 0 only together with p_bound = 1e-300.
  std::string csv = "g,v\n";
  for (int i = 0; i < 300; ++i)
    for (int g = 0; g < 3; ++g) csv += strf("g%d,%d.00000000%d\n", g, g, i % 7);
  auto r = run("stats anova --csv " + write("big.csv", csv) + " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["F"].get<double>(), 1e15);
  EXPECT_EQ(j["p"].get<double>(), 0.0);
  EXPECT_EQ(j["p_bound"].get<double>(), 1e-300);
  r = run("stats anova --csv " + (dir_ / "big.csv").string() + " --group g --value v");
  EXPECT_NE(r.out.find("p < 1e-300"), std::string::npos) << r.out;
}

TEST_F(StatsCli, NistSmLs09ThroughTheCommandLine) {
  // SmLs09 (13 constant digits) converted to CSV: the command's F has >= 10 correct digits.
  const std::string src = std::string(DEPTHCUE_SHARED_DIR) + "/data/nist_anova/SmLs09.dat";
  if (!fs::exists(src)) GTEST_SKIP() << "no ../shared/data/nist_anova/SmLs09.dat";
  std::ifstream in(src);
  std::string line, csv = "treatment,response\n";
  double certified = 0.0;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind("Between Treatment", 0) == 0)  // certified F: the line's last number
      certified = std::stod(line.substr(line.find_last_of(' ') + 1));
    if (n < 61) continue;
    std::istringstream ss(line);
    std::string t, v;
    if (ss >> t >> v) csv += t + "," + v + "\n";
  }
  auto r = run("stats anova --csv " + write("smls09.csv", csv) +
               " --group treatment --value response --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_GT(certified, 0.0);
  const double f = j["F"].get<double>();
  EXPECT_GE(-std::log10(std::fabs(f - certified) / certified), 10.0) << f;
}

TEST_F(StatsCli, ExtremeButFiniteValuesAndLongDecimals) {
  // 1e308 and -1.5e308 are analysed, not refused; a 37-digit decimal is a number; F = inf
  // (constant groups) is "inf" in JSON and the F of values near the maximum is the unit one.
  auto r = run("stats anova --csv " +
               write("max.csv", "g,v\nA,1e308\nA,0.9e308\nB,-1.5e308\nB,-1.4e308\n") +
               " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto big = nlohmann::json::parse(r.out);
  r = run("stats anova --csv " + write("unit.csv", "g,v\nA,1\nA,0.9\nB,-1.5\nB,-1.4\n") +
          " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto unit = nlohmann::json::parse(r.out);
  EXPECT_NEAR(big["F"].get<double>(), unit["F"].get<double>(), 1e-12 * unit["F"].get<double>());
  r = run("stats anova --csv " +
          write("long.csv", "g,v\nA,1234567890123456789012345678901234567\nA,2\nB,3\nB,4.5\n") +
          " --group g --value v");
  EXPECT_EQ(r.status, 0) << r.err;
  r = run("stats anova --csv " + write("flat.csv", "g,v\nA,1\nA,1\nB,2\nB,2\n") +
          " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["F"], "inf");
}

TEST_F(StatsCli, LabelsThatAreNotUtf8) {
  // A Latin-1 group label with --json: exit 0 and valid JSON, the bad byte as U+FFFD (the
  // text form prints the label's bytes as they are).
  const std::string f = write("latin1.csv", "g,v\ncaf\xE9,1\ncaf\xE9,2\nB,3\nB,5\n");
  auto r = run("stats anova --csv " + f + " --group g --value v --json");
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["groups"][0]["name"], "caf\xEF\xBF\xBD");
  r = run("stats anova --csv " + f + " --group g --value v");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("caf\xE9: n = 2"), std::string::npos);
}

TEST_F(StatsCli, BenchStatsAnyTrialCount) {
  // --trials 100, 101, 110 and 119 (an incomplete last participant before) run to the end.
  for (int n : {100, 101, 110, 119}) {
    auto r = run("bench stats --json --data " + (dir_ / "none").string() + " --trials " +
                 std::to_string(n));
    ASSERT_EQ(r.status, 0) << n << r.err;
    auto j = nlohmann::json::parse(r.out);
    bool saw = false;
    for (const auto& row : j) saw = saw || row["case"] == std::to_string(n) + " trials";
    EXPECT_TRUE(saw) << n;
  }
}

TEST_F(StatsCli, BenchStatsJson) {
  // bench stats reports digits beside time; with the shared data every NIST F has >= 10.
  const std::string data = std::string(DEPTHCUE_SHARED_DIR) + "/data";
  auto r = run("bench stats --trials 3000 --json --data " + data);
  ASSERT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  ASSERT_FALSE(j.empty());
  bool sawTrials = false;
  for (const auto& row : j) {
    EXPECT_TRUE(row.contains("median_ms"));
    if (row["statistic"] == "F" && fs::exists(data)) {
      EXPECT_GE(row["digits"].get<double>(), 10.0) << row["case"];
    }
    if (row["case"] == "3000 trials") sawTrials = true;
  }
  EXPECT_TRUE(sawTrials);
}

// kData of study/data/anova_two_way_test.cpp as a tidy CSV, with a second station's rows
// that --where leaves out.
std::string twoWayCsv() {
  const double y[7][6] = {
      {12.1, 14.3, 15.2, 11.0, 13.9, 18.4}, {10.4, 13.1, 13.8, 10.2, 12.5, 15.9},
      {13.3, 15.0, 17.9, 12.4, 14.1, 19.6}, {9.8, 12.2, 12.0, 9.1, 12.8, 14.0},
      {11.5, 13.9, 16.6, 11.8, 13.0, 17.7}, {12.9, 14.8, 15.1, 12.0, 15.2, 18.9},
      {10.9, 12.7, 14.4, 10.0, 11.9, 16.3}};
  const char* systems[] = {"xray", "volume"};
  const char* cues[] = {"stereo", "motion", "stereo_motion"};
  std::string csv = "station,participant,system,cue,error\n";
  for (int i = 0; i < 7; ++i)
    for (int k = 0; k < 6; ++k) {
      csv += strf("a,p%d,%s,%s,%.1f\n", i + 1, systems[k / 3], cues[k % 3], y[i][k]);
      csv += strf("b,q%d,%s,%s,99\n", i + 1, systems[k / 3], cues[k % 3]);
    }
  return csv;
}

TEST_F(StatsCli, TwoWayRepeatedMeasuresWithWhere) {
  // --within system,cue --subject gives the two-way RM ANOVA of the selected rows (the
  // values the library test checks against a classical computation), in JSON and in text,
  // where the two-level factor's sphericity reads "not applicable".
  const std::string csv = write("two_way.csv", twoWayCsv());
  const std::string args = "stats anova --csv " + csv +
                           " --within system,cue --subject participant --value error "
                           "--where station=a";
  auto r = run(args + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["subjects"], 7);
  ASSERT_EQ(j["effects"].size(), 3u);
  EXPECT_EQ(j["effects"][0]["effect"], "system");
  EXPECT_NEAR(j["effects"][0]["F"].get<double>(), 7.9807626245276975, 1e-9);
  EXPECT_FALSE(j["effects"][0]["sphericity_applicable"].get<bool>());
  EXPECT_EQ(j["effects"][1]["effect"], "cue");
  EXPECT_NEAR(j["effects"][1]["F"].get<double>(), 106.48295368452946, 1e-7);
  EXPECT_NEAR(j["effects"][1]["epsilon_gg"].get<double>(), 0.5239512220463406, 1e-10);
  EXPECT_EQ(j["effects"][2]["effect"], "system x cue");
  EXPECT_NEAR(j["effects"][2]["F"].get<double>(), 34.592034445638376, 1e-7);
  auto text = run(args);
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.out.find("system: F(1, 6) = 7.98076"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("sphericity: not applicable (two levels)"), std::string::npos);
  EXPECT_EQ(text.out.find("nan"), std::string::npos) << text.out;
  // Without --where the second station's subjects (all 99) join: a different answer.
  auto all = run("stats anova --csv " + csv +
                 " --within system,cue --subject participant --value error --json");
  ASSERT_EQ(all.status, 0) << all.err;
  EXPECT_EQ(nlohmann::json::parse(all.out)["subjects"], 14);
}

TEST_F(StatsCli, WhereAndWithinMistakesAreOneLine) {
  // Bad filters and designs exit 2 with one line naming the option or the file.
  const std::string csv = write("two_way.csv", twoWayCsv());
  const std::string base = "stats anova --csv " + csv + " --value error ";
  const std::pair<std::string, std::string> cases[] = {
      {base + "--group cue --where station", "expected COLUMN=VALUE"},
      {base + "--group cue --where station=z", "no rows match --where station=z"},
      {base + "--group cue --where room=1", "no column 'room'"},
      {base + "--within system,cue", "--within needs --subject"},
      {base + "--within system,system --subject participant", "twice"},
      {base + "--within system,cue --subject participant --where cue=motion", "one level"},
      {base, "--group or --within is required"},
      {"stats pearson --csv " + csv + " --x error --y error --where station=", "no rows match"}};
  for (const auto& [args, expected] : cases) {
    auto r = run(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\n" << r.err;
  }
}

TEST_F(StatsCli, TwoConditionRepeatedMeasuresSaysSphericityIsNotApplicable) {
  // With two conditions the one-factor output says sphericity does not apply, never
  // "chi^2(nan) = nan".
  std::string csv = "s,cue,v\n";
  for (int i = 0; i < 5; ++i) csv += strf("s%d,A,%d\ns%d,B,%d\n", i, i, i, i * i + 3);
  auto r = run("stats anova --csv " + write("two.csv", csv) + " --group cue --value v --subject s");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sphericity: not applicable (two conditions)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace dc
