#include "viewer/motion_cue.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace dc::viewer {
namespace {

// Rocking follows A·sin(2πt/T): its velocity is the cosine profile (numerical derivative),
// fastest through the centre and zero at the turning points.
TEST(MotionCue, RockingHasCosineVelocity) {
  const double a = 12, period = 3;
  for (double t : {0.0, 0.3, 0.75, 1.2, 2.9}) {
    const double h = 1e-6;
    const double numeric =
        (rockingAngleDeg(t + h, a, period) - rockingAngleDeg(t - h, a, period)) / (2 * h);
    EXPECT_NEAR(numeric, rockingVelocityDegPerS(t, a, period), 1e-5);
    EXPECT_NEAR(rockingVelocityDegPerS(t, a, period),
                a * 2 * std::numbers::pi / period * std::cos(2 * std::numbers::pi * t / period),
                1e-12);
  }
  EXPECT_NEAR(rockingAngleDeg(0.75, a, period), a, 1e-12);
  EXPECT_NEAR(rockingVelocityDegPerS(0.75, a, period), 0.0, 1e-12);
}

// A rocking period of 60 frames holds 31 distinct angles (each twice but the turning points,
// and 0 three times: frames 0 and 30): every repeat points at its first frame; a continuous
// turn repeats none.
TEST(MotionCue, RockingRepeatsEachAngleOnce) {
  MotionParams m;
  m.frames = 60;
  const auto first = firstOfEqualAngles(sequenceAngles(m));
  ASSERT_EQ(first.size(), 60u);
  int distinct = 0;
  for (int i = 0; i < 60; ++i) distinct += first[i] == i ? 1 : 0;
  EXPECT_EQ(distinct, 31);
  EXPECT_EQ(first[30], 0);
  EXPECT_EQ(first[15], 15);
  EXPECT_EQ(first[45], 45);
  for (int k = 1; k < 15; ++k) {
    EXPECT_EQ(first[30 - k], k);
    EXPECT_EQ(first[60 - k], 30 + k);
  }
  m.kind = MotionKind::kContinuous;
  const auto turn = firstOfEqualAngles(sequenceAngles(m));
  for (int i = 0; i < 60; ++i) EXPECT_EQ(turn[i], i);
}

// The precomputed frames sample one period and cycle: frame k is shown from k·T/n on.
TEST(MotionCue, SequenceCycles) {
  MotionParams m;
  m.frames = 60;
  m.periodS = 2;
  const auto angles = sequenceAngles(m);
  ASSERT_EQ(angles.size(), 60u);
  EXPECT_EQ(angles[0], 0.0);
  EXPECT_NEAR(angles[15], m.amplitudeDeg, 1e-12);
  EXPECT_EQ(frameAt(m, 0.0), 0);
  EXPECT_EQ(frameAt(m, 1.0 / 30 + 1e-9), 1);
  EXPECT_EQ(frameAt(m, 2.0 + 1e-9), 0);
  EXPECT_EQ(frameAt(m, -0.001), 59);
  m.kind = MotionKind::kContinuous;
  EXPECT_NEAR(motionAngleDeg(m, 0.5), 90.0, 1e-12);
  m.kind = MotionKind::kInteractive;
  EXPECT_TRUE(sequenceAngles(m).empty());
  EXPECT_EQ(motionAngleDeg(m, 0.5, 33.0), 33.0);
}

// Bad motion parameters are usage errors; names parse.
TEST(MotionCue, Validation) {
  MotionParams m;
  EXPECT_TRUE(validate(m));
  m.amplitudeDeg = 0;
  EXPECT_FALSE(validate(m));
  m.amplitudeDeg = 10;
  m.frames = 1;
  EXPECT_FALSE(validate(m));
  m.frames = 60;
  m.periodS = 0;
  EXPECT_FALSE(validate(m));
  EXPECT_EQ(parseCue("stereo_motion"), Cue::kStereoMotion);
  EXPECT_FALSE(parseCue("stereo-motion"));
  EXPECT_EQ(parseMotionKind("continuous"), MotionKind::kContinuous);
  EXPECT_FALSE(needsSecondEye(Cue::kMotion));
  EXPECT_FALSE(needsSequence(Cue::kStereo));
}

}  // namespace
}  // namespace dc::viewer
