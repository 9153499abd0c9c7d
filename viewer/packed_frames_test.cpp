#include "viewer/packed_frames.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dc::viewer {
namespace {
using namespace dc::volume;

// An RGBA image whose channels sweep [0, 1) from a seed.
Image sweep(int w, int h, float seed) {
  Image im(w, h, 4);
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    im.pixels[i] = std::fmod(seed + 0.0137f * static_cast<float>(i), 1.0f);
  return im;
}

SceneFrame frameAt(double spinDeg, float seed) {
  SceneFrame f;
  f.spinDeg = spinDeg;
  f.left = sweep(16, 8, seed);
  f.right = sweep(16, 8, seed + 0.3f);
  f.composed = sweep(16, 8, seed + 0.6f);
  f.composedMode = OutputMode::kAnaglyphDubois;
  return f;
}

// Packing keeps every channel within 1/510 of its float value and takes a quarter of the
// bytes; packing the expanded image again gives the same bytes (the GL upload is unchanged).
TEST(PackedFrames, EightBitsWithinHalfAStep) {
  const Image im = sweep(33, 17, 0.05f);
  const PackedImage p = packImage(im);
  ASSERT_EQ(p.bytes.size(), im.pixels.size());
  Image back;
  unpackImage(p, back);
  ASSERT_EQ(back.pixels.size(), im.pixels.size());
  for (std::size_t i = 0; i < im.pixels.size(); ++i)
    EXPECT_LE(std::abs(back.pixels[i] - im.pixels[i]), 1.0f / 510.0f + 1e-7f) << i;
  EXPECT_EQ(packImage(back).bytes, p.bytes);
}

// A value outside [0, 1] (a shading highlight above 1, say) is clamped as the display does:
// it counts as clamped, not as a quantisation error.
TEST(PackedFrames, OutOfRangeValuesCountAsClampedNotAsQuantisation) {
  SceneFrame f = frameAt(0, 0.1f);
  f.left.pixels[0] = 1.3f;
  f.right.pixels[5] = -0.2f;
  PackedFrames packed;
  packed.add(f);
  EXPECT_EQ(packed.clamped(), 2);
  EXPECT_LE(packed.maxError(), 1.0 / 510.0 + 1e-7);
  EXPECT_EQ(packed.frame(0).left.pixels[0], 1.0f);
  EXPECT_EQ(packed.frame(0).right.pixels[5], 0.0f);
}

// Frames repeating an earlier angle share its images; each frame expands to its own images,
// and the store holds a quarter of the distinct frames' float bytes.
TEST(PackedFrames, RepeatedAnglesStoredOnce) {
  std::vector<SceneFrame> frames{frameAt(0, 0.1f), frameAt(10, 0.2f), frameAt(0, 0.1f),
                                 frameAt(-10, 0.4f)};
  const Image left1 = frames[1].left, right3 = frames[3].right;
  const std::size_t oneFrame = 3 * left1.pixels.size();
  const PackedFrames packed(std::move(frames));
  EXPECT_EQ(packed.size(), 4);
  EXPECT_EQ(packed.distinct(), 3);
  EXPECT_EQ(packed.floatBytes(), 4 * oneFrame * sizeof(float));
  EXPECT_EQ(packed.bytes(), 3 * oneFrame);
  EXPECT_LE(packed.maxError(), 1.0 / 510.0 + 1e-7);
  EXPECT_GT(packed.maxError(), 0.0);
  const SceneFrame& f1 = packed.frame(1);
  EXPECT_EQ(f1.spinDeg, 10);
  for (std::size_t i = 0; i < left1.pixels.size(); ++i)
    ASSERT_NEAR(f1.left.pixels[i], left1.pixels[i], 1.0 / 510.0 + 1e-7);
  const SceneFrame& f3 = packed.frame(3);
  EXPECT_EQ(f3.spinDeg, -10);
  for (std::size_t i = 0; i < right3.pixels.size(); ++i)
    ASSERT_NEAR(f3.right.pixels[i], right3.pixels[i], 1.0 / 510.0 + 1e-7);
  const auto composed = packed.composedFrames();
  ASSERT_EQ(composed.size(), 4u);
  EXPECT_EQ(composed[0], composed[2]);
  EXPECT_NE(composed[0], composed[1]);
}

}  // namespace
}  // namespace dc::viewer
