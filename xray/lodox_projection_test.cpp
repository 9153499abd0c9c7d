#include "xray/lodox_projection.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace dc::xray {
namespace {

// A small, round-numbered scanner: L_s = 13000 px, C = (0, 0, 8000) px, 2000 × 1000 image.
ScannerGeometry testGeometry() {
  ScannerGeometry g;
  g.sourceToDetectorMm = 1300;
  g.detectorWidthMm = 200;
  g.scanLengthMm = 100;
  g.pixelPitchXMm = g.pixelPitchYMm = 0.1;
  g.widthPx = 2000;
  g.heightPx = 1000;
  g.centreXOffMm = 0;
  g.centreZOffMm = 800;
  return g;
}

TEST(LodoxProjection, HandComputedAtZeroDegrees) {
  // θ = 0: r_x = L_s·x/z and r_y = y, in pixels (eq. 24–25 by hand).
  auto p = projectPoint(testGeometry(), 0.0, {10, 20, 650});
  ASSERT_TRUE(p) << p.error().str();
  EXPECT_NEAR(p->rPx.x, 13000.0 * 100 / 6500, 1e-12);
  EXPECT_NEAR(p->rPx.y, 200.0, 1e-12);
  EXPECT_NEAR(p->pixel.x, 1000 + 200.0, 1e-12);
  EXPECT_NEAR(p->pixel.y, 500 + 200.0, 1e-12);
  EXPECT_NEAR(p->depthPx, 6500.0, 1e-9);
  EXPECT_TRUE(p->inImage);
}

TEST(LodoxProjection, HandComputedAtNinetyDegrees) {
  // θ = 90° about C = (0,0,c): (a, y, c + b) rotates to (−b, y, c + a).
  auto p = projectPoint(testGeometry(), 90.0, {50, -3, 900});
  ASSERT_TRUE(p) << p.error().str();
  EXPECT_NEAR(p->rPx.x, 13000.0 * -1000 / 8500, 1e-9);
  EXPECT_NEAR(p->rPx.y, -30.0, 1e-12);
  EXPECT_NEAR(p->depthPx, 8500.0, 1e-9);
}

TEST(LodoxProjection, OffsetCentreAndNegativeAngle) {
  // With x_off ≠ 0 the centre of rotation projects to L_s·x_off/z_off at every angle.
  ScannerGeometry g = testGeometry();
  g.centreXOffMm = 40;
  for (double theta : {-90.0, -30.0, 0.0, 45.0, 90.0}) {
    auto p = projectPoint(g, theta, {40, 0, 800});
    ASSERT_TRUE(p);
    EXPECT_NEAR(p->rPx.x, 13000.0 * 400 / 8000, 1e-9) << theta;
  }
  // θ = −90° about (x0, 0, c): (x0 + a, y, c + b) goes to (x0 + b, y, c − a).
  auto p = projectPoint(g, -90.0, {40 + 20, 0, 800 + 30});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->rPx.x, 13000.0 * (400 + 300) / (8000 - 200), 1e-9);
}

TEST(LodoxProjection, CentralRayProjectsToPrincipalColumn) {
  // Points on the central ray (x = 0 at θ = 0) land on the principal column at any depth.
  for (double z : {1e-3, 1.0, 650.0, 1300.0, 1e6}) {
    auto p = projectPoint(testGeometry(), 0.0, {0, 7, z});
    ASSERT_TRUE(p) << z;
    EXPECT_EQ(p->rPx.x, 0.0);
    EXPECT_EQ(p->pixel.x, 1000.0);
  }
}

