#include "viewer/stereo_camera.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dc::viewer {
using namespace dc::volume;
namespace {

EyeViewport viewport() {
  return {512, 512, 256.0, 256.0};
}  // 2 px per mm

// A rig whose display space is the world (identity placement) around a scene box.
StereoRigParams params(CameraModel model, double t) {
  StereoRigParams p;
  p.viewport = viewport();
  p.viewingDistanceMm = 600;
  p.model = model;
  p.eyeSeparationMm = t;
  p.sceneBoundsWorld = {glm::dvec3(-60, -60, -100), glm::dvec3(60, 60, 150)};
  return p;
}

glm::dvec2 pixelToMm(const glm::dvec3& px) {
  return {px.x / 2.0 - 128.0, 128.0 - px.y / 2.0};
}

// Off-axis cameras project every point where eq. 13–14 put it, so parallax is eq. 15, V = 0.
TEST(StereoCamera, OffAxisMatchesClosedFormsWithoutVerticalParallax) {
  auto rig = StereoRig::create(params(CameraModel::kOffAxis, 64.0));
  ASSERT_TRUE(rig) << rig.error().str();
  for (glm::dvec3 p : {glm::dvec3(10, 20, 0), glm::dvec3(-40, 30, 120), glm::dvec3(50, -45, -90),
                       glm::dvec3(0, 0, 149)}) {
    const glm::dvec2 l = pixelToMm(rig->project(Eye::kLeft, p));
    const glm::dvec2 r = pixelToMm(rig->project(Eye::kRight, p));
    EXPECT_NEAR(l.x, offAxisScreenX(p, -1, 600, 64), 1e-9);
    EXPECT_NEAR(r.x, offAxisScreenX(p, 1, 600, 64), 1e-9);
    EXPECT_NEAR(l.y, offAxisScreenY(p, 600), 1e-9);
    EXPECT_NEAR(r.y - l.y, 0.0, 1e-9);
    EXPECT_NEAR(r.x - l.x, offAxisParallax(p.z, 600, 64), 1e-9);
  }
}

// On-axis: symmetric frusta plus a whole-pixel pan give eq. 17 (= eq. 15) and no vertical
// parallax; with t/2 a whole number of pixels the pan is exact.
TEST(StereoCamera, OnAxisMatchesClosedFormsAfterPan) {
  auto rig = StereoRig::create(params(CameraModel::kOnAxis, 64.0));  // pan = 64 px
  ASSERT_TRUE(rig);
  EXPECT_EQ(rig->panPixels(Eye::kRight), 64);
  EXPECT_EQ(rig->panPixels(Eye::kLeft), -64);
  for (glm::dvec3 p : {glm::dvec3(10, 20, 0), glm::dvec3(-40, 30, 120), glm::dvec3(50, -45, -90)}) {
    const glm::dvec2 l = pixelToMm(rig->project(Eye::kLeft, p));
    const glm::dvec2 r = pixelToMm(rig->project(Eye::kRight, p));
    EXPECT_NEAR(l.x, onAxisScreenX(p, -1, 600, 64), 1e-9);
    EXPECT_NEAR(r.x - l.x, offAxisParallax(p.z, 600, 64), 1e-9);
    EXPECT_NEAR(r.y - l.y, 0.0, 1e-9);
  }
  // A fractional pan is rounded: the error is at most half a pixel per eye.
  auto odd = StereoRig::create(params(CameraModel::kOnAxis, 63.3));
  ASSERT_TRUE(odd);
  EXPECT_LE(std::abs(odd->panPixels(Eye::kRight) - odd->exactPanPixels(Eye::kRight)), 0.5);
}

// Toe-in cameras have the vertical parallax of eq. 12 and the horizontal of eq. 11.
TEST(StereoCamera, ToeInHasVerticalParallaxOfEq12) {
  auto rig = StereoRig::create(params(CameraModel::kToeIn, 64.0));
  ASSERT_TRUE(rig);
  EXPECT_GT(rig->toeAngleRad(), 0.0);
  for (glm::dvec3 p : {glm::dvec3(50, 40, 100), glm::dvec3(-55, 50, -80), glm::dvec3(40, -30, 0)}) {
    const auto l = rig->eyeCamera(Eye::kLeft).pixelFromWorld(p);
    const auto r = rig->eyeCamera(Eye::kRight).pixelFromWorld(p);
    const glm::dvec2 dp = pixelToMm(r) - pixelToMm(l);
    const ToeInParallax tp = toeInParallax(p, 600, rig->toeAngleRad(), 0.0);
    EXPECT_NEAR(dp.y, tp.verticalMm, 1e-9);
    EXPECT_NEAR(dp.x, tp.horizontalMm, 1e-9);
    EXPECT_GT(std::abs(tp.verticalMm), 1e-3);  // real keystone distortion off the axes
  }
  // On the axes (P_x = 0 or P_y = 0) there is none; on the convergence point no parallax.
  EXPECT_EQ(toeInParallax({0, 40, 50}, 600, 0.1, 0).verticalMm, 0.0);
  EXPECT_NEAR(toeInParallax({0, 0, 0}, 600, 0.1, 0).horizontalMm, 0.0, 1e-12);
}

// Points on the zero-parallax plane have none; at infinity parallax tends to t; near the eye
// it diverges (crossed) and behind the eye it is undefined (NaN), never a wrong number.
TEST(Parallax, EdgeDepths) {
  EXPECT_EQ(offAxisParallax(0.0, 600, 64), 0.0);
  EXPECT_EQ(offAxisParallax(std::numeric_limits<double>::infinity(), 600, 64), 64.0);
  EXPECT_NEAR(offAxisParallax(1e12, 600, 64), 64.0, 1e-6);
  EXPECT_LT(offAxisParallax(-599.999, 600, 64), -1e6);
  EXPECT_TRUE(std::isnan(offAxisParallax(-600, 600, 64)));
  EXPECT_TRUE(std::isnan(offAxisParallax(-700, 600, 64)));
  EXPECT_EQ(offAxisScreenX({5, 0, std::numeric_limits<double>::infinity()}, 1, 600, 64), 32.0);
  EXPECT_TRUE(std::isnan(toeInParallax({0, 0, -600}, 600, 0.1, 0).horizontalMm));
}

// Zero eye separation gives identical eyes and a zero report, never a division by zero.
TEST(StereoCamera, ZeroEyeSeparation) {
  for (auto model : {CameraModel::kOffAxis, CameraModel::kOnAxis, CameraModel::kToeIn}) {
    auto rig = StereoRig::create(params(model, 0.0));
    ASSERT_TRUE(rig) << toString(model);
    const glm::dvec3 p(30, -20, 90);
    const auto l = rig->project(Eye::kLeft, p), r = rig->project(Eye::kRight, p);
    EXPECT_NEAR(l.x, r.x, 1e-9);
    EXPECT_NEAR(l.y, r.y, 1e-9);
    const ParallaxReport rep = rig->parallaxReport();
    EXPECT_EQ(rep.uncrossedMm, 0.0);
    EXPECT_EQ(rep.crossedMm, 0.0);
    EXPECT_FALSE(rep.overBudget);
  }
}

// The budget's eye separation makes the largest parallax equal the budget (eq. 19–21).
TEST(StereoCamera, BudgetSeparationMeetsBudgetExactly) {
  StereoRigParams p = params(CameraModel::kOffAxis, 0);
  p.eyeSeparationMm.reset();
  auto rig = StereoRig::create(p);
  ASSERT_TRUE(rig);
  const ParallaxReport r = rig->parallaxReport();
  EXPECT_NEAR(std::max(-r.crossedDeg, r.uncrossedDeg), 1.5, 1e-9);
  EXPECT_FALSE(r.overBudget);
  // Uncrossed only: eq. 21 literally.
  auto t = eyeSeparationForBudget(0, 300, 600, 1.5);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->mm, 2 * 600 * 1.5 * std::tan(0.75 * M_PI / 180) / 0.5, 1e-9);
  EXPECT_NEAR(parallaxDeg(offAxisParallax(300, 600, t->mm), 600), 1.5, 1e-9);
  // A far plane at infinity: t = 2·d·tan(β/2).
  auto inf = eyeSeparationForBudget(0, std::numeric_limits<double>::infinity(), 600, 1.5);
  ASSERT_TRUE(inf);
  EXPECT_NEAR(inf->mm, 2 * 600 * std::tan(0.75 * M_PI / 180), 1e-9);
  // A flat scene has no depth: the fallback 0.028·d.
  auto flat = eyeSeparationForBudget(0, 0, 600, 1.5);
  ASSERT_TRUE(flat);
  EXPECT_TRUE(flat->fallback);
  EXPECT_DOUBLE_EQ(flat->mm, 0.028 * 600);
}

