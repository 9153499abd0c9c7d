// Seed 003's visibility-guided rendering: the window g, eq. 5's modulation, the ROI mask and
// its footprint, the phantom tumour's visibility against a fine reference march, and the
// issue's edge cases.
#include "volume/visibility_guided.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "volume/phantom.h"
#include "volume/sampler.h"
#include "volume/tumour_phantom.h"

namespace dc::volume {
namespace {

constexpr int kN = 48;   // phantom edge, voxels
constexpr int kPx = 40;  // image edge, pixels

// Front view along −z onto the phantom, the whole head in the picture.
Camera frontCamera(const Volume& v, int pixels = kPx, double fovDeg = 40.0) {
  const auto box = v.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]);
  const double dist = 1.6 * (box[1].x - box[0].x);
  return Camera::lookAt({c.x, c.y, box[1].z + dist}, c, {0, 1, 0}, fovDeg, pixels, pixels,
                        0.1 * dist, 4.0 * dist);
}

// The phantom preset's shape with the skull (1200) as opaque as asked; opaque bone (1) is
// opaque from 300 on, so that the skull's anti-aliased edge is opaque too.
TransferFunction headTf(double boneAlpha) {
  return TransferFunction({{-1000, {0, 0, 0}}, {0, {0.8, 0.6, 0.5}}, {1200, {1, 1, 0.9}}},
                          {{-1000, 0},
                           {-300, 0},
                           {0, 0.01},
                           {60, 0.02},
                           {boneAlpha >= 1.0 ? 200.0 : 600.0, 0.12},
                           {boneAlpha >= 1.0 ? 300.0 : 1200.0, boneAlpha},
                           {2500, 1.0}});
}

TransferFunction petTf() {
  return TransferFunction({{0, {0, 1, 0}}, {1000, {0, 1, 0}}}, {{0, 0}, {400, 0.5}, {1000, 0.9}});
}

struct GuidedScene {
  Volume head, pet;
  std::optional<VolumePair> pair;
  GuidedScene() {
    head = std::move(makeHeadPhantom({kN, kN, kN})->volume);
    pet = *makeTumourPet(head);
    pair.emplace(*VolumePair::make(head, pet, "head", "pet"));
  }
};

RenderSettings settings(double step = 0.5) {
  RenderSettings s;
  s.sampleStep = step;
  s.threads = 2;
  return s;
}

VisibilityParams petParams(double visibility = 0.6) {
  VisibilityParams p;
  p.window = {500, 1e6, 0};
  p.visibility = visibility;
  return p;
}

// A fine reference of one pixel's ROI visibility: a march at `step` voxels with no skipping
// and no early termination, the reference opacity scaled by factors[bin] (eq. 5) in front of
// the first sample whose functional value passes g ≥ ½.
double referenceVisibility(const GuidedScene& sc, const TransferFunction& tf,
                           const HistogramBins& bins, const std::vector<float>& factors,
                           const Camera& cam, int px, int py, const FunctionalWindow& g,
                           double step) {
  const Ray ray = cam.rayThroughPixel(px + 0.5, py + 0.5);
  const glm::dmat4 voxelFromWorld = glm::inverse(sc.head.worldFromVoxel());
  const VoxelSampler<std::int16_t> ct(sc.head);
  double T = 1.0;
  for (double t = 0; t < 400.0; t += step) {
    const glm::dvec3 w = ray.origin + (t + 0.5 * step) * ray.direction;
    const glm::vec3 v(voxelFromWorld * glm::dvec4(w, 1.0));
    if (glm::any(glm::lessThan(v, glm::vec3(-0.5f))) ||
        glm::any(glm::greaterThan(v, glm::vec3(kN - 0.5f))))
      continue;
    if (g.weight(sc.pair->secondValue(v, glm::vec3(w))) >= kRoiMembership) return T;
    const float value = ct.sample(v);
    const float f = factors.empty() ? 1.0f : factors[bins.binOf(value)];
    const double a = 1.0 - std::pow(1.0 - f * tf.opacity(value), step / tf.referenceSpacing());
    T *= 1.0 - a;
  }
  return -1.0;  // the ray misses the ROI
}

// The pixel nearest to the tumour's centre.
glm::ivec2 tumourPixel(const Volume& v, const Camera& cam) {
  const glm::dvec3 c(v.worldFromVoxel() * glm::dvec4(v.voxelFromUnit(kTumourCentreUnit), 1.0));
  const glm::dvec3 p = cam.pixelFromWorld(c);
  return {static_cast<int>(p.x), static_cast<int>(p.y)};
}

