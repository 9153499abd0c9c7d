#include "volume/volume.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "volume/histogram.h"
#include "volume/phantom.h"
#include "volume/window.h"

namespace dc::volume {
namespace {

TEST(Volume, RefusesNonPositiveDimensions) {
  // Zero and negative sizes from a header are bad input, not an allocation.
  EXPECT_FALSE(Volume::allocate({0, 4, 4}, ScalarType::kU8));
  EXPECT_FALSE(Volume::allocate({4, -1, 4}, ScalarType::kU8));
  auto r = Volume::allocate({4, -1, 4}, ScalarType::kU8, "x.nrrd");
  EXPECT_EQ(r.error().file, "x.nrrd");
  EXPECT_EQ(r.error().exitStatus(), 2);
}

TEST(Volume, RefusesOverflowingAndHugeDimensions) {
  // A product that overflows 64 bits, and one that fits but passes the size limit.
  const auto big = std::numeric_limits<std::int64_t>::max() / 2;
  auto r = Volume::allocate({big, big, 3}, ScalarType::kF32);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("overflow"), std::string::npos);
  auto h = Volume::allocate({100000, 100000, 100000}, ScalarType::kU8);
  ASSERT_FALSE(h);
  EXPECT_NE(h.error().message.find("GiB"), std::string::npos);
}

TEST(Volume, UnitCubeMapsCellBoxCorners) {
  // The study's normalisation: cell corners map to 0 and 1, centres in between.
  auto v = Volume::allocate({4, 8, 2}, ScalarType::kU8);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->unitFromVoxel({-0.5, -0.5, -0.5}), glm::dvec3(0.0));
  EXPECT_EQ(v->unitFromVoxel({3.5, 7.5, 1.5}), glm::dvec3(1.0));
  glm::dvec3 u(0.3, 0.6, 0.9);
  EXPECT_NEAR(glm::length(v->unitFromVoxel(v->voxelFromUnit(u)) - u), 0.0, 1e-15);
}

TEST(Volume, WorldBoundsFollowSpacingAndOrigin) {
  // Bounds are the voxel cells, not the centres.
  auto v = Volume::allocate({10, 10, 5}, ScalarType::kI16);
  ASSERT_TRUE(v);
  v->setSpacingOrigin({1.0, 1.0, 2.0}, {5.0, 0.0, 0.0});
  auto [lo, hi] = v->worldBounds();
  EXPECT_EQ(lo, glm::dvec3(4.5, -0.5, -1.0));
  EXPECT_EQ(hi, glm::dvec3(14.5, 9.5, 9.0));
  EXPECT_EQ(v->spacing(), glm::dvec3(1.0, 1.0, 2.0));
}

TEST(Volume, ValueRangeAppliesScaling) {
  // A negative slope swaps the ends; the range is reported in physical values.
  auto v = Volume::allocate({3, 1, 1}, ScalarType::kU8);
  ASSERT_TRUE(v);
  auto d = v->voxels<std::uint8_t>();
  d[0] = 0;
  d[1] = 10;
  d[2] = 255;
  v->setScaling({-2.0, 100.0});
  auto [lo, hi] = v->valueRange();
  EXPECT_EQ(lo, -410.0);
  EXPECT_EQ(hi, 100.0);
}

TEST(Phantom, HeadIsDeterministicAndHasBeadsAtFeatures) {
  // Two builds agree bit for bit, and every feature point sits in a bead.
  auto a = makeHeadPhantom({48, 48, 48});
  auto b = makeHeadPhantom({48, 48, 48});
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(
      std::equal(a->volume.bytes().begin(), a->volume.bytes().end(), b->volume.bytes().begin()));
  for (const auto& f : a->featuresUnit) {
    glm::dvec3 vox = a->volume.voxelFromUnit(f);
    double v = a->volume.valueAt(std::lround(vox.x), std::lround(vox.y), std::lround(vox.z));
    EXPECT_GT(v, 2000.0) << "no bead at feature " << f.x << "," << f.y << "," << f.z;
  }
  EXPECT_EQ(a->volume.valueAt(0, 0, 0), kPhantomAirHu);
}

TEST(Phantom, TinyAndAnisotropicSizesWork) {
  // 1×1×1 and 1×N×1 are legal; values stay within the phantom's materials.
  auto one = makeHeadPhantom({1, 1, 1});
  ASSERT_TRUE(one);
  EXPECT_GE(one->volume.valueAt(0, 0, 0), kPhantomAirHu);
  EXPECT_LE(one->volume.valueAt(0, 0, 0), kPhantomBeadHu);
  EXPECT_TRUE(makeHeadPhantom({1, 17, 1}));
}

TEST(Phantom, BeadsLandWhereAsked) {
  // A bead's centre voxel has its value; far away is background.
  auto ph = makeBeadsPhantom({32, 32, 32}, {0.5, 0.5, 0.5}, {{{8.0, 8.0, 4.0}, 2.0, 900.0}});
  ASSERT_TRUE(ph);
  EXPECT_EQ(ph->volume.valueAt(16, 16, 8), 900.0);
  EXPECT_EQ(ph->volume.valueAt(0, 0, 31), 0.0);
  EXPECT_FALSE(makeBeadsPhantom({8, 8, 8}, {0, 1, 1}, {}));
}

