#include "xray/stereo_plan.h"

#include <cmath>

#include <gtest/gtest.h>

#include "xray/lodox_projection.h"

namespace dc::xray {
namespace {

// Statscan distances with 0.5 mm pixels; a 100 mm box around the centre of rotation.
ScannerGeometry geometry() {
  ScannerGeometry g = ScannerGeometry::statscan();
  return g.binned(8);  // 0.48 mm pixels
}
const BoundingRegion kBox{{-50, -50, 750}, {50, 50, 850}};

TEST(StereoPlan, DegreesBudgetBecomesImagePixels) {
  // β on screen is 2·d·tan(β/2) mm; divided by the pixel size and the zoom.
  ParallaxBudget b;
  b.value = 1.5;
  b.viewingDistanceMm = 700;
  b.screenPixelMm = 0.28;
  b.screenPxPerImagePx = 2;
  EXPECT_NEAR(b.imagePx(), 2 * 700 * std::tan(0.75 * M_PI / 180) / 0.28 / 2, 1e-12);
  b.kind = ParallaxBudget::Kind::kImagePx;
  b.value = 12;
  EXPECT_EQ(b.imagePx(), 12);
}

TEST(StereoPlan, SecondAngleMeetsTheBudgetExactly) {
  // The planned angle's largest parallax equals the target, and just before it falls short.
  ParallaxBudget b{ParallaxBudget::Kind::kImagePx, 20.0};
  auto plan = planStereoPair(geometry(), 10.0, kBox, b);
  ASSERT_TRUE(plan) << plan.error().str();
  ASSERT_TRUE(plan->met) << plan->message;
  EXPECT_GT(plan->secondThetaDeg, 10.0);
  EXPECT_NEAR(plan->maxParallaxPx, 20.0, 1e-6);
  auto before = maxParallaxPx(geometry(), 10.0, plan->secondThetaDeg - 0.01, kBox);
  ASSERT_TRUE(before);
  EXPECT_LT(*before, 20.0);
}

TEST(StereoPlan, LargerBudgetNeedsALargerAngle) {
  // The stereo angle grows with the budget, about in proportion for small angles.
  double prev = 0;
  for (double px : {5.0, 10.0, 20.0, 40.0}) {
    auto plan = planStereoPair(geometry(), 0.0, kBox, {ParallaxBudget::Kind::kImagePx, px});
    ASSERT_TRUE(plan && plan->met);
    EXPECT_GT(plan->stereoAngleDeg, prev);
    if (prev > 0) {
      EXPECT_NEAR(plan->stereoAngleDeg / prev, 2.0, 0.1);
    }
    prev = plan->stereoAngleDeg;
  }
}

TEST(StereoPlan, AtTheGantryLimitTheOtherWayIsTaken) {
  // From 90° (the end of the range) the second angle lies below; forcing + cannot meet it.
  ParallaxBudget b{ParallaxBudget::Kind::kImagePx, 15.0};
  auto plan = planStereoPair(geometry(), 90.0, kBox, b);
  ASSERT_TRUE(plan && plan->met);
  EXPECT_LT(plan->secondThetaDeg, 90.0);
  auto up = planStereoPair(geometry(), 90.0, kBox, b, +1);
  ASSERT_TRUE(up);
  EXPECT_FALSE(up->met);
  EXPECT_NE(up->message.find("no gantry angle"), std::string::npos);
}

TEST(StereoPlan, UnreachableBudgetSaysSo) {
  // A budget beyond what 0–90° can give is reported with the best reachable parallax.
  auto plan = planStereoPair(geometry(), 0.0, kBox, {ParallaxBudget::Kind::kImagePx, 1e5});
  ASSERT_TRUE(plan);
  EXPECT_FALSE(plan->met);
  EXPECT_GT(plan->maxParallaxPx, 0);
  EXPECT_NE(plan->message.find("no gantry angle within [0, 90]"), std::string::npos);
  // A tiny region (a point at the centre of rotation) has no parallax at any angle.
  const glm::dvec3 c = geometry().centreOfRotationMm();
  auto none = planStereoPair(geometry(), 0.0, {c, c}, {ParallaxBudget::Kind::kImagePx, 1.0});
  ASSERT_TRUE(none);
  EXPECT_FALSE(none->met);
}

TEST(StereoPlan, RefusesBadInput) {
  // A region reaching the source, a first angle out of range, a non-positive budget.
  ParallaxBudget b{ParallaxBudget::Kind::kImagePx, 10.0};
  EXPECT_FALSE(planStereoPair(geometry(), 0.0, {{-50, -50, -10}, {50, 50, 100}}, b));
  EXPECT_FALSE(planStereoPair(geometry(), 120.0, kBox, b));
  EXPECT_FALSE(planStereoPair(geometry(), 0.0, kBox, {ParallaxBudget::Kind::kImagePx, 0.0}));
  EXPECT_FALSE(planStereoPair(geometry(), 0.0, {{1, 0, 800}, {0, 0, 800}}, b));
}

}  // namespace
}  // namespace dc::xray