// g is 1 on [lo, hi] and falls linearly over the ramp (trapezoid); the box has no ramp; NaN
// (no functional signal) is outside.
TEST(VisibilityWindow, BoxAndTrapezoid) {
  const FunctionalWindow box{10, 20, 0}, trap{10, 20, 4};
  EXPECT_EQ(box.weight(15), 1.0f);
  EXPECT_EQ(box.weight(9.99f), 0.0f);
  EXPECT_EQ(trap.weight(8), 0.5f);
  EXPECT_EQ(trap.weight(22), 0.5f);
  EXPECT_EQ(trap.weight(25), 0.0f);
  EXPECT_EQ(trap.weight(std::nanf("")), 0.0f);
}

// Eq. 5's factor (1 − VH)^e: e = 0 keeps the opacity even for VH = 1, VH ≥ 1 removes it, and
// the modulated opacity is step-consistent (the same reference opacity at two steps).
TEST(VisibilityModulation, FactorEdgesAndStepConsistency) {
  EXPECT_EQ(modulationFactor(1.0, 0.0), 1.0f);
  EXPECT_EQ(modulationFactor(0.0, 3.0), 1.0f);
  EXPECT_EQ(modulationFactor(1.2, 2.0), 0.0f);
  EXPECT_FLOAT_EQ(modulationFactor(0.5, 2.0), 0.25f);
  const float aRef = 0.4f, f = 0.3f;
  for (float r : {0.25f, 1.0f, 2.0f}) {
    const float a = 1.0f - std::pow(1.0f - aRef, r);
    const glm::vec4 m = modulateOpacity(glm::vec4(0.5f * a, 0, 0, a), f, r);
    EXPECT_NEAR(m.a, 1.0f - std::pow(1.0f - f * aRef, r), 1e-5f) << r;
    EXPECT_NEAR(m.r / m.a, 0.5f, 1e-5f);  // colour kept, premultiplied by the new α
  }
  EXPECT_EQ(modulateOpacity(glm::vec4(1, 1, 1, 1), 0.0f, 1.0f).a, 0.0f);
}

// The mask finds the tumour as one part of about its analytic volume; two separate spheres are
// two parts.
TEST(VisibilityRoi, MaskPartsFromTheFunctionalWindow) {
  const GuidedScene sc;
  const RoiMask m = RoiMask::fromFunctional(*sc.pair, {500, 1e6, 0});
  ASSERT_EQ(m.parts(), 1);
  const double r = kTumourRadiusUnit * kN;
  EXPECT_NEAR(static_cast<double>(m.voxelCount()), 4.0 / 3.0 * M_PI * r * r * r, 0.1 * r * r * r);
  const RoiMask two = RoiMask::fromEllipsoid(sc.head, {0.5, 0.5, 0.5}, {0.4, 0.1, 0.1});
  EXPECT_EQ(two.parts(), 1);
  Volume pet2 = sc.pet.clone();
  const auto far = *makeTumourPet(sc.head, {0.3, 0.7, 0.4}, 0.05);
  auto a = pet2.voxels<float>();
  const auto b = far.voxels<float>();
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::max(a[i], b[i]);
  const auto pair2 = *VolumePair::make(sc.head, pet2, "head", "pet2");
  EXPECT_EQ(RoiMask::fromFunctional(pair2, {500, 1e6, 0}).parts(), 2);
}

// Empty ROI: a window that selects no functional voxel (or an ellipsoid outside the volume)
// is refused, naming the option.
TEST(VisibilityRoi, EmptyRoiRefused) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(0.3), 2);
  auto vg = VisibilityGuided::make(caster, &*sc.pair, petTf(), [] {
    VisibilityParams p = petParams();
    p.window = {5000, 6000, 0};
    return p;
  }());
  ASSERT_FALSE(vg);
  EXPECT_NE(vg.error().message.find("--window 5000,6000"), std::string::npos) << vg.error().message;
  VisibilityParams geo;
  geo.geometric = true;
  geo.centre = {1.9, 1.9, 1.9};
  geo.radii = {0.05, 0.05, 0.05};
  auto g = VisibilityGuided::make(caster, nullptr, petTf(), geo);
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("--roi-radii"), std::string::npos);
}

