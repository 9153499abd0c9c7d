// Tests that the AVX2 packet ray march gives the scalar march's image to float rounding, on
// the golden scenes (the texture stack's, tests/data/golden/) in every compositing mode,
// shaded and unshaded, for every stored type, and that hooks keep the scalar march.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "volume/base/format.h"
#include "volume/base/sanitized.h"
#include "volume/focal_probe.h"
#include "volume/phantom.h"
#include "volume/probe_test_cases.h"
#include "volume/ray_packet.h"
#include "volume/raycaster.h"
#include "volume/superquadric.h"

namespace dc::volume {
namespace {

// Per channel, straight RGBA on [0, 1]. Both marches place samples and round every operation
// alike (no FMA contraction in the packet's file), so the images are bit-identical with GCC;
// the bound leaves room for a compiler that orders a sum differently.
constexpr double kTolerance = 1e-6;

double maxDiff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

struct Scene {
  Volume volume;
  TransferFunction tf;
};

// The golden images' scene: the 32³ head phantom (or a finer one), its transfer function per
// mode (the negated head for MinIP, a ramp for additive), stored as `type`.
Scene goldenScene(int n, CompositeMode mode, ScalarType type) {
  auto ph = makeHeadPhantom({n, n, n});
  EXPECT_TRUE(ph);
  TransferFunction tf = *TransferFunction::preset("phantom");
  auto src = ph->volume.voxels<std::int16_t>();
  if (mode == CompositeMode::kAdditive) {
    tf = TransferFunction({{-1000, glm::dvec3(1)}}, {{-1000, 0}, {0, 0.5}, {2500, 1.0}});
  } else if (mode == CompositeMode::kMinip) {
    for (auto& v : src) v = static_cast<std::int16_t>(-v);
    tf = TransferFunction({{-2500, {1, 1, 0.5}}, {-1000, {0.6, 0.3, 0.3}}, {0, {0.1, 0.1, 0.2}}},
                          {{-2500, 1.0}, {1000, 0.5}});
  }
  if (type == ScalarType::kI16) return {std::move(ph->volume), tf};
  // Other types hold (HU + 2500)/scale so that every value fits; the scaling maps them back.
  auto v = Volume::allocate(ph->volume.dims(), type, "head phantom");
  EXPECT_TRUE(v);
  const double scale = type == ScalarType::kU8 ? 6000.0 / 255.0 : 1.0;
  const auto fill = [&]<class T>(std::span<T> dst) {
    for (std::size_t i = 0; i < dst.size(); ++i)
      dst[i] = static_cast<T>(std::lround((src[i] + 2500.0) / scale));
  };
  if (type == ScalarType::kU8) {
    fill(v->voxels<std::uint8_t>());
  } else if (type == ScalarType::kU16) {
    fill(v->voxels<std::uint16_t>());
  } else {
    fill(v->voxels<float>());
  }
  v->setWorldFromVoxel(ph->volume.worldFromVoxel());
  v->setScaling({scale, -2500.0});
  return {std::move(*v), tf};
}

struct Case {
  CompositeMode mode;
  bool shading;
  DepthCue cue;
  double azimuth;
};

// The golden images' cases, and each mode shaded and unshaded.
std::vector<Case> cases() {
  std::vector<Case> out{{CompositeMode::kDvr, true, DepthCue::kChromo, 200.0},
                        {CompositeMode::kMip, false, DepthCue::kAtmos, 300.0}};
  const double azimuth[] = {30.0, 30.0, 75.0, 0.0};
  int i = 0;
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                    CompositeMode::kAdditive}) {
    for (bool shading : {false, true}) out.push_back({mode, shading, DepthCue::kNone, azimuth[i]});
    ++i;
  }
  return out;
}

RenderSettings settingsFor(const Case& c) {
  RenderSettings s;
  s.mode = c.mode;
  s.shading = c.shading;
  s.depthCue.cue = c.cue;
  s.threads = 2;
  return s;
}

