#include "volume/sampler.h"

#include <random>

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

Volume noise(const Dims& d) {
  Volume v = *Volume::allocate(d, ScalarType::kI16);
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> u(-1000, 3000);
  for (auto& x : v.voxels<std::int16_t>()) x = static_cast<std::int16_t>(u(rng));
  return v;
}

// Trilinear interpolation reproduces voxel values at voxel centres and is linear between.
TEST(Sampler, TrilinearAtCentresAndMidpoints) {
  const Volume v = noise({5, 6, 7});
  const VoxelSampler<std::int16_t> s(v);
  EXPECT_FLOAT_EQ(s.sample({2, 3, 4}), v.storedAt(2, 3, 4));
  EXPECT_FLOAT_EQ(s.sample({4, 5, 6}), v.storedAt(4, 5, 6));  // the last voxel
  EXPECT_NEAR(s.sample({2.5f, 3, 4}), 0.5 * (v.storedAt(2, 3, 4) + v.storedAt(3, 3, 4)), 1e-3);
  EXPECT_FLOAT_EQ(s.sample({-0.5f, 0, 0}), v.storedAt(0, 0, 0));  // clamped at the edge
  EXPECT_FLOAT_EQ(s.sample({4.5f, 5.5f, 6.5f}), v.storedAt(4, 5, 6));
}

// The unclamped interior paths equal the clamped ones wherever they are used.
TEST(Sampler, InteriorPathsMatchClampedOnes) {
  const Volume v = noise({20, 21, 22});
  const VoxelSampler<std::int16_t> s(v);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(2.0f, 16.9f);
  for (int i = 0; i < 500; ++i) {
    const glm::vec3 p(u(rng), u(rng), u(rng));
    EXPECT_FLOAT_EQ(VoxelSampler<std::int16_t>::blend(s.cornersInterior(p)), s.sample(p));
    const glm::vec3 g = s.gradient(p), gi = s.gradientInterior(p);
    EXPECT_NEAR(g.x, gi.x, 1e-3);
    EXPECT_NEAR(g.y, gi.y, 1e-3);
    EXPECT_NEAR(g.z, gi.z, 1e-3);
  }
}

// The gradient is the central difference of the interpolated field, exact on a linear ramp,
// zero on constant data, and defined on 1-voxel-thick volumes.
TEST(Sampler, GradientOfRampConstantAndThinVolumes) {
  Volume ramp = *Volume::allocate({8, 8, 8}, ScalarType::kF32);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) ramp.voxels<float>()[ramp.index(i, j, k)] = 2.0f * i - 3.0f * k;
  const VoxelSampler<float> s(ramp);
  const glm::vec3 g = s.gradient({3.3f, 4.1f, 2.7f});
  EXPECT_NEAR(g.x, 2.0, 1e-5);
  EXPECT_NEAR(g.y, 0.0, 1e-5);
  EXPECT_NEAR(g.z, -3.0, 1e-5);
  Volume one = *Volume::allocate({1, 1, 1}, ScalarType::kU8);
  one.voxels<std::uint8_t>()[0] = 9;
  const VoxelSampler<std::uint8_t> o(one);
  EXPECT_FLOAT_EQ(o.sample({0.3f, -0.2f, 0.4f}), 9.0f);
  EXPECT_EQ(o.gradient({0, 0, 0}), glm::vec3(0.0f));
}

}  // namespace
}  // namespace dc::volume
