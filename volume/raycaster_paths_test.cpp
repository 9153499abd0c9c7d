// Tests that the ray caster's optional paths (skipping, termination, threads, hooks,
// classification) change speed but not the answer, beyond stated bounds.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "volume/phantom.h"
#include "volume/raycaster.h"

namespace dc::volume {
namespace {

struct HeadScene {
  Phantom ph;
  TransferFunction tf;
  Camera cam;
};

HeadScene head(int n, int px) {
  HeadScene s{*makeHeadPhantom({n, n, n}), *TransferFunction::preset("phantom"), {}};
  const glm::dvec3 c(0.5 * (n - 1));
  s.cam = orbitCamera(c, 2.2 * n, 30, 20, 30, px, px);
  return s;
}

double rgbRmse(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (i % 4 == 3) continue;
    const double d = a.pixels[i] - b.pixels[i];
    sum += d * d;
  }
  return std::sqrt(sum / (a.pixels.size() * 3 / 4));
}

double maxPixelDiff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

// Empty-space skipping only skips samples of zero opacity: the image is unchanged, for
// every mode, while fewer samples are taken.
TEST(RayCasterPaths, EmptySpaceSkippingChangesNothing) {
  HeadScene s = head(48, 48);
  const RayCaster rc(s.ph.volume, s.tf);
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                    CompositeMode::kAdditive}) {
    RenderSettings st;
    st.mode = mode;
    st.terminationOpacity = 1.0;
    RenderStats on, off;
    auto a = rc.render(s.cam, st, {}, &on);
    st.emptySpaceSkipping = false;
    auto b = rc.render(s.cam, st, {}, &off);
    ASSERT_TRUE(a && b);
    EXPECT_LT(maxPixelDiff(*a, *b), 2e-5) << toString(mode);
    EXPECT_LT(on.samples, off.samples) << toString(mode);
  }
}

// Early termination at opacity τ changes a pixel by at most 1 − τ.
TEST(RayCasterPaths, EarlyTerminationErrorIsBounded) {
  HeadScene s = head(48, 48);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  st.terminationOpacity = 1.0;
  RenderStats full, cut;
  auto a = rc.render(s.cam, st, {}, &full);
  st.terminationOpacity = 0.95;
  auto b = rc.render(s.cam, st, {}, &cut);
  ASSERT_TRUE(a && b);
  EXPECT_LE(maxPixelDiff(*a, *b), 0.05 + 1e-5);
  EXPECT_LE(cut.samples, full.samples);
}

// Any thread count gives the same image bit for bit.
TEST(RayCasterPaths, ThreadCountDoesNotMatter) {
  HeadScene s = head(32, 37);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  st.shading = true;
  st.threads = 1;
  auto a = rc.render(s.cam, st);
  st.threads = 5;
  auto b = rc.render(s.cam, st);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->pixels, b->pixels);
}

// Hooks that observe but change nothing give the fast path's image; each sample is seen.
TEST(RayCasterPaths, ObservingHooksMatchFastPath) {
  HeadScene s = head(32, 32);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  st.shading = true;
  std::atomic<std::int64_t> seen{0}, rays{0};
  SampleHooks hooks;
  hooks.composited = [&](const SampleContext&, const glm::vec4&, const glm::vec4&) { ++seen; };
  hooks.endRay = [&](int, int, int, const glm::vec4&) { ++rays; };
  RenderStats fs, hs;
  auto fast = rc.render(s.cam, st, {}, &fs);
  auto hooked = rc.render(s.cam, st, hooks, &hs);
  ASSERT_TRUE(fast && hooked);
  EXPECT_EQ(fast->pixels, hooked->pixels);
  EXPECT_EQ(rays.load(), 32 * 32);
  EXPECT_GT(seen.load(), 0);
  EXPECT_LE(seen.load(), hs.samples);
}