// Every mode, shaded and unshaded, with and without a depth cue, every stored type, at the
// golden size (32³, 64²) and a finer one (64³, 96², mostly interior samples): the packet
// march's image equals the scalar one's within float rounding.
TEST(RayPacket, MatchesScalarOnGoldenScenes) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  double worst = 0;
  for (int n : {32, 64}) {
    const int px = n == 32 ? 64 : 96;
    const double c = 0.5 * (n - 1);
    for (const Case& k : cases()) {
      for (auto type : {ScalarType::kI16, ScalarType::kU8, ScalarType::kU16, ScalarType::kF32}) {
        // Under the sanitizers the finer scene runs for one type (the golden one has all four).
        if (kSanitizedBuild && n == 64 && type != ScalarType::kI16) continue;
        Scene sc = goldenScene(n, k.mode, type);
        RayCaster rc(sc.volume, sc.tf);
        const Camera cam = orbitCamera({c, c, c}, 62.0 * n / 32.0, k.azimuth, 20.0, 30.0, px, px);
        const RenderSettings s = settingsFor(k);
        rc.setIsa(RayIsa::kScalar);
        auto scalar = rc.render(cam, s);
        rc.setIsa(RayIsa::kAvx2);
        RenderStats st;
        auto packet = rc.render(cam, s, {}, &st);
        ASSERT_TRUE(scalar && packet);
        const double d = maxDiff(*scalar, *packet);
        worst = std::max(worst, d);
        const std::string what =
            strf("%s %s %s cue %d, %d^3 at %d^2: max |diff| %.2e",
                 std::string(toString(k.mode)).c_str(), k.shading ? "shaded" : "unshaded",
                 std::string(toString(type)).c_str(), static_cast<int>(k.cue), n, px, d);
        EXPECT_LE(d, kTolerance) << what;
        EXPECT_GT(st.samples, 0) << what;
        if (type == ScalarType::kI16 && n == 64) std::printf("%s\n", what.c_str());
      }
    }
  }
  RecordProperty("max_abs_diff", strf("%.3e", worst));
  std::printf("packet vs scalar, worst max |diff| per pixel channel: %.3e\n", worst);
}

// With hooks set the packet march is not used: the image is the scalar march's, exactly,
// and (for a hook that changes nothing) the hook-free packet image within rounding.
TEST(RayPacket, HooksKeepTheScalarMarch) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                    CompositeMode::kAdditive}) {
    for (bool shading : {false, true}) {
      Scene sc = goldenScene(48, mode, ScalarType::kI16);
      RayCaster rc(sc.volume, sc.tf);
      const Camera cam = orbitCamera({23.5, 23.5, 23.5}, 93.0, 40.0, 20.0, 30.0, 80, 80);
      RenderSettings s = settingsFor({mode, shading, DepthCue::kNone, 40.0});
      SampleHooks hooks;
      hooks.weight = [](const SampleContext&) { return 1.0f; };
      rc.setIsa(RayIsa::kScalar);
      auto scalarHooked = rc.render(cam, s, hooks);
      rc.setIsa(RayIsa::kAvx2);
      auto packetHooked = rc.render(cam, s, hooks);
      auto packetFree = rc.render(cam, s);
      ASSERT_TRUE(scalarHooked && packetHooked && packetFree);
      EXPECT_EQ(maxDiff(*scalarHooked, *packetHooked), 0.0) << toString(mode) << shading;
      EXPECT_LE(maxDiff(*packetHooked, *packetFree), kTolerance) << toString(mode) << shading;
    }
  }
}

// The packet march honours the scalar march's switches: without empty-space skipping or
// with early termination off the image stays the scalar one's, and skipping takes fewer
// samples.
TEST(RayPacket, SkippingAndTerminationAsScalar) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  Scene sc = goldenScene(64, CompositeMode::kDvr, ScalarType::kU8);
  RayCaster rc(sc.volume, sc.tf);
  const Camera cam = orbitCamera({31.5, 31.5, 31.5}, 124.0, 30.0, 20.0, 30.0, 96, 96);
  for (bool skip : {true, false}) {
    for (double termination : {0.99, 1.0}) {
      RenderSettings s = settingsFor({CompositeMode::kDvr, true, DepthCue::kNone, 30.0});
      s.emptySpaceSkipping = skip;
      s.terminationOpacity = termination;
      rc.setIsa(RayIsa::kScalar);
      auto scalar = rc.render(cam, s);
      rc.setIsa(RayIsa::kAvx2);
      auto packet = rc.render(cam, s);
      ASSERT_TRUE(scalar && packet);
      EXPECT_LE(maxDiff(*scalar, *packet), kTolerance) << skip << " " << termination;
    }
  }
  RenderSettings s = settingsFor({CompositeMode::kDvr, false, DepthCue::kNone, 30.0});
  RenderStats on, off;
  ASSERT_TRUE(rc.render(cam, s, {}, &on));
  s.emptySpaceSkipping = false;
  ASSERT_TRUE(rc.render(cam, s, {}, &off));
  EXPECT_LT(on.samples, off.samples);
  EXPECT_GT(on.skippedCells, 0);
}