// The footprint holds every pixel whose ray meets the ROI and leaves out the image corners.
TEST(VisibilityRoi, FootprintCoversTheRoiRays) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(0.3), 2);
  const Camera cam = frontCamera(sc.head);
  auto vg = VisibilityGuided::make(caster, &*sc.pair, petTf(), petParams(0.0));
  ASSERT_TRUE(vg);
  const auto fp = vg->mask().footprint(sc.head, cam);
  auto res = vg->render(cam, settings());
  ASSERT_TRUE(res) << res.error().message;
  ASSERT_GT(res->roiRays, 10);
  for (std::size_t i = 0; i < fp.size(); ++i)
    if (res->visibilityMap[i] >= 0.0f) {
      EXPECT_EQ(fp[i], 1) << i;
    }
  EXPECT_EQ(fp[0], 0);
  EXPECT_EQ(fp.back(), 0);
  EXPECT_LT(res->footprintPixels, kPx * kPx / 4);
}

// The known answer: the tumour's visibility at its centre pixel, before and after the
// iterations, matches a fine reference march (step 0.05 voxel) with the same factors; the
// requested 0.6 is reached within 3 iterations, visibility rises with each and part of the
// context stays.
TEST(VisibilityGuided, PhantomTumourMatchesFineReference) {
  const GuidedScene sc;
  const TransferFunction tf = headTf(0.3);
  const RayCaster caster(sc.head, tf, 2);
  const Camera cam = frontCamera(sc.head);
  const VisibilityParams p = petParams(0.6);
  auto vg = VisibilityGuided::make(caster, &*sc.pair, petTf(), p);
  ASSERT_TRUE(vg);
  const glm::ivec2 c = tumourPixel(sc.head, cam);
  const std::size_t at = static_cast<std::size_t>(c.y) * kPx + c.x;

  VisibilityParams none = p;
  none.iterations = 0;
  auto plainVg = VisibilityGuided::make(caster, &*sc.pair, petTf(), none);
  auto before = plainVg->render(cam, settings(0.25));
  ASSERT_TRUE(before);
  const double refBefore =
      referenceVisibility(sc, tf, vg->bins(), {}, cam, c.x, c.y, p.window, 0.05);
  ASSERT_GT(refBefore, 0.0);
  EXPECT_LT(refBefore, 0.5);  // the skull and brain hide it
  EXPECT_NEAR(before->visibilityMap[at], refBefore, 0.03);

  auto res = vg->render(cam, settings(0.25));
  ASSERT_TRUE(res) << res.error().message;
  EXPECT_TRUE(res->reached) << res->summary(p.visibility);
  EXPECT_GE(res->iterationsRun(), 1);
  EXPECT_LE(res->iterationsRun(), 3);
  EXPECT_GE(res->finalVisibility, 0.6);
  for (int i = 1; i <= res->iterationsRun(); ++i) {
    EXPECT_GT(res->iterations[i].visibility, res->iterations[i - 1].visibility);
    EXPECT_GT(res->iterations[i].contextKept, 0.0);
    EXPECT_LT(res->iterations[i].contextKept, 1.0);
  }
  const double refAfter =
      referenceVisibility(sc, tf, vg->bins(), res->roiFactors, cam, c.x, c.y, p.window, 0.05);
  EXPECT_NEAR(res->visibilityMap[at], refAfter, 0.03);
  EXPECT_GT(refAfter, refBefore + 0.1);
}

// Per-ray histograms also reach the requested visibility, with a different image from the
// ROI-wide one; pixels outside the ROI's rays are the plain image's.
TEST(VisibilityGuided, PerRayScopeAndPlainOutside) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(0.3), 2);
  const Camera cam = frontCamera(sc.head);
  VisibilityParams p = petParams(0.6);
  p.scope = HistogramScope::kRay;
  auto vg = VisibilityGuided::make(caster, &*sc.pair, petTf(), p);
  const auto plain = *caster.render(cam, settings());
  auto ray = vg->render(cam, settings(), plain);
  ASSERT_TRUE(ray);
  EXPECT_TRUE(ray->reached) << ray->summary(p.visibility);
  p.scope = HistogramScope::kRoi;
  auto roi = VisibilityGuided::make(caster, &*sc.pair, petTf(), p)->render(cam, settings(), plain);
  ASSERT_TRUE(roi);
  double diff = 0;
  std::int64_t roiPixels = 0;
  for (std::size_t i = 0; i < ray->visibilityMap.size(); ++i) {
    if (ray->visibilityMap[i] < 0.0f) {
      // No functional signal on this ray (in the footprint or not): the plain pixel.
      for (int k = 0; k < 4; ++k) EXPECT_EQ(ray->image.pixels[i * 4 + k], plain.pixels[i * 4 + k]);
      continue;
    }
    ++roiPixels;
    diff += std::abs(ray->image.pixels[i * 4] - roi->image.pixels[i * 4]);
  }
  EXPECT_GT(roiPixels, 10);
  EXPECT_GT(diff, 0.01);
}