TEST(LodoxProjection, PointsAtOrBehindTheSourceAreRefused) {
  // P'_z ≤ 0 cannot be projected; the message says why.
  const ScannerGeometry g = testGeometry();
  for (glm::dvec3 p : {glm::dvec3(0, 0, 0), glm::dvec3(5, 1, -10), glm::dvec3(0, 0, -1e-300)}) {
    auto r = projectPoint(g, 0.0, p);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("at or behind the X-ray source"), std::string::npos);
  }
  // At 90° the source side is x < x_off − z_off.
  EXPECT_FALSE(projectPoint(g, 90.0, {-900, 0, 800}));
  EXPECT_TRUE(projectPoint(g, 90.0, {-700, 0, 800}));
  // Non-finite input is refused rather than producing NaN pixels.
  EXPECT_FALSE(projectPoint(g, NAN, {0, 0, 500}));
  EXPECT_FALSE(projectPoint(g, 0, {INFINITY, 0, 500}));
}

TEST(LodoxProjection, BackProjectedRayProjectsBackToItsPixel) {
  // Every point along a pixel's ray lands on that pixel, including the detector's edges.
  const ScannerGeometry g = testGeometry();
  for (double theta : {0.0, 33.0, 90.0}) {
    for (glm::dvec2 px : {glm::dvec2(0, 0), glm::dvec2(2000, 1000), glm::dvec2(0, 1000),
                          glm::dvec2(123.25, 456.5), glm::dvec2(1000, 500)}) {
      FanRay ray = backProject(g, theta, px);
      EXPECT_NEAR(glm::length(ray.directionMm), 1.0, 1e-12);
      for (double t : {100.0, 800.0, 1299.0}) {
        auto p = projectPoint(g, theta, ray.originMm + t * ray.directionMm);
        ASSERT_TRUE(p);
        EXPECT_NEAR(p->pixel.x, px.x, 1e-9);
        EXPECT_NEAR(p->pixel.y, px.y, 1e-9);
        EXPECT_TRUE(p->inImage);
      }
    }
  }
  // Just past the edge is outside the image.
  FanRay ray = backProject(g, 0, {2000.001, 10});
  auto p = projectPoint(g, 0, ray.originMm + 500.0 * ray.directionMm);
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->inImage);
}

// Projects p into each angle and triangulates it back.
Result<Triangulation> roundTrip(const ScannerGeometry& g, const glm::dvec3& p,
                                const std::vector<double>& thetas) {
  std::vector<View> views;
  for (double t : thetas) {
    auto pr = projectPoint(g, t, p);
    if (!pr) return std::unexpected(pr.error());
    views.push_back({t, pr->pixel});
  }
  return triangulate(g, views);
}

TEST(LodoxProjection, ProjectTriangulateRoundTrip) {
  // project → triangulate returns the point within 1e-9 relative, for 2 and more views.
  const ScannerGeometry g = testGeometry();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-60, 60);
  for (int i = 0; i < 200; ++i) {
    glm::dvec3 p(u(rng), u(rng), 800 + u(rng));
    for (const auto& thetas : std::vector<std::vector<double>>{
             {0, 10}, {-5, 3}, {0, 90}, {20, 25, 30}, {0, 30, 60, 90}}) {
      auto t = roundTrip(g, p, thetas);
      ASSERT_TRUE(t) << t.error().str();
      EXPECT_LE(glm::length(t->pointMm - p), 1e-9 * glm::length(p));
      EXPECT_LT(t->residualPx, 1e-6);
      EXPECT_GE(t->conditionNumber, 1.0);
    }
  }
}

TEST(LodoxProjection, RoundTripWithExtremeSourceDistances) {
  // Huge and tiny L_s (nearly parallel and very wide fans) still round-trip to 1e-9.
  for (double ls : {1e7, 1.0}) {
    ScannerGeometry g = testGeometry();
    g.sourceToDetectorMm = ls;
    g.centreZOffMm = 0.5 * ls;
    const glm::dvec3 p(0.01 * ls, 3.0, 0.45 * ls);
    auto t = roundTrip(g, p, {0, 15});
    ASSERT_TRUE(t) << t.error().str();
    EXPECT_LE(glm::length(t->pointMm - p), 1e-9 * glm::length(p)) << ls;
  }
}

