// Central-difference gradients: constant volumes give "no normal" (no NaN), linear ramps the
// exact normal and magnitude, borders are one-sided, anisotropic spacing and scaling count.
#include "volume/gradients.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

Volume ramp(const Dims& d, double a, double b, double c, double base) {
  auto v = Volume::allocate(d, ScalarType::kF32);
  EXPECT_TRUE(v);
  auto vox = v->voxels<float>();
  for (std::int64_t k = 0; k < d[2]; ++k) {
    for (std::int64_t j = 0; j < d[1]; ++j) {
      for (std::int64_t i = 0; i < d[0]; ++i) {
        vox[v->index(i, j, k)] = static_cast<float>(base + a * i + b * j + c * k);
      }
    }
  }
  return std::move(*v);
}

TEST(Gradients, ConstantVolumeHasNoNormalAndNoNaN) {
  // Zero gradient everywhere: hasNormal is false, normal is (0,0,0), magnitude 0.
  auto v = Volume::allocate({5, 4, 3}, ScalarType::kI16);
  ASSERT_TRUE(v);
  std::fill(v->voxels<std::int16_t>().begin(), v->voxels<std::int16_t>().end(), 700);
  auto g = computeGradients(*v);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->maxMagnitude, 0.0);
  for (std::int64_t n = 0; n < v->voxelCount(); ++n) {
    EXPECT_FALSE(g->hasNormal(n));
    EXPECT_EQ(g->normal(n), glm::dvec3(0.0));
    EXPECT_EQ(g->magnitude(n), 0.0);
  }
}

TEST(Gradients, LinearRampGivesTheExactNormalEverywhere) {
  // v = 2i + 3j + 6k: |∇v| = 7, normal (2,3,6)/7 at every voxel, borders included.
  const Volume v = ramp({6, 5, 4}, 2, 3, 6, 10);
  auto g = computeGradients(v, 3);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->maxMagnitude, 7.0, 1e-12);
  const glm::dvec3 want(2.0 / 7, 3.0 / 7, 6.0 / 7);
  for (std::int64_t n = 0; n < v.voxelCount(); ++n) {
    EXPECT_NEAR(glm::length(g->normal(n) - want), 0.0, 1.0 / 32767) << n;
    EXPECT_NEAR(g->magnitude(n), 7.0, 7.0 / 65535) << n;
    EXPECT_EQ(g->voxels[n].nz, std::lround(6.0 / 7 * 32767));
  }
}

TEST(Gradients, SpacingAndSlopeEnterTheWorldGradient) {
  // Spacing (1, 2, 4) divides the index derivatives; slope −1 turns the normal round.
  Volume v = ramp({4, 4, 4}, 1, 2, 4, 0);
  v.setSpacingOrigin({1, 2, 4});
  auto g = computeGradients(v);
  ASSERT_TRUE(g);
  const glm::dvec3 want = glm::normalize(glm::dvec3(1, 1, 1));
  EXPECT_NEAR(glm::length(g->normal(v.index(1, 2, 3)) - want), 0.0, 1e-4);
  EXPECT_NEAR(g->maxMagnitude, std::sqrt(3.0), 1e-12);
  v.setScaling({-1.0, 5.0});
  auto h = computeGradients(v);
  ASSERT_TRUE(h);
  EXPECT_NEAR(glm::length(h->normal(v.index(0, 0, 0)) + want), 0.0, 1e-4);
}

TEST(Gradients, StepIsOneSidedAtBordersAndCentralInside) {
  // A step between x = 1 and x = 2 in a 4-wide volume: central differences give 0.5·step
  // beside it, one-sided 0 at x = 0 and x = 3; a single-voxel dimension has no derivative.
  auto v = Volume::allocate({4, 1, 1}, ScalarType::kU8);
  ASSERT_TRUE(v);
  auto vox = v->voxels<std::uint8_t>();
  vox[0] = vox[1] = 0;
  vox[2] = vox[3] = 100;
  auto g = computeGradients(*v);
  ASSERT_TRUE(g);
  EXPECT_FALSE(g->hasNormal(0));
  EXPECT_FALSE(g->hasNormal(3));
  EXPECT_NEAR(g->magnitude(1), 50.0, 1e-9);
  EXPECT_EQ(g->normal(2), glm::dvec3(1, 0, 0));
}

TEST(Gradients, NonFiniteNeighboursGiveNoNormal) {
  // A NaN voxel leaves its neighbours without a normal; the others keep theirs, no NaN.
  Volume v = ramp({3, 3, 3}, 1, 0, 0, 0);
  v.voxels<float>()[v.index(1, 1, 1)] = std::nanf("");
  auto g = computeGradients(v);
  ASSERT_TRUE(g);
  EXPECT_NEAR(g->maxMagnitude, 1.0, 1e-12);
  EXPECT_FALSE(g->hasNormal(v.index(0, 1, 1)));
  EXPECT_FALSE(g->hasNormal(v.index(1, 2, 1)));
  EXPECT_EQ(g->normal(v.index(0, 0, 0)), glm::dvec3(1, 0, 0));
}

TEST(Gradients, ThreadCountDoesNotChangeTheResult) {
  // 1, 3 and 16 threads over an uneven, irregular volume give the same bits.
  auto v = Volume::allocate({9, 7, 13}, ScalarType::kF32);
  ASSERT_TRUE(v);
  std::uint32_t state = 12345;
  for (float& x : v->voxels<float>()) {
    state = state * 1664525u + 1013904223u;
    x = static_cast<float>(state >> 8) / 65536.0f;
  }
  auto one = computeGradients(*v, 1);
  ASSERT_TRUE(one);
  for (const int threads : {3, 16}) {
    auto many = computeGradients(*v, threads);
    ASSERT_TRUE(many);
    EXPECT_EQ(many->maxMagnitude, one->maxMagnitude);
    for (std::size_t n = 0; n < one->voxels.size(); ++n) {
      const QuantisedGradient &a = one->voxels[n], &b = many->voxels[n];
      ASSERT_TRUE(a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.magnitude == b.magnitude)
          << "voxel " << n << ", " << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace dc::volume