// A sparse scene (a few small bright blobs in a 128³ volume, mostly empty space): the packet
// march's block jumps over empty cells leave the image bit for bit the scalar march's, in
// DVR and additive, shaded and not, and take far fewer jumps than there are empty cells.
TEST(RayPacket, BlockJumpsOverEmptySpaceKeepTheImage) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  const int n = 128;
  auto v = Volume::allocate({n, n, n}, ScalarType::kU8, "blobs");
  ASSERT_TRUE(v);
  auto vox = v->voxels<std::uint8_t>();
  const glm::vec3 centres[] = {{30, 40, 50}, {90, 70, 60}, {64, 100, 20}, {2, 64, 125}};
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        for (const glm::vec3& c : centres) {
          const float r = glm::length(glm::vec3(x, y, z) - c);
          if (r < 6.0f)
            vox[x + n * (y + static_cast<std::size_t>(n) * z)] =
                static_cast<std::uint8_t>(255.0f * (1.0f - r / 6.0f));
        }
  const TransferFunction tf({{0, glm::dvec3(1, 0.8, 0.6)}, {255, glm::dvec3(1)}},
                            {{0, 0}, {40, 0}, {120, 0.4}, {255, 0.9}});
  RayCaster rc(*v, tf);
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kAdditive}) {
    for (bool shading : {false, true}) {
      for (double azimuth : {0.0, 33.0, 101.0}) {
        const Camera cam = orbitCamera({63.5, 63.5, 63.5}, 260.0, azimuth, 27.0, 30.0, 96, 80);
        RenderSettings s = settingsFor({mode, shading, DepthCue::kNone, azimuth});
        s.sampleStep = azimuth == 33.0 ? 2.5 : 1.0;
        RenderStats scalarStats, packetStats;
        rc.setIsa(RayIsa::kScalar);
        auto scalar = rc.render(cam, s, {}, &scalarStats);
        rc.setIsa(RayIsa::kAvx2);
        auto packet = rc.render(cam, s, {}, &packetStats);
        ASSERT_TRUE(scalar && packet);
        EXPECT_EQ(maxDiff(*scalar, *packet), 0.0) << toString(mode) << shading << azimuth;
        double alpha = 0;
        for (std::size_t i = 3; i < packet->pixels.size(); i += 4) alpha += packet->pixels[i];
        EXPECT_GT(alpha, 1.0) << "the blobs are seen";
        EXPECT_LT(3 * packetStats.skippedCells, scalarStats.skippedCells)
            << toString(mode) << shading << azimuth;
      }
    }
  }
}

double rmse(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    const double d = a.pixels[i] - b.pixels[i];
    sum += d * d;
  }
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(a.pixels.size(), 1)));
}

bool allFinite(const Image& im) {
  return std::all_of(im.pixels.begin(), im.pixels.end(), [](float v) { return std::isfinite(v); });
}

