// Seed 000's ROI weight and region-enhanced classification (eq. 2, 3, 6) and their edges.
#include "volume/focus_context.h"

#include <random>

#include <gtest/gtest.h>

#include "volume/seed000_test_scene.h"

namespace dc::volume {
namespace {

using testing::contextTf;
using testing::faceOnCamera;
using testing::focusTf;
using testing::maxDiff;
using testing::shellVolume;

RenderSettings wholeRays() {
  RenderSettings s;
  s.terminationOpacity = 1.0;
  s.sampleStep = 1.0;
  s.threads = 2;
  return s;
}

Image renderRegion(const RayCaster& rc, const FocusContext& fc, const Camera& cam,
                   const RoiParams& p, const RenderSettings& s) {
  const auto roi = DoubleConeRoi::forCamera(p, rc.volume(), cam);
  SampleHooks h = fc.hooks(roi, true, s);
  h.wholeRay = true;
  return *rc.render(cam, s, h);
}

// ω is 1 at the centre, falls linearly along r and a (eq. 3), is 0 from r/r0 + a/a0 = 1 on,
// and ω' spans [l, h] (eq. 6).
TEST(RoiWeight, DoubleConeFollowsEquation3) {
  const DoubleConeRoi roi({0, 0, 0}, {0, 0, 1}, 2.0f, 4.0f, 0.1f, 0.7f);
  EXPECT_FLOAT_EQ(roi.omega({0, 0, 0}), 1.0f);
  EXPECT_FLOAT_EQ(roi.omega({1, 0, 0}), 0.5f);
  EXPECT_FLOAT_EQ(roi.omega({0, 0, 2}), 0.5f);
  EXPECT_FLOAT_EQ(roi.omega({0, 0, -2}), 0.5f);  // a double cone: both ways along the axis
  EXPECT_FLOAT_EQ(roi.omega({1, 0, 1}), 0.25f);
  EXPECT_FLOAT_EQ(roi.omega({0, 2.5f, 0}), 0.0f);
  EXPECT_FLOAT_EQ(roi.omegaPrime(0.0f), 0.1f);
  EXPECT_FLOAT_EQ(roi.omegaPrime(1.0f), 0.7f);
  EXPECT_FLOAT_EQ(roi.omegaPrime(0.5f), 0.4f);
}

// The cone's axis points at each camera's own eye: a point on one eye's axis behind the centre
// is weighted by a alone for that eye and also by r for the other.
TEST(RoiWeight, AxisPointsAtEachEye) {
  const Volume v = shellVolume(16);
  const glm::dvec3 c(7.5, 7.5, 7.5);
  const Camera left = Camera::lookAt(c + glm::dvec3(-10, 0, 40), c, {0, 1, 0}, 30, 8, 8, 1, 99);
  const Camera right = Camera::lookAt(c + glm::dvec3(10, 0, 40), c, {0, 1, 0}, 30, 8, 8, 1, 99);
  RoiParams p;
  p.r0 = p.a0 = 0.5;  // 8 world units
  const auto a = DoubleConeRoi::forCamera(p, v, left);
  const auto b = DoubleConeRoi::forCamera(p, v, right);
  const glm::dvec3 towardsLeft = glm::normalize(glm::dvec3(-10, 0, 40));
  const glm::vec3 x(c + 2.0 * towardsLeft);
  EXPECT_NEAR(a.omega(x), 0.75f, 1e-5f);
  EXPECT_LT(b.omega(x), 0.7f);
}

// span() returns exactly the samples with ω > 0 (a contiguous stretch) on random rays.
TEST(RoiWeight, SpanHoldsExactlyTheInsideSamples) {
  const DoubleConeRoi roi({1, 2, 3}, glm::normalize(glm::vec3(0.3f, 0.2f, 1)), 5.0f, 3.0f, 0, 1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  int hit = 0;
  for (int it = 0; it < 500; ++it) {
    RaySamples r{};
    r.originWorld = glm::vec3(1, 2, 3) + glm::vec3(4 * u(rng), 4 * u(rng), -20);
    r.dirWorld = glm::normalize(glm::vec3(0.1f * u(rng), 0.1f * u(rng), 1));
    r.tEnter = 5 + 3 * u(rng);
    r.tExit = r.tEnter + 25 + 3 * u(rng);
    r.dt = 0.37f;
    r.count = static_cast<int>(std::ceil((r.tExit - r.tEnter) / r.dt));
    const auto [first, last] = roi.span(r);
    for (int k = 0; k < r.count; ++k) {
      const bool in = roi.distance(r.world(k)) < 1.0f;
      EXPECT_EQ(in, k >= first && k < last) << "ray " << it << " sample " << k;
    }
    hit += last > first ? 1 : 0;
  }
  EXPECT_GT(hit, 100);
}

// Bad ROI parameters are refused naming the option.
TEST(RoiWeight, BadParametersNameTheOption) {
  RoiParams p;
  p.r0 = -1;
  EXPECT_NE(checkRoi(p).error().message.find("--r0"), std::string::npos);
  p = {};
  p.a0 = std::nan("");
  EXPECT_NE(checkRoi(p).error().message.find("--a0"), std::string::npos);
  p = {};
  p.l = 0.8;
  p.h = 0.2;
  EXPECT_NE(checkRoi(p).error().message.find("--l"), std::string::npos);
  p = {};
  p.centre.y = INFINITY;
  EXPECT_NE(checkRoi(p).error().message.find("--roi"), std::string::npos);
  TechniqueParams t;
  t.partialStorage = 0;
  EXPECT_NE(checkTechnique(t).error().message.find("--partial-storage"), std::string::npos);
  EXPECT_EQ(parseTechnique("region"), Technique::kRegion);
  EXPECT_FALSE(parseTechnique("Region"));
}

// ω' = 1 everywhere (l = h = 1) is the focus function's plain render and ω' = 0 the context
// one's: the weighted opacity is step-corrected like a plain sample (up to the plain path's
// table of corrected opacities, interpolated after correction).
TEST(RegionEnhanced, EndpointsAreThePlainRenders) {
  const Volume v = shellVolume(24);
  const Camera cam = faceOnCamera(v, 24);
  for (double step : {1.0, 0.5}) {
    RenderSettings s = wholeRays();
    s.sampleStep = step;
    const RayCaster rc(v, contextTf());
    const FocusContext fc(v, contextTf(), focusTf(), 0.0);
    RoiParams p;
    p.l = p.h = 1.0;
    const Image focusOnly = renderRegion(rc, fc, cam, p, s);
    const Image plainFocus = *RayCaster(v, focusTf()).render(cam, s);
    EXPECT_LT(maxDiff(focusOnly, plainFocus), 1e-3) << step;
    p.l = p.h = 0.0;
    const Image contextOnly = renderRegion(rc, fc, cam, p, s);
    EXPECT_LT(maxDiff(contextOnly, *rc.render(cam, s)), 1e-3) << step;
    EXPECT_GT(maxDiff(focusOnly, contextOnly), 0.1);
  }
}

// The enhanced region changes pixels where it projects and none far from it; an ROI outside
// the volume, with r0 or a0 at 0, or with l = h changes nothing against the uniform render.
TEST(RegionEnhanced, RegionIsLocalAndDegenerateRegionsAreInert) {
  const Volume v = shellVolume(32);
  const Camera cam = faceOnCamera(v, 32);
  const RenderSettings s = wholeRays();
  const RayCaster rc(v, contextTf());
  const FocusContext fc(v, contextTf(), focusTf(), 0.0);
  RoiParams p;
  p.r0 = p.a0 = 0.2;
  SampleHooks uniform = fc.hooks(DoubleConeRoi::forCamera(p, v, cam), false, s);
  uniform.wholeRay = true;
  const Image base = *rc.render(cam, s, uniform);  // ω' = l = 0 everywhere
  const Image enhanced = renderRegion(rc, fc, cam, p, s);
  EXPECT_GT(std::abs(enhanced.at(16, 16, 0) - base.at(16, 16, 0)), 0.05);
  EXPECT_EQ(enhanced.at(1, 1, 0), base.at(1, 1, 0));
  EXPECT_EQ(enhanced.at(30, 2, 1), base.at(30, 2, 1));
  RoiParams outside = p;
  outside.centre = {3.0, 0.5, 0.5};
  EXPECT_LT(maxDiff(renderRegion(rc, fc, cam, outside, s), base), 1e-6);
  for (auto zero : {&RoiParams::r0, &RoiParams::a0}) {
    RoiParams q = p;
    q.*zero = 0.0;
    EXPECT_LT(maxDiff(renderRegion(rc, fc, cam, q, s), base), 1e-6);
    q.*zero = 1e-4;  // the limit is continuous
    EXPECT_LT(maxDiff(renderRegion(rc, fc, cam, q, s), base), 1e-3);
  }
  RoiParams flat = p;
  flat.l = flat.h = 0.4;
  RoiParams everywhere = flat;
  everywhere.centre = {7.0, 7.0, 7.0};  // uniform ω' = l without touching the volume
  EXPECT_LT(maxDiff(renderRegion(rc, fc, cam, flat, s), renderRegion(rc, fc, cam, everywhere, s)),
            1e-6);
}

// s_t = 1 removes the whole context: outside the region only the background remains.
TEST(RegionEnhanced, ContextThresholdDropsFaintContext) {
  const Volume v = shellVolume(24);
  const Camera cam = faceOnCamera(v, 24);
  const RenderSettings s = wholeRays();
  const RayCaster rc(v, contextTf());
  RoiParams p;
  p.r0 = p.a0 = 0.2;
  const Image kept = renderRegion(rc, FocusContext(v, contextTf(), focusTf(), 0.0), cam, p, s);
  const Image dropped = renderRegion(rc, FocusContext(v, contextTf(), focusTf(), 1.0), cam, p, s);
  EXPECT_GT(kept.at(2, 2, 0), 0.05);
  EXPECT_EQ(dropped.at(2, 2, 0), 0.0f);
  EXPECT_GT(dropped.at(12, 12, 0), 0.05);  // the focus inside the region stays
}

}  // namespace
}  // namespace dc::volume