// A given eye separation that exceeds the budget is reported with a warning.
TEST(StereoCamera, ReportWarnsOverBudget) {
  auto rig = StereoRig::create(params(CameraModel::kOffAxis, 100.0));
  ASSERT_TRUE(rig);
  const ParallaxReport r = rig->parallaxReport();
  EXPECT_TRUE(r.overBudget);
  EXPECT_NEAR(r.uncrossedMm, offAxisParallax(150, 600, 100), 1e-9);
  EXPECT_NEAR(r.crossedMm, offAxisParallax(-100, 600, 100), 1e-9);
  EXPECT_NEAR(r.uncrossedPx, 2 * r.uncrossedMm, 1e-9);
  EXPECT_NE(r.summary().find("over the parallax budget"), std::string::npos);
}

// Budgets that cannot be met, scenes reaching the eye and bad numbers give clear errors.
TEST(StereoCamera, ImpossibleBudgetsAreErrors) {
  EXPECT_FALSE(eyeSeparationForBudget(-10, 10, 600, 0.0));
  EXPECT_FALSE(eyeSeparationForBudget(-10, 10, 600, 180.0));
  EXPECT_FALSE(eyeSeparationForBudget(-10, 10, 600, std::nan("")));
  auto reach = eyeSeparationForBudget(-600, 10, 600, 1.5);
  ASSERT_FALSE(reach);
  EXPECT_NE(reach.error().message.find("reaches the viewer's eyes"), std::string::npos);
  StereoRigParams p = params(CameraModel::kOffAxis, 64);
  p.sceneBoundsWorld = {glm::dvec3(-10, -10, -800), glm::dvec3(10, 10, 10)};
  EXPECT_FALSE(StereoRig::create(p));
  p = params(CameraModel::kOffAxis, -1);
  EXPECT_FALSE(StereoRig::create(p));
  p = params(CameraModel::kToeIn, 5000);  // wider than the orbit circle
  EXPECT_FALSE(StereoRig::create(p));
  p = params(CameraModel::kOffAxis, 64);
  p.viewingDistanceMm = 0;
  EXPECT_FALSE(StereoRig::create(p));
}