// Seed 001's probe in the packet's lanes against the scalar march's hooks, for every stored
// type, in DVR and additive, over issue 18's edge cases: ρ = 0 and 1, β = 0 and −100,
// p = q = 64, p = 1 with q = 200, a sub-voxel probe, a turned ellipsoid, the eye inside the
// probe and a probe outside the volume. The lanes evaluate the powers with polynomials where
// the scalar code calls libm, so the images agree to float rounding almost everywhere; a
// sample whose pq-norm rounds to the other side of the rim may change one pixel more.
TEST(RayPacket, FocalProbeInLanesMatchesTheScalarProbe) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  std::vector<ProbeParams> probes(1);
  probes[0].centre = {0.5, 0.55, 0.5};
  for (const ProbeParams& p : testing::probeEdgeCases()) probes.push_back(p);  // 1 … 6
  probes.resize(11);
  probes[7].size = glm::dvec3(4e-3);  // a fifth of a voxel
  probes[8].size = {0.35, 0.15, 0.25};
  probes[8].rotationDeg = {20, -35, 60};
  probes[8].p = 3.0;
  probes[9].size = glm::dvec3(2.5);  // the eye, 93 units from the centre, is inside
  probes[10].centre = {3.0, 0.5, 0.5};
  double worstRmse = 0, worstMax = 0;
  for (auto type : {ScalarType::kI16, ScalarType::kU8, ScalarType::kU16, ScalarType::kF32}) {
    for (auto mode : {CompositeMode::kDvr, CompositeMode::kAdditive}) {
      // Under the sanitizers: i16 in both modes and u8 in DVR, at a smaller image (the
      // types differ only in their gathers, which the golden scenes cover).
      const bool few =
          type == ScalarType::kI16 || (type == ScalarType::kU8 && mode == CompositeMode::kDvr);
      if (kSanitizedBuild && !few) continue;
      const int px = kSanitizedBuild ? 48 : 80;
      Scene sc = goldenScene(48, mode, type);
      RayCaster rc(sc.volume, sc.tf);
      const Camera cam = orbitCamera({23.5, 23.5, 23.5}, 93.0, 40.0, 20.0, 30.0, px, px);
      RenderSettings s = settingsFor({mode, true, DepthCue::kNone, 40.0});
      s.sampleStep = 0.7;
      auto plain = rc.render(cam, s);
      ASSERT_TRUE(plain);
      for (std::size_t i = 0; i < probes.size(); ++i) {
        const FocalProbe probe(sc.volume, probes[i]);
        const SampleHooks hooks = probe.hooks(cam, s);
        RenderStats scalarStats, packetStats;
        rc.setIsa(RayIsa::kScalar);
        auto scalar = rc.render(cam, s, hooks, &scalarStats);
        rc.setIsa(RayIsa::kAvx2);
        auto packet = rc.render(cam, s, hooks, &packetStats);
        ASSERT_TRUE(scalar && packet);
        const std::string what = strf("probe %zu, %s, %s", i, std::string(toString(type)).c_str(),
                                      std::string(toString(mode)).c_str());
        ASSERT_TRUE(allFinite(*packet)) << what;
        EXPECT_EQ(scalarStats.packetRays, 0) << what;
        EXPECT_EQ(packetStats.packetRays, packetStats.rays) << what;
        // The packet leaves out last partial samples in empty cells (they add nothing).
        EXPECT_LE(packetStats.samples, scalarStats.samples) << what;
        EXPECT_GT(packetStats.samples, scalarStats.samples * 9 / 10) << what;
        const double e = rmse(*scalar, *packet), m = maxDiff(*scalar, *packet);
        worstRmse = std::max(worstRmse, e);
        worstMax = std::max(worstMax, m);
        EXPECT_LE(e, 1e-5) << what;
        EXPECT_LE(m, 0.02) << what;
        // The probe shows: every one but the sub-voxel one changes the image, and the one
        // outside the volume changes nothing.
        if (i == 10) {
          EXPECT_EQ(maxDiff(*packet, *plain), 0.0) << what;
        } else if (i != 7) {
          EXPECT_GT(maxDiff(*packet, *plain), 0.02) << what;
        }
      }
    }
  }
  RecordProperty("worst_rmse", strf("%.3e", worstRmse));
  std::printf("probe in lanes vs scalar hooks: worst RMSE %.3e, worst max |diff| %.3e\n", worstRmse,
              worstMax);
}

// The lanes' probe under a depth cue (applied after its styles, as the scalar march does) and
// unshaded (only the clipping then acts, in both marches).
TEST(RayPacket, FocalProbeInLanesWithDepthCueOrUnshaded) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  Scene sc = goldenScene(40, CompositeMode::kDvr, ScalarType::kI16);
  RayCaster rc(sc.volume, sc.tf);
  const Camera cam = orbitCamera({19.5, 19.5, 19.5}, 80.0, 30.0, 20.0, 30.0, 64, 64);
  const FocalProbe probe(sc.volume, ProbeParams{});
  for (const Case& k : {Case{CompositeMode::kDvr, true, DepthCue::kChromo, 30.0},
                        Case{CompositeMode::kDvr, true, DepthCue::kAtmos, 30.0},
                        Case{CompositeMode::kDvr, false, DepthCue::kNone, 30.0}}) {
    const RenderSettings s = settingsFor(k);
    const SampleHooks hooks = probe.hooks(cam, s);
    rc.setIsa(RayIsa::kScalar);
    auto scalar = rc.render(cam, s, hooks);
    rc.setIsa(RayIsa::kAvx2);
    RenderStats st;
    auto packet = rc.render(cam, s, hooks, &st);
    auto plain = rc.render(cam, s);
    ASSERT_TRUE(scalar && packet && plain);
    const std::string what = strf("cue %d shading %d", static_cast<int>(k.cue), k.shading);
    EXPECT_EQ(st.packetRays, st.rays) << what;
    EXPECT_LE(rmse(*scalar, *packet), 1e-5) << what;
    EXPECT_LE(maxDiff(*scalar, *packet), 0.02) << what;
    EXPECT_GT(maxDiff(*packet, *plain), 0.02) << what;  // the probe (or its clipping) shows
  }
}

