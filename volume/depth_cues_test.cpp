#include "volume/depth_cues.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/raycaster.h"

namespace dc::volume {
namespace {

Camera frontCamera() {  // looks down −z at a 4×4×16 box from z = 40
  Camera c;
  c.width = c.height = 5;
  c.cameraFromWorld =
      glm::lookAt(glm::dvec3(1.5, 1.5, 40), glm::dvec3(1.5, 1.5, 0), glm::dvec3(0, 1, 0));
  c.clipFromCamera = glm::ortho(-1.0, 1.0, -1.0, 1.0, 0.1, 100.0);
  return c;
}

// A 4×4×16 volume with one opaque layer at slice k (value 1) and air elsewhere.
Volume layer(int k) {
  Volume v = *Volume::allocate({4, 4, 16}, ScalarType::kF32);
  for (float& x : v.voxels<float>()) x = 0.0f;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) v.voxels<float>()[v.index(i, j, k)] = 1.0f;
  return v;
}

const TransferFunction kOpaqueWhite({{0, glm::dvec3(1)}, {1, glm::dvec3(1)}},
                                    {{0, 0}, {0.5, 0}, {0.6, 1}});

// The spectrum runs red (near) through the stated stops to violet (far), clamped outside.
TEST(DepthCues, SpectrumStops) {
  EXPECT_EQ(depthCueSpectrum(0.0), glm::dvec3(1, 0, 0));
  EXPECT_EQ(depthCueSpectrum(-3.0), glm::dvec3(1, 0, 0));
  EXPECT_EQ(depthCueSpectrum(0.4), glm::dvec3(0, 1, 0));
  EXPECT_EQ(depthCueSpectrum(0.8), glm::dvec3(0, 0, 1));
  EXPECT_EQ(depthCueSpectrum(1.0), glm::dvec3(0.5, 0, 1));
  EXPECT_EQ(depthCueSpectrum(7.0), glm::dvec3(0.5, 0, 1));
  EXPECT_EQ(depthCueSpectrum(std::nan("")), glm::dvec3(1, 0, 0));
}

// Near and far come from the bounding box's corners, or from the overrides.
TEST(DepthCues, RangeFromBoundingBox) {
  const Volume v = layer(0);
  const glm::dvec2 r = depthCueRange(frontCamera(), v, {});
  EXPECT_NEAR(r.x, 40 - 15.5, 1e-9);  // box z ∈ [−0.5, 15.5]
  EXPECT_NEAR(r.y, 40 + 0.5, 1e-9);
  DepthCueSettings s;
  s.nearDepth = 1.0;
  s.farDepth = 1.0;  // degenerate: widened, not divided by zero
  const glm::dvec2 q = depthCueRange(frontCamera(), v, s);
  EXPECT_EQ(q.x, 1.0);
  EXPECT_GT(q.y, q.x);
}

// Atmospheric darkening is monotone in depth and leaves opacity alone.
TEST(DepthCues, AtmosphericDarkeningMonotone) {
  DepthCueSettings s;
  s.cue = DepthCue::kAtmos;
  s.strength = 0.7;
  const DepthCueShader sh(s, {10.0, 20.0});
  float last = 2.0f;
  for (double d = 5; d <= 25; d += 0.25) {
    const glm::vec4 c = sh.apply({0.5f, 0.5f, 0.5f, 0.5f}, static_cast<float>(d));
    EXPECT_LE(c.r, last);
    EXPECT_EQ(c.a, 0.5f);
    last = c.r;
  }
  EXPECT_NEAR(sh.apply({1, 1, 1, 1}, 10.0f).r, 1.0f, 1e-6);
  EXPECT_NEAR(sh.apply({1, 1, 1, 1}, 20.0f).r, 0.3f, 1e-3);
}

// Rendered: an opaque white layer near the eye comes out red, far away violet, and
// atmospheric depth makes the far layer darker — in DVR and in MIP.
TEST(DepthCues, RenderedLayersAreColouredByDepth) {
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip}) {
    RenderSettings s;
    s.mode = mode;
    s.sampleStep = 0.25;
    s.depthCue.cue = DepthCue::kChromo;
    auto nearIm = renderRayCast(layer(15), kOpaqueWhite, frontCamera(), s);
    auto farIm = renderRayCast(layer(0), kOpaqueWhite, frontCamera(), s);
    ASSERT_TRUE(nearIm && farIm);
    const float nr = nearIm->at(2, 2, 0), nb = nearIm->at(2, 2, 2);
    const float fr = farIm->at(2, 2, 0), fb = farIm->at(2, 2, 2);
    EXPECT_GT(nr, 0.5f) << toString(mode);
    EXPECT_LT(nb, 0.2f) << toString(mode);
    EXPECT_GT(fb, 0.5f) << toString(mode);
    EXPECT_GT(fb, fr) << toString(mode);
    s.depthCue.cue = DepthCue::kAtmos;
    s.depthCue.strength = 0.8;
    float last = 2.0f;
    for (int k = 15; k >= 0; k -= 3) {
      auto im = renderRayCast(layer(k), kOpaqueWhite, frontCamera(), s);
      ASSERT_TRUE(im);
      EXPECT_LT(im->at(2, 2, 1), last) << "slice " << k;
      last = im->at(2, 2, 1);
    }
  }
}

}  // namespace
}  // namespace dc::volume