TEST(Histogram, QuantilesOfKnownData) {
  // 0..99 uniformly: the median is 50 and the counts add up.
  auto v = Volume::allocate({100, 1, 1}, ScalarType::kU8);
  ASSERT_TRUE(v);
  auto d = v->voxels<std::uint8_t>();
  for (int i = 0; i < 100; ++i) d[i] = static_cast<std::uint8_t>(i);
  Histogram h = computeHistogram(*v, 100, 0.0, 100.0);
  EXPECT_EQ(h.total, 100u);
  EXPECT_NEAR(h.quantile(0.5), 50.0, 1e-9);
  EXPECT_NEAR(h.mean(), 50.0, 1e-9);
}

// numpy.percentile's default: the sorted values interpolated at q·(n − 1).
double sortedPercentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double h = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(h));
  return k + 1 < v.size() ? v[k] + (h - k) * (v[k + 1] - v[k]) : v[k];
}

TEST(Percentiles, EqualSortedValuesForEveryType) {
  // Exact percentiles equal a full sort's for u8, i16 with a negative slope and f32 with NaN
  // and ±inf voxels (left out), at the edges q = 0 and 1 and between order statistics.
  const std::vector<double> qs{0.0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1.0};
  std::uint32_t seed = 12345;
  auto next = [&] { return seed = seed * 1664525u + 1013904223u; };
  for (ScalarType t : {ScalarType::kU8, ScalarType::kI16, ScalarType::kF32}) {
    auto v = Volume::allocate({17, 13, 5}, t);
    ASSERT_TRUE(v);
    std::vector<double> finite;
    for (std::int64_t i = 0; i < v->voxelCount(); ++i) {
      const std::uint32_t r = next() >> 8;
      if (t == ScalarType::kU8) {
        v->voxels<std::uint8_t>()[i] = static_cast<std::uint8_t>(r % 7 == 0 ? 0 : r % 256);
      } else if (t == ScalarType::kI16) {
        v->voxels<std::int16_t>()[i] =
            static_cast<std::int16_t>(static_cast<int>(r % 60000) - 30000);
      } else {
        float x = static_cast<float>(r % 100000) * 1e-3f - 20.0f;
        if (i % 97 == 0) x = std::nanf("");
        if (i % 101 == 0) x = std::numeric_limits<float>::infinity();
        v->voxels<float>()[i] = x;
      }
    }
    if (t == ScalarType::kI16) v->setScaling({-0.5, 100.0});
    for (std::int64_t i = 0; i < v->voxelCount(); ++i) {
      const auto [x, y, z] = std::array{i % 17, (i / 17) % 13, i / (17 * 13)};
      const double val = v->valueAt(x, y, z);
      if (std::isfinite(val)) finite.push_back(val);
    }
    const std::vector<double> got = voxelPercentiles(*v, qs);
    ASSERT_EQ(got.size(), qs.size());
    for (std::size_t i = 0; i < qs.size(); ++i)
      EXPECT_NEAR(got[i], sortedPercentile(finite, qs[i]), 1e-9 * (1 + std::abs(got[i])))
          << toString(t) << " q=" << qs[i];
  }
}

TEST(Percentiles, MostlyBackgroundHasAZeroMedian) {
  // 96 % zeros: every percentile up to p95 is 0 (the 64-bin estimate said 4.5 before), and a
  // volume with no finite voxel gives NaN rather than a number.
  auto v = Volume::allocate({100, 1, 1}, ScalarType::kF32);
  ASSERT_TRUE(v);
  auto d = v->voxels<float>();
  for (int i = 0; i < 100; ++i) d[i] = i < 96 ? 0.0f : 500.0f + i;
  const double q[] = {0.5, 0.95, 0.99};
  const auto p = voxelPercentiles(*v, q);
  EXPECT_EQ(p[0], 0.0);
  EXPECT_EQ(p[1], 0.0);
  EXPECT_NEAR(p[2], 598.0 + 0.01 * (599.0 - 598.0), 1e-9);  // h = 0.99 · 99 = 98.01
  for (float& x : d) x = std::nanf("");
  EXPECT_TRUE(std::isnan(voxelPercentiles(*v, q)[0]));
}

TEST(Window, MapsCutOffsAndNaN) {
  // Below lo → 0, above hi → 255, NaN → 0, midpoint rounds to 128.
  Window w{0.0, 255.0};
  EXPECT_EQ(w.map(-5.0), 0);
  EXPECT_EQ(w.map(1e9), 255);
  EXPECT_EQ(w.map(std::nan("")), 0);
  EXPECT_EQ(w.map(127.5), 128);
  auto v = Volume::allocate({2, 1, 1}, ScalarType::kU8);
  ASSERT_TRUE(v);
  EXPECT_FALSE(windowTo8Bit(*v, Window{1.0, 1.0}));
}

}  // namespace
}  // namespace dc::volume