// The probe with any other hook (here a composited callback, as the viewer's cursor layer
// adds) and with MIP take the scalar march: the image is the scalar one's exactly.
TEST(RayPacket, FocalProbeWithOtherHooksKeepsTheScalarMarch) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip}) {
    Scene sc = goldenScene(40, mode, ScalarType::kI16);
    RayCaster rc(sc.volume, sc.tf);
    const Camera cam = orbitCamera({19.5, 19.5, 19.5}, 80.0, 30.0, 20.0, 30.0, 64, 64);
    const RenderSettings s = settingsFor({mode, true, DepthCue::kNone, 30.0});
    const FocalProbe probe(sc.volume, ProbeParams{});
    SampleHooks hooks = probe.hooks(cam, s);
    if (mode == CompositeMode::kDvr) hooks.composited = [](auto&&...) {};
    rc.setIsa(RayIsa::kScalar);
    auto scalar = rc.render(cam, s, hooks);
    rc.setIsa(RayIsa::kAvx2);
    RenderStats st;
    auto packet = rc.render(cam, s, hooks, &st);
    ASSERT_TRUE(scalar && packet);
    EXPECT_EQ(st.packetRays, 0) << toString(mode);
    EXPECT_EQ(maxDiff(*scalar, *packet), 0.0) << toString(mode);
  }
}

// The lanes' pq-norm and opacity factor against the scalar formulas at their edges: p and q
// from 1 to 1000, points at the origin, sub-normal, huge and non-finite; opacities from 1e-9
// to 1 and factors from 0 to 1000.
TEST(RayPacket, ProbeLaneArithmeticAtTheExtremes) {
  if (!isaSupported(RayIsa::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2+FMA";
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<glm::vec3> pts{{0, 0, 0},
                                   {1, 0, 0},
                                   {0.3f, -0.4f, 0.5f},
                                   {1e-30f, 2e-30f, -1e-30f},
                                   {1e-40f, 0, 0},
                                   {1e30f, -2e30f, 3e30f},
                                   {0.999f, 0.999f, 0.999f},
                                   {-2, 5, 1e-3f},
                                   {0.5f, 0.5f, 0},
                                   {inf, 0, 0},
                                   {0, 0, 7},
                                   {1e-20f, 1, 1e20f}};
  const std::pair<float, float> pqs[] = {{2, 2},   {1, 1},    {64, 64},
                                         {1, 200}, {3, 1.5f}, {1000, 1000}};
  for (const auto& [p, q] : pqs) {
    std::vector<float> out(pts.size());
    ASSERT_TRUE(detail::pqNormAvx2(pts.data(), static_cast<int>(pts.size()), p, q, out.data()));
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const float want = pqNorm(pts[i], p, q);
      if (!std::isfinite(want)) {
        EXPECT_EQ(out[i], want) << p << "," << q << " point " << i;
        continue;
      }
      EXPECT_TRUE(std::isfinite(out[i])) << p << "," << q << " point " << i;
      EXPECT_NEAR(out[i], want, 2e-6 * want + 1e-44) << p << "," << q << " point " << i;
    }
  }
  std::vector<float> a, f;
  for (float x : {1e-9f, 1e-6f, 1e-4f, 0.01f, 0.3f, 0.5f, 0.9f, 0.999f, 0.9999999f, 1.0f})
    for (float y : {0.0f, 1e-6f, 1e-3f, 0.5f, 1.0f, 3.0f, 40.0f, 1000.0f}) {
      a.push_back(x);
      f.push_back(y);
    }
  std::vector<float> out(a.size());
  ASSERT_TRUE(detail::scaleOpacityAvx2(a.data(), f.data(), static_cast<int>(a.size()), out.data()));
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double want =
        a[i] >= 1.0f ? (f[i] > 0.0f ? 1.0 : 0.0) : -std::expm1(f[i] * std::log1p(-double{a[i]}));
    EXPECT_TRUE(std::isfinite(out[i]));
    EXPECT_NEAR(out[i], want, 1e-6 * want + 1e-12) << "a " << a[i] << " f " << f[i];
  }
}

// The ISA names parse back, unknown ones are refused, and the scalar march is always there.
TEST(RayPacket, IsaNames) {
  for (auto isa : {RayIsa::kScalar, RayIsa::kAvx2}) EXPECT_EQ(parseRayIsa(toString(isa)), isa);
  EXPECT_FALSE(parseRayIsa("sse9"));
  EXPECT_TRUE(isaSupported(RayIsa::kScalar));
  EXPECT_TRUE(isaSupported(defaultRayIsa()));
}

}  // namespace
}  // namespace dc::volume
