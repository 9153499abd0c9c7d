// The study summary and its tables: seed 004 Table 4/5 layout, ordering, and edge cases.
#include "study/data/study_summary.h"

#include <gtest/gtest.h>

#include "study/data/study_test_data.h"
#include "study/data/tables.h"

namespace dc::study {
namespace {

TEST(StudySummary, CellsInSeedOrderWithoutPractice) {
  // Cells run X-ray then volume, cues Stereo & Motion, Motion, Stereo; practice trials are out.
  auto trials = test::syntheticTrials(4, 4);
  auto s = summarizeTrials(trials);
  ASSERT_EQ(s.cells.size(), 6u);
  EXPECT_EQ(s.cells[0].system, "xray");
  EXPECT_EQ(s.cells[0].cue, "stereo_motion");
  EXPECT_EQ(s.cells[2].cue, "stereo");
  EXPECT_EQ(s.cells[3].system, "volume");
  EXPECT_EQ(s.practiceExcluded, 4u * 6u);
  EXPECT_EQ(s.cells[0].distance.size(), 4u * 3u);
  ASSERT_TRUE(s.cells[0].correlation);
  ASSERT_EQ(s.anovas.size(), 4u);
  ASSERT_TRUE(s.anovas[0].report);
  EXPECT_EQ(s.anovas[0].report->oneWay.dfBetween, 2.0);
  EXPECT_EQ(s.anovas[0].report->oneWay.dfWithin, 36.0 - 3.0);
  ASSERT_TRUE(s.anovas[0].report->repeated);  // every participant did every cue
  EXPECT_EQ(s.anovas[0].report->repeated->subjects, 4u);
  EXPECT_EQ(s.anovas[0].report->groupNames[0], "stereo_motion");
}

TEST(StudySummary, IncompleteParticipantFallsBackToOneWay) {
  // A participant missing a cue: repeated measures are skipped with a note, one-way still runs.
  auto trials = test::syntheticTrials(3, 3);
  std::erase_if(trials, [](const TrialRecord& t) {
    return t.participantId == "P3" && t.cue == "motion" && t.system == "xray";
  });
  auto s = summarizeTrials(trials);
  ASSERT_TRUE(s.anovas[0].report);
  EXPECT_FALSE(s.anovas[0].report->repeated);
  EXPECT_NE(s.anovas[0].skipped.find("P3"), std::string::npos);
}

TEST(StudySummary, SmallCellsExplainMissingCorrelation) {
  // A cell with fewer than 3 trials has no r; the table says why instead of printing a number.
  auto trials = test::syntheticTrials(1, 3);  // 2 non-practice trials per cell
  auto s = summarizeTrials(trials);
  EXPECT_FALSE(s.cells[0].correlation);
  EXPECT_NE(s.cells[0].correlationSkipped.find("at least 3"), std::string::npos);
  const std::string t5 = table5Markdown(s);
  EXPECT_NE(t5.find("n/a"), std::string::npos);
  EXPECT_NE(t5.find("no correlation"), std::string::npos);
}

TEST(Tables, Table4LayoutAndDigits) {
  // Table 4 shows distance with 5 decimals, time with 2, the system once per block.
  std::vector<TrialRecord> trials;
  for (int i = 0; i < 4; ++i) {
    TrialRecord r;
    r.participantId = "P1";
    r.system = "xray";
    r.cue = "motion";
    r.distance = 0.04 + 0.001 * i;
    r.timeS = 70 + i;
    trials.push_back(r);
  }
  trials.push_back(trials[0]);
  trials.back().cue = "stereo";
  auto s = summarizeTrials(trials);
  const std::string md = table4Markdown(s);
  EXPECT_NE(md.find("| X-ray | Motion Only | 4 | 0.04150 |"), std::string::npos) << md;
  EXPECT_NE(md.find("|  | Stereo Only | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("71.50"), std::string::npos);
  const std::string tex = table4Latex(s);
  EXPECT_NE(tex.find("\\begin{tabular}"), std::string::npos);
  // The system names its block; accuracy in thousandths keeps the five decimals.
  EXPECT_NE(tex.find("\\textit{X-ray}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\nM & 4 & 41.50 & "), std::string::npos) << tex;
  EXPECT_EQ(tex.find("–"), std::string::npos);  // en dash written as -- in LaTeX
}

TEST(Tables, LatexEscapesSpecials) {
  // Characters special to LaTeX are escaped in labels.
  EXPECT_EQ(latexEscape("Stereo & Motion_1 50%"), "Stereo \\& Motion\\_1 50\\%");
  EXPECT_EQ(latexEscape("a\\b"), "a\\textbackslash{}b");
}

TEST(Tables, Table5MarksSignificance) {
  // A strong correlation is marked y, its p printed; the LaTeX table has the same rows.
  std::vector<TrialRecord> trials;
  for (int i = 0; i < 10; ++i) {
    TrialRecord r;
    r.participantId = "P1";
    r.system = "volume";
    r.cue = "stereo";
    r.timeS = 40 + i;
    r.distance = 0.1 - 0.005 * i + (i % 2) * 0.001;
    trials.push_back(r);
  }
  auto s = summarizeTrials(trials);
  const std::string md = table5Markdown(s);
  EXPECT_NE(md.find("| Volume | Stereo Only | 10 | -0.99"), std::string::npos) << md;
  EXPECT_NE(md.find("| y |"), std::string::npos);
  const std::string tex = table5Latex(s);
  EXPECT_NE(tex.find("\\textit{Volume}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\nS & 10 & -0.99"), std::string::npos) << tex;
}

}  // namespace
}  // namespace dc::study