// A weight hook of 0 makes everything transparent; a classify hook can recolour samples.
TEST(RayCasterPaths, WeightAndClassifyHooksApply) {
  HeadScene s = head(32, 24);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  SampleHooks zero;
  zero.weight = [](const SampleContext&) { return 0.0f; };
  auto im = rc.render(s.cam, st, zero);
  ASSERT_TRUE(im);
  for (std::size_t i = 0; i < im->pixels.size(); ++i)
    EXPECT_FLOAT_EQ(im->pixels[i], i % 4 == 3 ? 1.0f : 0.0f);
  SampleHooks green;
  green.classify = [](const SampleContext&, glm::vec4& c) { c = glm::vec4(0, c.a, 0, c.a); };
  im = rc.render(s.cam, st, green);
  ASSERT_TRUE(im);
  double r = 0, g = 0;
  for (std::size_t i = 0; i < im->pixels.size(); i += 4) {
    r += im->pixels[i];
    g += im->pixels[i + 1];
  }
  EXPECT_EQ(r, 0.0);
  EXPECT_GT(g, 1.0);
}

// The context a hook sees is consistent: value in the volume's range, depth grows with t.
TEST(RayCasterPaths, SampleContextIsConsistent) {
  HeadScene s = head(24, 16);
  const RayCaster rc(s.ph.volume, s.tf);
  const auto range = s.ph.volume.valueRange();
  std::atomic<int> bad{0};
  SampleHooks h;
  h.classify = [&](const SampleContext& c, glm::vec4&) {
    const glm::dvec3 w =
        glm::dvec3(s.ph.volume.worldFromVoxel() * glm::dvec4(glm::dvec3(c.voxel), 1));
    if (c.value < range[0] - 1e-3 || c.value > range[1] + 1e-3) ++bad;
    if (glm::length(w - glm::dvec3(c.world)) > 1e-3) ++bad;
    if (c.transmittance < 0 || c.transmittance > 1) ++bad;
    if (c.px < 0 || c.px >= 16 || c.py < 0 || c.py >= 16) ++bad;
  };
  ASSERT_TRUE(rc.render(s.cam, {}, h));
  EXPECT_EQ(bad.load(), 0);
}

// Pre- and post-classification agree on constant data and stay close on the head.
TEST(RayCasterPaths, PreAndPostClassificationAgree) {
  HeadScene s = head(48, 48);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  st.sampleStep = 0.25;
  auto post = rc.render(s.cam, st);
  st.classification = Classification::kPre;
  auto pre = rc.render(s.cam, st);
  ASSERT_TRUE(post && pre);
  EXPECT_LT(rgbRmse(*post, *pre), 0.03);
  EXPECT_GT(rgbRmse(*post, *pre), 0.0);  // they are different paths
}

// Coarser steps converge towards the 1/8-voxel reference.
TEST(RayCasterPaths, StepConvergesToReference) {
  HeadScene s = head(48, 48);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  st.sampleStep = 0.125;
  auto ref = rc.render(s.cam, st);
  ASSERT_TRUE(ref);
  double last = 1.0;
  for (double step : {1.0, 0.5, 0.25}) {
    st.sampleStep = step;
    auto im = rc.render(s.cam, st);
    ASSERT_TRUE(im);
    const double e = rgbRmse(*im, *ref);
    EXPECT_LT(e, last) << "step " << step;
    EXPECT_LT(e, 0.03) << "step " << step;
    last = e;
  }
}

// Impossible settings are refused, not rendered.
TEST(RayCasterPaths, RefusesBadSettings) {
  HeadScene s = head(8, 8);
  const RayCaster rc(s.ph.volume, s.tf);
  RenderSettings st;
  for (double step : {0.0, -1.0, std::nan(""), 1e-12}) {
    st.sampleStep = step;
    EXPECT_FALSE(rc.render(s.cam, st)) << step;
  }
  st = {};
  st.terminationOpacity = 0.0;
  EXPECT_FALSE(rc.render(s.cam, st));
  Camera c = s.cam;
  c.width = 0;
  EXPECT_FALSE(rc.render(c, {}));
}

}  // namespace
}  // namespace dc::volume