// A point very near the eye (crossed) is projected finitely and far outside the budget.
TEST(StereoCamera, VeryNearTheEye) {
  StereoRigParams p = params(CameraModel::kOffAxis, 64);
  p.sceneBoundsWorld = {glm::dvec3(-1, -1, -599), glm::dvec3(1, 1, 0)};
  auto rig = StereoRig::create(p);
  ASSERT_TRUE(rig);
  const ParallaxReport r = rig->parallaxReport();
  EXPECT_TRUE(std::isfinite(r.crossedMm));
  EXPECT_LT(r.crossedMm, -1000);
  EXPECT_TRUE(r.overBudget);
  p.eyeSeparationMm.reset();  // the budget then asks for a tiny but positive separation
  auto budget = StereoRig::create(p);
  ASSERT_TRUE(budget);
  EXPECT_GT(budget->eyeSeparationMm(), 0);
  EXPECT_LT(budget->eyeSeparationMm(), 0.1);
}

// The fitted placement centres the scene on the screen plane and keeps it inside the window.
TEST(StereoCamera, FitSceneToDisplay) {
  const std::array<glm::dvec3, 2> box{glm::dvec3(0), glm::dvec3(100, 80, 60)};
  const glm::dmat4 m = fitSceneToDisplay(box, viewport(), 30, 10);
  const glm::dvec3 c = glm::dvec3(m * glm::dvec4(50, 40, 30, 1));
  EXPECT_NEAR(glm::length(c), 0.0, 1e-9);
  const glm::dvec3 a = glm::dvec3(m * glm::dvec4(0, 0, 0, 1));
  EXPECT_NEAR(glm::length(a), 0.8 * 128, 1e-9);
  // Azimuth 0, elevation 0: the camera looks down −z, so world +z points out of the screen.
  const glm::dmat4 front = fitSceneToDisplay(box, viewport(), 0, 0);
  const glm::dvec3 zAxis = glm::dvec3(front * glm::dvec4(50, 40, 60, 1));
  EXPECT_LT(zAxis.z, 0.0);
  EXPECT_TRUE(parseCameraModel("toe-in"));
  EXPECT_FALSE(parseCameraModel("sideways"));
}

}  // namespace
}  // namespace dc::viewer
