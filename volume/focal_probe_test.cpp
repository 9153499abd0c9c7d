// Seed 001's focal probe: the blend (eq. 8–10), the focus and context styles (eq. 1–2, 5,
// 11–16) and renders with the probe, with the numerical edge cases of issue 18 item 7.
#include "volume/focal_probe.h"

#include <cmath>

#include <gtest/gtest.h>

#include "volume/probe_test_cases.h"
#include "volume/seed000_test_scene.h"

namespace dc::volume {
namespace {

using testing::faceOnCamera;
using testing::shellVolume;

RenderSettings shaded() {
  RenderSettings s;
  s.shading = true;
  s.sampleStep = 1.0;
  s.threads = 2;
  return s;
}

TransferFunction shellTf() {
  return TransferFunction({{0.0, {0.9, 0.8, 0.7}}, {1.0, {1.0, 1.0, 1.0}}},
                          {{0.0, 0.0}, {0.55, 0.0}, {0.8, 0.25}, {1.0, 0.5}});
}

bool allFinite(const Image& im) {
  for (const float v : im.pixels)
    if (!std::isfinite(v)) return false;
  return true;
}

Image renderProbe(const RayCaster& rc, const FocalProbe& probe, const Camera& cam,
                  const RenderSettings& s) {
  return *rc.render(cam, s, probe.hooks(cam, s));
}

// g_β(0) = 0, g_β(1) = 1, β = 0 is the identity, β < 0 rises faster (the paper's smooth
// transition), and a very negative or positive β stays finite and monotone.
TEST(FocalProbe, SchlickGainEndsAndShape) {
  for (const double b : {-100.0, -20.0, -2.0, 0.0, 2.0, 100.0}) {
    EXPECT_EQ(schlickGain(0.0, b), 0.0) << b;
    EXPECT_EQ(schlickGain(1.0, b), 1.0) << b;
    double last = 0.0;
    for (double t = 0.05; t < 1.0; t += 0.05) {
      const double g = schlickGain(t, b);
      ASSERT_TRUE(std::isfinite(g));
      EXPECT_GE(g, last);
      last = g;
    }
  }
  for (double t = 0.0; t <= 1.0; t += 0.125) EXPECT_NEAR(schlickGain(t, 0.0), t, 1e-15);
  EXPECT_GT(schlickGain(0.25, -2.0), 0.25);
  EXPECT_NEAR(schlickGain(0.25, -2.0), 0.25 / (std::exp(-2.0) * 0.75 + 0.25), 1e-15);
  EXPECT_GT(schlickGain(1e-6, -100.0), 0.999);  // a step just after the plateau
}

// d_i is 1 on the plateau ‖P‖ ≤ ρ, falls by 1 − g_β to 0 at the rim and is 0 outside; ρ = 0
// has no plateau and ρ = 1 makes the whole probe focus.
TEST(FocalProbe, FocusFractionPlateauAndRim) {
  EXPECT_EQ(focusFraction(0.0, 0.55, -2), 1.0);
  EXPECT_EQ(focusFraction(0.55, 0.55, -2), 1.0);
  EXPECT_NEAR(focusFraction(1.0, 0.55, -2), 0.0, 1e-15);
  EXPECT_EQ(focusFraction(1.01, 0.55, -2), 0.0);
  EXPECT_EQ(focusFraction(std::nan(""), 0.55, -2), 0.0);
  EXPECT_NEAR(focusFraction(0.775, 0.55, 0.0), 0.5, 1e-12);
  EXPECT_EQ(focusFraction(0.0, 0.0, -2), 1.0);
  EXPECT_NEAR(focusFraction(0.5, 0.0, 0.0), 0.5, 1e-12);
  EXPECT_EQ(focusFraction(0.999, 1.0, -2), 1.0);
  EXPECT_EQ(focusFraction(1.0, 1.0, -2), 1.0);
  EXPECT_EQ(smoothstep(0.01, 0.015, 0.95), 0.0);
  EXPECT_EQ(smoothstep(0.96, 0.015, 0.95), 1.0);
  EXPECT_NEAR(smoothstep(0.4825, 0.015, 0.95), 0.5, 1e-12);
}

// h is 0 on rays through the focus, 1 at the rim, rising in between; the parallel camera's
// limit is (m² − ρ²)/(1 − ρ²), and the eye inside the probe (k = 1) is finite.
TEST(FocalProbe, ViewTransparencyRisesToTheRim) {
  for (const double k : {0.0, 1e-9, 0.3, 0.9, 1.0}) {
    EXPECT_EQ(viewTransparency(0.3, 0.5, k), 0.0);
    EXPECT_EQ(viewTransparency(0.5, 0.5, k), 0.0);
    EXPECT_EQ(viewTransparency(1.0, 0.5, k), 1.0);
    double last = 0.0;
    for (double m = 0.55; m < 1.0; m += 0.05) {
      const double h = viewTransparency(m, 0.5, k);
      ASSERT_TRUE(std::isfinite(h));
      EXPECT_GT(h, last);
      last = h;
    }
  }
  EXPECT_NEAR(viewTransparency(0.75, 0.5, 0.0), (0.5625 - 0.25) / 0.75, 1e-12);
  // Against eq. 16 written with angles for a sphere of angular radius 30°.
  const double k = 0.5, phiO = std::asin(k), phiF = std::asin(0.5 * k), th = std::asin(0.8 * k);
  EXPECT_NEAR(viewTransparency(0.8, 0.5, k),
              (std::cos(phiF) - std::cos(th)) / (std::cos(phiF) - std::cos(phiO)), 1e-12);
  EXPECT_EQ(viewTransparency(0.9, 1.0, 0.5), 0.0);  // ρ = 1: no context
}

// The styles: silhouettes darken the focus where the gradient is strong and faces sideways
// (eq. 11–12), the context is transparent on rays through the focus (h = 0) and shows only
// silhouettes towards the rim (eq. 15), and a zero gradient gives no NaN.
TEST(FocalProbe, FocusAndContextStyles) {
  const Volume v = shellVolume(16);
  const FocalProbe probe(v, ProbeParams{});
  const RenderSettings s = shaded();
  const glm::vec4 rgba(0.4f, 0.4f, 0.4f, 0.5f);
  const glm::vec3 toEye(0, 0, 1);
  const float gm = static_cast<float>(probe.gradientMax());
  ASSERT_GT(gm, 0.0f);
  const glm::vec3 facing(0, 0, gm), side(gm, 0, 0.05f * gm);
  // Focus (d = 1): facing the eye no darkening, sideways dark (s → 1).
  const glm::vec4 fFacing = probe.shadeSample(rgba, facing, facing, toEye, 1.0f, 0.0f, s);
  const glm::vec4 fSide = probe.shadeSample(rgba, side, side, toEye, 1.0f, 0.0f, s);
  EXPECT_GT(fFacing.r, 0.1f);
  EXPECT_LT(fSide.r / fSide.a, 0.05f);
  // Context (d = 0): h = 0 transparent; h = 1 only the silhouette shows.
  EXPECT_EQ(probe.shadeSample(rgba, side, side, toEye, 0.0f, 0.0f, s).a, 0.0f);
  EXPECT_GT(probe.shadeSample(rgba, side, side, toEye, 0.0f, 1.0f, s).a, 0.1f);
  EXPECT_LT(probe.shadeSample(rgba, facing, facing, toEye, 0.0f, 1.0f, s).a, 1e-6f);
  // A weak gradient has w ≈ 0: no silhouette.
  EXPECT_LT(probe.shadeSample(rgba, 0.005f * side, side, toEye, 0.0f, 1.0f, s).a, 1e-6f);
  // Relief: the smoothed normal tilted from the gradient lights the sample more than without.
  const glm::vec3 tilted(0.3f * gm, 0, gm);
  EXPECT_GT(probe.shadeSample(rgba, facing, tilted, toEye, 1.0f, 0.0f, s).a,
            probe.shadeSample(rgba, facing, facing, toEye, 1.0f, 0.0f, s).a);
  // Zero and non-finite gradients: finite output, unshaded focus, no context.
  for (const glm::vec3 g : {glm::vec3(0.0f), glm::vec3(std::nanf(""), 0, 0)}) {
    for (const float d : {0.0f, 0.5f, 1.0f}) {
      const glm::vec4 out = probe.shadeSample(rgba, g, g, toEye, d, 1.0f, s);
      for (int c = 0; c < 4; ++c) ASSERT_TRUE(std::isfinite(out[c])) << d;
      EXPECT_NEAR(out.a, d * rgba.a, 1e-6f);
    }
  }
}

// Outside the probe's screen footprint the render equals plain shaded DVR exactly; inside
// the probe the image differs (the shells in front are clipped).
TEST(FocalProbe, OnlyTheFootprintChanges) {
  const Volume v = shellVolume(48);
  const RayCaster rc(v, shellTf(), 2);
  const Camera cam = faceOnCamera(v, 96);
  const RenderSettings s = shaded();
  const Image plain = *rc.render(cam, s);
  ProbeParams p;
  p.centre = {0.35, 0.6, 0.5};
  p.size = {0.2, 0.2, 0.2};
  const FocalProbe probe(v, p);
  const Image im = renderProbe(rc, probe, cam, s);
  ASSERT_TRUE(allFinite(im));
  const glm::ivec4 f = probe.screenFootprint(cam);
  ASSERT_GT(f.z - f.x, 4);
  EXPECT_LT(f.z - f.x, 60);
  double inside = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const bool in = x >= f.x && x < f.z && y >= f.y && y < f.w;
      for (int c = 0; c < 4; ++c) {
        const float a = im.at(x, y, c), b = plain.at(x, y, c);
        if (in) {
          inside = std::max(inside, static_cast<double>(std::abs(a - b)));
        } else {
          ASSERT_EQ(a, b) << x << "," << y;
        }
      }
    }
  EXPECT_GT(inside, 0.05);
}

// Edge cases render without NaN or Inf: the probe outside the volume (then the image is the
// plain render), ρ = 0 and 1, β = 0 and −100, p = q = 64, p = 1 and q = 200, the eye inside
// the probe and a probe smaller than a voxel.
TEST(FocalProbe, EdgeCasesRenderFinite) {
  const Volume v = shellVolume(24);
  const RayCaster rc(v, shellTf(), 2);
  const Camera cam = faceOnCamera(v, 48);
  const RenderSettings s = shaded();
  const Image plain = *rc.render(cam, s);
  ProbeParams outside;
  outside.centre = {3.0, 0.5, 0.5};
  EXPECT_EQ(testing::maxDiff(renderProbe(rc, FocalProbe(v, outside), cam, s), plain), 0.0);
  ProbeParams behind;  // behind the volume on the view axis: nothing to clip towards
  behind.centre = {0.5, 0.5, -2.0};
  EXPECT_EQ(testing::maxDiff(renderProbe(rc, FocalProbe(v, behind), cam, s), plain), 0.0);
  std::vector<ProbeParams> cases = testing::probeEdgeCases();
  cases.resize(8);
  cases[6].size = {1e-3, 1e-3, 1e-3};  // 1/40 of a voxel
  // faceOnCamera's eye is 0.5/tan 20° = 1.37 edges in front of the box: inside this probe,
  // which reaches into the volume's front half.
  cases[7].centre = {0.5, 0.5, 2.37};
  cases[7].size = {1.5, 1.5, 1.5};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const FocalProbe probe(v, cases[i]);
    const Image im = renderProbe(rc, probe, cam, s);
    EXPECT_TRUE(allFinite(im)) << "case " << i;
  }
  // The sub-voxel probe changes at most the few rays that meet it.
  const Image tiny = renderProbe(rc, FocalProbe(v, cases[6]), cam, s);
  int changed = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) changed += tiny.at(x, y, 0) != plain.at(x, y, 0) ? 1 : 0;
  EXPECT_LE(changed, 4);
}

// The probe at the volume's centre shows the inner shells that plain DVR hides: the centre
// pixel's colour comes from deeper (clipping), and the render converges with the step.
TEST(FocalProbe, RevealsTheInsideAndConvergesWithTheStep) {
  const Volume v = shellVolume(40);
  const RayCaster rc(v, shellTf(), 2);
  const Camera cam = faceOnCamera(v, 64);
  RenderSettings s = shaded();
  const FocalProbe probe(v, ProbeParams{});
  const Image coarse = renderProbe(rc, probe, cam, s);
  s.sampleStep = 0.125;
  const Image fine = renderProbe(rc, probe, cam, s);
  const Image plainFine = *rc.render(cam, s);
  EXPECT_LT(testing::maxDiff(coarse, fine), 0.2);
  EXPECT_GT(testing::maxDiff(fine, plainFine), 0.05);
}

}  // namespace
}  // namespace dc::volume