// An ROI fully behind opaque bone has no visibility without modulation; the iterations open
// it; with e = 0 nothing changes, the requested level is not reached (said so after the
// maximum of iterations) and the part is discarded, its pixels the plain image's.
TEST(VisibilityGuided, BehindOpaqueBoneAndExponentZero) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(1.0), 2);
  const Camera cam = frontCamera(sc.head);
  VisibilityParams p = petParams(0.5);
  auto res = VisibilityGuided::make(caster, &*sc.pair, petTf(), p)->render(cam, settings());
  ASSERT_TRUE(res);
  EXPECT_LT(res->iterations[0].visibility, 0.02);
  // Opaque bone opens bin by bin (the first opaque sample takes all the visibility), so the
  // visibility rises slowly: above 0.03 after 3 iterations, more after 6.
  EXPECT_GT(res->iterations.back().visibility, 0.03) << res->summary(p.visibility);
  p.iterations = 6;
  auto six = VisibilityGuided::make(caster, &*sc.pair, petTf(), p)->render(cam, settings());
  ASSERT_TRUE(six);
  EXPECT_GT(six->iterations.back().visibility, res->iterations.back().visibility + 0.05)
      << six->summary(p.visibility);
  p.iterations = 3;
  p.exponent = 0.0;
  const auto plain = *caster.render(cam, settings());
  auto zero = VisibilityGuided::make(caster, &*sc.pair, petTf(), p)->render(cam, settings(), plain);
  ASSERT_TRUE(zero);
  EXPECT_FALSE(zero->reached);
  EXPECT_EQ(zero->iterationsRun(), 3);
  const std::string s = zero->summary(p.visibility);
  EXPECT_NE(s.find("not reached after 3 iterations"), std::string::npos) << s;
  EXPECT_NE(s.find("discarded"), std::string::npos) << s;
  ASSERT_EQ(zero->parts.size(), 1u);
  EXPECT_TRUE(zero->parts[0].discarded);
  EXPECT_EQ(zero->finalVisibility, 0.0);
  EXPECT_EQ(zero->image.pixels, plain.pixels);
}

// A requested visibility that cannot be reached (1 behind a skull and brain) stops at the
// maximum of iterations and says so.
TEST(VisibilityGuided, UnreachableStopsAtMaximum) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(0.3), 2);
  VisibilityParams p = petParams(1.0);
  p.iterations = 2;
  auto res = VisibilityGuided::make(caster, &*sc.pair, petTf(), p)
                 ->render(frontCamera(sc.head), settings());
  ASSERT_TRUE(res);
  EXPECT_FALSE(res->reached);
  EXPECT_EQ(res->iterationsRun(), 2);
  EXPECT_NE(res->summary(1.0).find("requested 1.000 not reached after 2 iterations"),
            std::string::npos);
}

// All histogram bins zero (nothing in front of a geometric ROI around a bead in empty space):
// the ROI is fully visible, no iteration runs, and the image is the plain one.
TEST(VisibilityGuided, AllBinsZeroNeedsNoIteration) {
  auto ph = makeBeadsPhantom({24, 24, 24}, glm::dvec3(1.0), {{{12, 12, 12}, 4.0, 1000.0}});
  ASSERT_TRUE(ph);
  const TransferFunction tf({{0, {1, 1, 1}}, {1000, {1, 1, 1}}}, {{0, 0}, {500, 0}, {1000, 0.5}});
  const RayCaster caster(ph->volume, tf, 2);
  VisibilityParams p;
  p.geometric = true;
  p.radii = {0.2, 0.2, 0.2};
  p.visibility = 1.0;
  const Camera cam = frontCamera(ph->volume, 24);
  const auto plain = *caster.render(cam, settings());
  auto res = VisibilityGuided::make(caster, nullptr, tf, p)->render(cam, settings(), plain);
  ASSERT_TRUE(res);
  EXPECT_TRUE(res->reached);
  EXPECT_EQ(res->iterationsRun(), 0);
  EXPECT_DOUBLE_EQ(res->finalVisibility, 1.0);
  EXPECT_EQ(res->image.pixels, plain.pixels);
}

