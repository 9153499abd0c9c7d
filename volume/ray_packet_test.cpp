// Tests that the AVX2 packet ray march gives the scalar march's image to float rounding, on
// the golden scenes (the texture stack's, tests/data/golden/) in every compositing mode,
// shaded and unshaded, for every stored type, and that hooks keep the scalar march.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "volume/base/format.h"
#include "volume/base/sanitized.h"
#include "volume/phantom.h"
#include "volume/raycaster.h"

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

// The ISA names parse back, unknown ones are refused, and the scalar march is always there.
TEST(RayPacket, IsaNames) {
  for (auto isa : {RayIsa::kScalar, RayIsa::kAvx2}) EXPECT_EQ(parseRayIsa(toString(isa)), isa);
  EXPECT_FALSE(parseRayIsa("sse9"));
  EXPECT_TRUE(isaSupported(RayIsa::kScalar));
  EXPECT_TRUE(isaSupported(defaultRayIsa()));
}

}  // namespace
}  // namespace dc::volume