TEST(LodoxProjection, ErrorGrowsAsConditionNumberPredicts) {
  // With a fixed pixel error, the triangulation error scales like the condition number as the
  // stereo angle shrinks (both ∝ 1/δ), so error/condition stays constant.
  const ScannerGeometry g = testGeometry();
  const glm::dvec3 p(12, 4, 790);
  const double noisePx = 0.01;
  std::vector<double> errors, conds;
  for (double delta : {8.0, 4.0, 2.0, 1.0, 0.5, 0.25}) {
    auto a = projectPoint(g, 20.0, p);
    auto b = projectPoint(g, 20.0 + delta, p);
    ASSERT_TRUE(a && b);
    std::vector<View> views{{20.0, a->pixel}, {20.0 + delta, b->pixel + glm::dvec2(noisePx, 0)}};
    auto t = triangulate(g, views);
    ASSERT_TRUE(t) << t.error().str();
    errors.push_back(glm::length(g.pixelFromMm(t->pointMm) - g.pixelFromMm(p)));
    conds.push_back(t->conditionNumber);
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    EXPECT_NEAR(errors[i] / errors[0], conds[i] / conds[0], 0.05 * conds[i] / conds[0]);
    EXPECT_NEAR(conds[i] / conds[i - 1], 2.0, 0.05);  // cot(δ/2) doubles as δ halves
    EXPECT_LE(errors[i], conds[i] * noisePx * 1.01);  // the bound the condition number gives
  }
}

TEST(LodoxProjection, SingularPairIsRefused) {
  // Equal angles (rays meet only at the source) and near-equal ones are refused clearly.
  const ScannerGeometry g = testGeometry();
  std::vector<View> same{{30, {1100, 500}}, {30, {1150, 500}}};
  auto r = triangulate(g, same);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("singular pair"), std::string::npos);
  auto tiny = roundTrip(g, {12, 4, 790}, {20, 20 + 1e-7});
  ASSERT_FALSE(tiny);
  EXPECT_NE(tiny.error().message.find("nearly) parallel"), std::string::npos);
  std::vector<View> one{{30, {1100, 500}}};
  EXPECT_FALSE(triangulate(g, one));
}

TEST(LodoxProjection, RaysMeetingBehindTheSourceAreRefused) {
  // Image positions whose lines cross behind a source are not a point that can be seen.
  const ScannerGeometry g = testGeometry();
  // A constructed case: a point behind both sources, projected through the lines' algebra.
  const glm::dvec3 behindPx(0, 0, -4000);
  std::vector<View> back;
  for (double t : {0.0, 10.0}) {
    glm::dvec3 q = rotatedFromScannerPx(g, t, behindPx);
    back.push_back({t, g.principalPointPx() + glm::dvec2(g.sourceToDetectorPx() * q.x / q.z, q.y)});
  }
  auto rb = triangulate(g, back);
  ASSERT_FALSE(rb);
  EXPECT_NE(rb.error().message.find("behind the source"), std::string::npos);
}

TEST(LodoxProjection, PairProjectionGivesParallaxWithoutVerticalDisparity) {
  // The viewer's cursor: both views' pixels, horizontal parallax, equal rows; C has none.
  const ScannerGeometry g = testGeometry();
  auto c = projectToPair(g, 0, 10, g.centreOfRotationMm());
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->parallaxPx, 0.0, 1e-9);
  auto near = projectToPair(g, 0, 10, {0, 5, 750});
  auto far = projectToPair(g, 0, 10, {0, 5, 850});
  ASSERT_TRUE(near && far);
  EXPECT_EQ(near->views[0].pixel.y, near->views[1].pixel.y);
  EXPECT_LT(near->parallaxPx * far->parallaxPx, 0.0);  // opposite sides of C: opposite signs
  EXPECT_FALSE(projectToPair(g, 0, 10, {0, 0, -5}));
}

}  // namespace
}  // namespace dc::xray
