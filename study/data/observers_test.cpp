// Scripted participants: replay files parse with every error listed by line, and replay;
// the simulated observer is deterministic and its errors and times depend on the cue.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/data/cursor_script.h"
#include "study/data/simulated_observer.h"

namespace dc::study {
namespace {

PlannedTrial plannedTrial(int index, StudySystem s, Cue c) {
  return PlannedTrial{index, s, c, false, "d", "f", {0.4, 0.5, 0.6}};
}

TEST(CursorScript, ParsesBlocksAndFeedback) {
  // Two blocks, each ending in a confirm; feedback kept verbatim; aim is relative to target.
  auto s = parseCursorScript(
      "# pilot\nfeedback Stereo was easy; motion \"wobbly\"\n0.5 move 0.1 0.2 0.3\n"
      "1.0 nudge 0 0 0.1\n2 confirm\ntrial\n0.25 aim 0.01 0 0\n0.5 confirm\n",
      "s.txt");
  ASSERT_TRUE(s);
  ASSERT_EQ(s->trials.size(), 2u);
  EXPECT_EQ(s->feedback, "Stereo was easy; motion \"wobbly\"");
  ScriptedObserver o(*s);
  ASSERT_TRUE(o.beginTrial(plannedTrial(1, StudySystem::kXray, Cue::kStereo), {}));
  EXPECT_TRUE(o.actionsUntil(0.2).empty());
  auto a = o.actionsUntil(1.0);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_EQ(a[0].kind, CursorAction::Kind::kMoveTo);
  EXPECT_DOUBLE_EQ(a[0].value[0], 0.41);
  EXPECT_EQ(a[1].kind, CursorAction::Kind::kConfirm);
  EXPECT_TRUE(o.actionsUntil(5.0).empty());
  EXPECT_FALSE(o.beginTrial(plannedTrial(2, StudySystem::kXray, Cue::kStereo), {}));
}

TEST(CursorScript, EveryErrorHasItsLine) {
  // Bad times, unknown actions, wrong arity, non-numbers, out-of-cube moves, time going back
  // and an unconfirmed last block: all reported together.
  auto s = parseCursorScript(
      "x move 0 0 0\n1 jump 0 0 0\n1 move 0 0\n1 move a 0 0\n1 move 2 0 0\n0.5 confirm\n"
      "2 move 0 0 0\n1 move 0 0 0\n",
      "bad.txt");
  ASSERT_FALSE(s);
  std::vector<int> lines;
  for (const auto& e : s.error()) lines.push_back(e.line);
  EXPECT_EQ(lines, (std::vector<int>{1, 2, 3, 4, 5, 6, 8, 8})) << s.error()[0].str();
  EXPECT_EQ(s.error()[0].file, "bad.txt");
}

TEST(CursorScript, NumbersOutsideTheirRangesAreRefusedByLine) {
  // Times past a day, offsets beyond the unit cube, NaN and infinities: each refused at its
  // file:line with the range stated; the ends of the ranges are accepted.
  auto s = parseCursorScript(
      "1e300 move 0 0 0\n0.5 nudge 5 0 0\n0.5 aim 0 -1e300 0\n0.5 move nan 0 0\n"
      "inf confirm\n0.5 move 0 0 1e400\n1 confirm\n",
      "far.txt");
  ASSERT_FALSE(s);
  std::vector<std::string> got;
  for (const auto& e : s.error()) got.push_back(e.str());
  EXPECT_EQ(got, (std::vector<std::string>{
                     "far.txt:1: time 1e+300 s is outside [0, 86400] s",
                     "far.txt:2: nudge offsets are unit-cube lengths in [-1, 1]",
                     "far.txt:3: aim offsets are unit-cube lengths in [-1, 1]",
                     "far.txt:4: \"nan\" is not a finite number",
                     "far.txt:5: expected a time in seconds ≥ 0, \"trial\" or \"feedback\", not "
                     "\"inf\"",
                     "far.txt:6: \"1e400\" is not a finite number",
                 }));
  auto ends = parseCursorScript("0 move 0 1 0\n1 nudge -1 1 0\n86400 aim 1 -1 0\n86400 confirm\n",
                                "ends.txt");
  ASSERT_TRUE(ends) << ends.error()[0].str();
  EXPECT_EQ(ends->trials[0].size(), 4u);
}

TEST(SimulatedObserver, IsDeterministicPerSeedAndTrial) {
  // The same seed and trial give the same actions; another seed does not.
  auto run = [](std::uint64_t seed, int index) {
    SimulatedObserver o(seed);
    EXPECT_TRUE(
        o.beginTrial(plannedTrial(index, StudySystem::kVolume, Cue::kMotion), {0.5, 0.5, 0.5}));
    return o.actionsUntil(1e9);
  };
  const auto a = run(7, 3), b = run(7, 3), c = run(8, 3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].atS, b[i].atS);
    EXPECT_EQ(a[i].value, b[i].value);
  }
  EXPECT_NE(a.back().atS, c.back().atS);
  EXPECT_EQ(a.back().kind, CursorAction::Kind::kConfirm);
}

struct CaseStats {
  double meanDistance = 0, meanDepthError = 0, meanTime = 0;
};

CaseStats simulate(StudySystem sys, Cue cue, int n) {
  CaseStats st;
  for (int i = 0; i < n; ++i) {
    SimulatedObserver o(1000 + i);
    const auto t = plannedTrial(i, sys, cue);
    EXPECT_TRUE(o.beginTrial(t, {0.5, 0.5, 0.5}));
    const auto acts = o.actionsUntil(1e9);
    const auto& placed = acts[acts.size() - 2].value;
    st.meanDistance += std::hypot(placed[0] - t.targetUnit[0], placed[1] - t.targetUnit[1],
                                  placed[2] - t.targetUnit[2]);
    st.meanDepthError += std::abs(placed[2] - t.targetUnit[2]);
    st.meanTime += acts.back().atS;
  }
  st.meanDistance /= n;
  st.meanDepthError /= n;
  st.meanTime /= n;
  return st;
}

TEST(SimulatedObserver, StereoHelpsDepthMostAndBothCuesBest) {
  // Mean depth error: stereo+motion < stereo < motion, in both systems; distances and times
  // lie in the range of seed 004's Table 4 (X-ray less accurate than volume).
  for (StudySystem sys : {StudySystem::kXray, StudySystem::kVolume}) {
    const auto s = simulate(sys, Cue::kStereo, 2000);
    const auto m = simulate(sys, Cue::kMotion, 2000);
    const auto b = simulate(sys, Cue::kStereoMotion, 2000);
    EXPECT_LT(b.meanDepthError, s.meanDepthError);
    EXPECT_LT(s.meanDepthError, m.meanDepthError);
    for (const auto& c : {s, m, b}) {
      EXPECT_GT(c.meanDistance, 0.015);
      EXPECT_LT(c.meanDistance, 0.10);
      EXPECT_GT(c.meanTime, 35.0);
      EXPECT_LT(c.meanTime, 100.0);
    }
  }
  EXPECT_GT(simulate(StudySystem::kXray, Cue::kStereo, 2000).meanDistance,
            simulate(StudySystem::kVolume, Cue::kStereo, 2000).meanDistance);
}

}  // namespace
}  // namespace dc::study
