// The tidy CSV: one header, one row per trial, fields with commas, quotes or newlines quoted,
// numbers that read back exactly.
#include "study/data/trial_csv.h"

#include <sstream>

#include <gtest/gtest.h>

namespace dc::study {
namespace {

TEST(TrialCsv, QuotesOnlyWhatNeedsIt) {
  // RFC 4180: quotes doubled inside a quoted field; plain fields untouched.
  EXPECT_EQ(csvField("P01"), "P01");
  EXPECT_EQ(csvField("a,b"), "\"a,b\"");
  EXPECT_EQ(csvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csvField("x\ny"), "\"x\ny\"");
  EXPECT_EQ(csvField(" lead"), "\" lead\"");
  EXPECT_EQ(csvField("semi;colon/ü"), "semi;colon/ü");
}

TEST(TrialCsv, RowsMatchTheHeader) {
  // Every row has as many fields as the header, numbers round-trip to the same double.
  TrialRecord t;
  t.participantId = "O'Neil, \"J\"";
  t.sessionId = 3;
  t.system = "xray";
  t.cue = "stereo_motion";
  t.trialIndex = 5;
  t.isPractice = true;
  t.target = {0.1, 0.2, 0.3};
  t.placed = {1.0 / 3.0, 0.2, 0.30000000000000004};
  t.distance = 0.1234567890123456789;
  t.timeS = 54.25;
  t.source = "scripted";
  t.completedAt = "2026-12-12T10:00:00.000Z";
  t.targetCue = "highlight";
  t.technique = "region";
  t.techniqueParams = R"({"r0":0.25,"a0":0.25})";
  t.dataset = "head";
  t.feature = "nasion";
  t.timedOut = true;
  t.frameCount = 120;
  t.droppedFrames = 2;
  t.screenWidthMm = 520;
  t.viewingDistanceMm = 700;
  t.parallaxBudgetDeg = 1.5;
  t.stereoOutput = "anaglyph";
  t.station = "north";
  t.eyeSeparationMm = 63.5;
  t.renderer = "raycast";
  std::ostringstream out;
  const TrialRecord rows[] = {t};
  writeTrialCsv(out, rows);
  const std::string s = out.str();
  const auto nl = s.find('\n');
  const std::string header = s.substr(0, nl);
  EXPECT_EQ(header.rfind("participant_id,session_id,system,cue,trial_index,is_practice,", 0), 0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 30);
  // The columns of before schema 6 keep their places; the rest an analysis needs follow.
  EXPECT_NE(header.find(",completed_at,target_cue,technique,technique_params,"), std::string::npos)
      << header;
  EXPECT_TRUE(header.ends_with(
      ",technique_params,dataset,feature,timed_out,frame_count,dropped_frames,screen_width_mm,"
      "viewing_distance_mm,parallax_budget_deg,stereo_output,station,eye_separation_mm,renderer"))
      << header;
  const std::string row = s.substr(nl + 1);
  EXPECT_EQ(row.rfind("\"O'Neil, \"\"J\"\"\",3,xray,stereo_motion,5,1,", 0), 0u) << row;
  EXPECT_NE(row.find(",0.3333333333333333,"), std::string::npos) << row;
  EXPECT_NE(row.find(",0.30000000000000004,"), std::string::npos) << row;
  EXPECT_NE(row.find(",54.25,scripted,"), std::string::npos) << row;
  EXPECT_EQ(std::stod(row.substr(row.find(",0.1234") + 1)), t.distance);
  EXPECT_TRUE(row.ends_with(
      ",2026-12-12T10:00:00.000Z,highlight,region,\"{\"\"r0\"\":0.25,\"\"a0\"\":0.25}\","
      "head,nasion,1,120,2,520,700,1.5,anaglyph,north,63.5,raycast\n"))
      << row;
  // A trial without frame timing leaves its frame columns empty, not 0.
  t.frameCount.reset();
  t.droppedFrames.reset();
  // ... and one without a stereo image (or an X-ray one) its eye separation and renderer.
  t.eyeSeparationMm.reset();
  t.renderer.clear();
  std::ostringstream none;
  const TrialRecord bare[] = {t};
  writeTrialCsv(none, bare);
  EXPECT_NE(none.str().find(",nasion,1,,,520,"), std::string::npos) << none.str();
  EXPECT_TRUE(none.str().ends_with(",anaglyph,north,,\n")) << none.str();
}

}  // namespace
}  // namespace dc::study