// An ROI covering the whole screen (a close view into a geometric ROI around the brain): every
// pixel is an ROI ray, and the modulation raises the visibility everywhere.
TEST(VisibilityGuided, RoiCoveringTheWholeScreen) {
  const GuidedScene sc;
  const RayCaster caster(sc.head, headTf(0.3), 2);
  VisibilityParams p;
  p.geometric = true;
  p.radii = {0.3, 0.3, 0.3};
  p.visibility = 0.9;
  const Camera cam = frontCamera(sc.head, 16, 8.0);
  auto res = VisibilityGuided::make(caster, nullptr, petTf(), p)->render(cam, settings());
  ASSERT_TRUE(res) << res.error().message;
  EXPECT_EQ(res->footprintPixels, 16 * 16);
  EXPECT_EQ(res->roiRays, 16 * 16);
  EXPECT_GT(res->iterations.back().visibility, res->iterations[0].visibility + 0.1)
      << res->summary(p.visibility);
}

// Parameters out of range are refused, naming the option.
TEST(VisibilityGuided, ParameterRanges) {
  VisibilityParams p;
  p.window = {1, 2, 0};
  EXPECT_TRUE(checkVisibility(p));
  const auto refused = [](VisibilityParams q, const char* option) {
    auto ok = checkVisibility(q);
    ASSERT_FALSE(ok);
    EXPECT_NE(ok.error().message.find(option), std::string::npos) << ok.error().message;
  };
  VisibilityParams q = p;
  q.visibility = 1.5;
  refused(q, "--visibility");
  q = p;
  q.iterations = 11;
  refused(q, "--iterations");
  q = p;
  q.exponent = -1;
  refused(q, "--exponent");
  q = p;
  q.bins = 12;
  refused(q, "--bins");
  q = p;
  q.window = {3, 2, 0};
  refused(q, "--window");
  q = p;
  q.window.ramp = -1;
  refused(q, "--window");
}

}  // namespace
}  // namespace dc::volume

namespace dc::volume {
namespace {

TEST(VisibilityGuided, FixedFactorsReproduceTheIteratedImageInOnePass) {
  // Rendering with another render's cumulative factors takes one pass and gives its image; the
  // per-ray scope or a wrong bin count is refused.
  const GuidedScene sc;
  const TransferFunction tf = headTf(0.6);
  const RayCaster caster(sc.head, tf, 2);
  VisibilityParams p = petParams(1.0);  // never reached: every iteration runs
  p.iterations = 2;
  auto vg = VisibilityGuided::make(caster, &*sc.pair, petTf(), p);
  ASSERT_TRUE(vg) << vg.error().str();
  const Camera cam = frontCamera(sc.head);
  auto plain = caster.render(cam, settings());
  ASSERT_TRUE(plain);
  auto iterated = vg->render(cam, settings(), *plain);
  ASSERT_TRUE(iterated) << iterated.error().str();
  ASSERT_EQ(iterated->iterationsRun(), 2);
  auto fixed = vg->render(cam, settings(), *plain, &iterated->roiFactors);
  ASSERT_TRUE(fixed) << fixed.error().str();
  EXPECT_EQ(fixed->iterationsRun(), 1);
  EXPECT_EQ(fixed->roiFactors, iterated->roiFactors);
  EXPECT_NEAR(fixed->finalVisibility, iterated->finalVisibility, 1e-6);
  double maxDiff = 0;
  for (std::size_t i = 0; i < fixed->image.pixels.size(); ++i)
    maxDiff = std::max(
        maxDiff, static_cast<double>(std::abs(fixed->image.pixels[i] - iterated->image.pixels[i])));
  EXPECT_LT(maxDiff, 1e-6);
  const std::vector<float> wrong(3, 1.0f);
  EXPECT_FALSE(vg->render(cam, settings(), *plain, &wrong));
  VisibilityParams ray = p;
  ray.scope = HistogramScope::kRay;
  auto perRay = VisibilityGuided::make(caster, &*sc.pair, petTf(), ray);
  ASSERT_TRUE(perRay);
  EXPECT_FALSE(perRay->render(cam, settings(), *plain, &iterated->roiFactors));
}

}  // namespace
}  // namespace dc::volume
