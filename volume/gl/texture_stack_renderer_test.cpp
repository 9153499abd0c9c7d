#include "volume/gl/texture_stack_renderer.h"

#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/gl/gl.h"
#include "volume/gl/gl_objects.h"
#include "volume/gl/test_support.h"
#include "volume/phantom.h"

namespace dc::volume::gl {
namespace {

using testing::compareImages;
using testing::flatTf;
using testing::makeVolume;
using testing::orthoCamera;

RenderSettings settingsFor(CompositeMode mode, Classification cls = Classification::kPost,
                           double step = 1.0) {
  RenderSettings s;
  s.mode = mode;
  s.classification = cls;
  s.sampleStep = step;
  return s;
}

// A face-on constant slab of opacity α per unit length and thickness L composites to
// A = 1 − (1 − α)^L, at one and at several slices per voxel, pre- and post-classified.
TEST(TextureStack, ConstantSlabMatchesClosedForm) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({12, 12, 6}, [](int, int, int) { return 100; });
  const double alpha = 0.2;
  auto r = TextureStackRenderer::create(vol, flatTf(alpha, {0.5, 1.0, 0.25}));
  ASSERT_TRUE(r) << r.error().str();
  const double expected = 1.0 - std::pow(1.0 - alpha, 6.0);
  for (auto cls : {Classification::kPost, Classification::kPre}) {
    for (double step : {1.0, 0.5, 0.25}) {
      auto img = r->render(orthoCamera({5.5, 5.5, 2.5}, {0, 0, 1}, 4.0, 8),
                           settingsFor(CompositeMode::kDvr, cls, step));
      ASSERT_TRUE(img) << img.error().str();
      EXPECT_NEAR(img->at(4, 4, 1), expected, 2e-4) << toString(cls) << " step " << step;
      EXPECT_NEAR(img->at(4, 4, 0), 0.5 * expected, 2e-4);
      EXPECT_NEAR(img->at(4, 4, 3), 1.0, 1e-6);  // opaque default background
    }
  }
}

// Thousands of slices (64 per voxel through 64 voxels) keep the closed form: no drift from
// accumulating tiny corrected opacities in the float buffer.
TEST(TextureStack, ThousandsOfSlicesStayExact) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({4, 4, 64}, [](int, int, int) { return 3; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.02));
  ASSERT_TRUE(r);
  auto img = r->render(orthoCamera({1.5, 1.5, 31.5}, {0, 0, 1}, 1.0, 4),
                       settingsFor(CompositeMode::kDvr, Classification::kPost, 1.0 / 64));
  ASSERT_TRUE(img);
  EXPECT_EQ(r->lastSliceCount(), 64 * 64);
  EXPECT_NEAR(img->at(2, 2, 0), 1.0 - std::pow(0.98, 64.0), 5e-4);
}

// Seen at 30° off the slab normal the path is L/cos 30°, and the per-slice correction uses it.
TEST(TextureStack, ObliqueSlabUsesPathLength) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({48, 48, 6}, [](int, int, int) { return 100; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.1));
  ASSERT_TRUE(r);
  const double th = glm::radians(30.0);
  auto img = r->render(orthoCamera({23.5, 23.5, 2.5}, {std::sin(th), 0, std::cos(th)}, 4.0, 8),
                       settingsFor(CompositeMode::kDvr));
  ASSERT_TRUE(img);
  EXPECT_EQ(r->lastAxis(), 2);
  const double expected = 1.0 - std::pow(0.9, 6.0 / std::cos(th));
  EXPECT_NEAR(img->at(4, 4, 1), expected, 5e-4);
}

// Opacity 0 shows the background exactly; opacity 1 shows the nearest slice's colour.
TEST(TextureStack, OpacityZeroAndOne) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({8, 8, 8}, [](int, int, int k) { return k < 4 ? 0 : 1000; });
  RenderSettings s = settingsFor(CompositeMode::kDvr);
  s.background = {0.1, 0.2, 0.3, 1.0};
  auto zero = TextureStackRenderer::create(vol, flatTf(0.0));
  ASSERT_TRUE(zero);
  auto img = zero->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, 1}, 3.0, 6), s);
  ASSERT_TRUE(img);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(img->at(3, 3, c), s.background[c], 1e-6);
  // Near half (k ≥ 4 faces the camera at +z) red, far half green, both opaque.
  TransferFunction tf({{0, {0, 1, 0}}, {1000, {1, 0, 0}}}, {{0, 1.0}});
  auto one = TextureStackRenderer::create(vol, tf);
  ASSERT_TRUE(one);
  for (auto cls : {Classification::kPost, Classification::kPre}) {
    s.classification = cls;
    img = one->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, 1}, 3.0, 6), s);
    ASSERT_TRUE(img);
    EXPECT_NEAR(img->at(3, 3, 0), 1.0, 1e-4);
    EXPECT_NEAR(img->at(3, 3, 1), 0.0, 1e-4);
    img = one->render(orthoCamera({3.5, 3.5, 3.5}, {0, 0, -1}, 3.0, 6), s);
    ASSERT_TRUE(img);
    EXPECT_NEAR(img->at(3, 3, 1), 1.0, 1e-4);
  }
}

// MIP of a single bright voxel shows its classified colour on its pixel and the background
// elsewhere; MinIP of a single dark voxel likewise; from every axis and slice rate.
TEST(TextureStack, MipAndMinipOfSingleVoxel) {
  DC_REQUIRE_GL();
  Volume bright = makeVolume(
      {9, 9, 9}, [](int i, int j, int k) { return i == 4 && j == 4 && k == 4 ? 1000 : 0; });
  TransferFunction tf({{0, {1.0, 0.5, 0.25}}}, {{0, 0.0}, {1000, 0.8}});
  auto mip = TextureStackRenderer::create(bright, tf);
  ASSERT_TRUE(mip);
  Volume dark = makeVolume(
      {9, 9, 9}, [](int i, int j, int k) { return i == 4 && j == 4 && k == 4 ? 0 : 1000; });
  TransferFunction ramp({{0, {0, 1, 0}}, {1000, {1, 0, 0}}}, {{0, 0.5}});
  auto minip = TextureStackRenderer::create(dark, ramp);
  ASSERT_TRUE(minip);
  for (glm::dvec3 dir : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0)}) {
    const glm::dvec3 up = dir.y != 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0);
    const Camera cam = orthoCamera({4, 4, 4}, dir, 4.5, 9, up);
    for (double step : {1.0, 0.5, 0.25}) {
      auto img = mip->render(cam, settingsFor(CompositeMode::kMip, Classification::kPost, step));
      ASSERT_TRUE(img);
      EXPECT_NEAR(img->at(4, 4, 0), 0.8, 1e-3);
      EXPECT_NEAR(img->at(4, 4, 1), 0.4, 1e-3);
      EXPECT_NEAR(img->at(4, 4, 2), 0.2, 1e-3);
      EXPECT_NEAR(img->at(0, 0, 0), 0.0, 1e-6);
      img = minip->render(cam, settingsFor(CompositeMode::kMinip, Classification::kPost, step));
      ASSERT_TRUE(img);
      EXPECT_NEAR(img->at(4, 4, 1), 0.5, 1e-3);
      EXPECT_NEAR(img->at(4, 4, 0), 0.0, 1e-3);
      EXPECT_NEAR(img->at(0, 8, 0), 0.5, 1e-3);
      EXPECT_NEAR(img->at(0, 8, 1), 0.0, 1e-3);
    }
  }
}

// Additive projection of a box of opacity α and length L in a volume of depth D gives α·L/D,
// and the sum clamps at 1.
TEST(TextureStack, AdditiveBoxIsAlphaLengthOverDepth) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({16, 16, 16}, [](int i, int j, int k) {
    auto in = [](int x) { return x >= 4 && x <= 11; };
    return in(i) && in(j) && in(k) ? 1000 : 0;
  });
  TransferFunction tf({{0, glm::dvec3(1)}}, {{0, 0.0}, {1000, 0.5}});
  auto r = TextureStackRenderer::create(vol, tf);
  ASSERT_TRUE(r);
  const Camera cam = orthoCamera({7.5, 7.5, 7.5}, {0, 0, 1}, 8.0, 16);
  for (auto cls : {Classification::kPost, Classification::kPre}) {
    for (double step : {1.0, 0.5}) {
      auto img = r->render(cam, settingsFor(CompositeMode::kAdditive, cls, step));
      ASSERT_TRUE(img);
      EXPECT_NEAR(img->at(8, 8, 0), 0.5 * 8 / 16, 1e-3) << toString(cls) << " " << step;
      EXPECT_NEAR(img->at(1, 1, 0), 0.0, 1e-6);
    }
  }
  RenderSettings s = settingsFor(CompositeMode::kAdditive);
  s.additiveDepth = 2.0;  // 0.5·8/2 = 2 → clamped to 1
  auto img = r->render(cam, s);
  ASSERT_TRUE(img);
  EXPECT_NEAR(img->at(8, 8, 0), 1.0, 1e-6);
  s.additiveDepth = 8.0;
  img = r->render(cam, s);
  ASSERT_TRUE(img);
  EXPECT_NEAR(img->at(8, 8, 0), 0.5, 1e-3);
}

// A volume split into bricks (limit 8 texels, sizes not powers of two) renders the same image
// as one brick per stack, for every stack axis, mode and classification.
TEST(TextureStack, BrickedEqualsUnbricked) {
  DC_REQUIRE_GL();
  auto phantom = makeHeadPhantom({21, 26, 19});
  ASSERT_TRUE(phantom);
  auto tf = TransferFunction::preset("phantom");
  auto whole = TextureStackRenderer::create(phantom->volume, *tf);
  auto bricked = TextureStackRenderer::create(phantom->volume, *tf, {.brickLimit = 8});
  ASSERT_TRUE(whole && bricked);
  EXPECT_EQ(bricked->brickLimit(), 8);
  struct View {
    double az, el;
    int axis;
  };
  for (View v : {View{0, 0, 2}, View{90, 10, 0}, View{20, 80, 1}}) {
    const Camera cam = orbitCamera({10, 12.5, 9}, 70.0, v.az, v.el, 35.0, 32, 32);
    for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kAdditive}) {
      for (auto cls : {Classification::kPost, Classification::kPre}) {
        RenderSettings s = settingsFor(mode, cls, 0.5);
        s.shading = cls == Classification::kPre;
        auto a = whole->render(cam, s);
        auto b = bricked->render(cam, s);
        ASSERT_TRUE(a && b);
        EXPECT_EQ(bricked->lastAxis(), v.axis);
        const auto e = testing::compareImages(*a, *b);
        EXPECT_LE(e.max, 2e-4) << "az " << v.az << " " << toString(mode) << " " << toString(cls);
        EXPECT_GT(testing::compareImages(*a, Image(32, 32, 4)).rmse, 0.003);  // not empty
      }
    }
  }
}

// Stacks are built only for the axes and contents a view needs, then kept; a new transfer
// function drops the pre-classified ones only.
TEST(TextureStack, StacksAreBuiltLazilyAndKept) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({6, 7, 8}, [](int i, int j, int k) { return i + j * k; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.1));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stacksBuilt(), 0);
  const std::size_t tfOnly = r->textureBytes();
  const Camera alongZ = orthoCamera({2.5, 3, 3.5}, {0, 0, 1}, 6, 8);
  const Camera alongX = orthoCamera({2.5, 3, 3.5}, {1, 0, 0}, 6, 8);
  RenderSettings s = settingsFor(CompositeMode::kDvr);
  ASSERT_TRUE(r->render(alongZ, s));
  ASSERT_TRUE(r->render(alongZ, s));
  EXPECT_EQ(r->stacksBuilt(), 1);
  EXPECT_EQ(r->textureBytes(), tfOnly + 6 * 7 * 8 * 2);
  ASSERT_TRUE(r->render(alongX, s));
  EXPECT_EQ(r->stacksBuilt(), 2);
  s.shading = true;
  ASSERT_TRUE(r->render(alongX, s));
  EXPECT_EQ(r->stacksBuilt(), 3);
  s.classification = Classification::kPre;
  ASSERT_TRUE(r->render(alongX, s));
  EXPECT_EQ(r->stacksBuilt(), 4);
  ASSERT_TRUE(r->setTransferFunction(flatTf(0.2)));
  EXPECT_EQ(r->stacksBuilt(), 3);
}

// 1×1×1 and 1×N×1 volumes render from any side and on the diagonal without error: a unit cell
// of opacity α shows α where seen face-on, and nothing is NaN.
TEST(TextureStack, DegenerateVolumes) {
  DC_REQUIRE_GL();
  for (Dims d : {Dims{1, 1, 1}, Dims{1, 7, 1}}) {
    Volume vol = makeVolume(d, [](int, int, int) { return 5; });
    auto r = TextureStackRenderer::create(vol, flatTf(0.3));
    ASSERT_TRUE(r) << r.error().str();
    const glm::dvec3 c(0, (d[1] - 1) / 2.0, 0);
    for (glm::dvec3 dir : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(1, 1, 1)}) {
      for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kMinip,
                        CompositeMode::kAdditive}) {
        const Camera cam =
            orthoCamera(c, dir, 4.5, 9, dir.y != 0 ? glm::dvec3(0, 0, 1) : glm::dvec3(0, 1, 0));
        auto img = r->render(cam, settingsFor(mode));
        ASSERT_TRUE(img) << img.error().str();
        for (float p : img->pixels) ASSERT_TRUE(std::isfinite(p));
        if (dir == glm::dvec3(0, 0, 1) && mode == CompositeMode::kDvr) {
          EXPECT_NEAR(img->at(4, 4, 0), 0.3, 1e-3);
        }
      }
    }
  }
}

// A camera inside the volume sees only what lies beyond its near plane: a constant medium of
// opacity α per unit composites to 1 − (1 − α)^L for the length L from the near plane to the
// back face (within one slice), with no NaN and no error.
TEST(TextureStack, CameraInsideVolume) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({32, 32, 32}, [](int, int, int) { return 1; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.05));
  ASSERT_TRUE(r);
  const Camera cam =
      Camera::lookAt({15.5, 15.5, 20.0}, {15.5, 15.5, 0.0}, {0, 1, 0}, 60.0, 16, 16, 0.5, 200.0);
  for (auto mode : {CompositeMode::kDvr, CompositeMode::kMip, CompositeMode::kAdditive}) {
    auto img = r->render(cam, settingsFor(mode));
    ASSERT_TRUE(img) << img.error().str();
    for (float p : img->pixels) ASSERT_TRUE(std::isfinite(p));
    if (mode == CompositeMode::kDvr) {
      // Centre ray: from z = 19.5 to the back face at −0.5; slices z = 0 .. 19 lie on it.
      const double centre =
          0.25 * (img->at(7, 7, 0) + img->at(8, 7, 0) + img->at(7, 8, 0) + img->at(8, 8, 0));
      EXPECT_NEAR(centre, 1.0 - std::pow(0.95, 20.0), 0.05 * std::pow(0.95, 20.0));
    }
  }
}

// Opaque geometry drawn through the hook hides the slices behind it and shows through those in
// front: colour = A_front·c + (1 − A_front)·cursor.
TEST(TextureStack, OpaqueGeometryIsOccludedCorrectly) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({16, 16, 16}, [](int, int, int) { return 1; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.1));
  ASSERT_TRUE(r);
  auto prog = makeProgram(R"(#version 450 core
uniform mat4 uClipFromWorld;
void main() {
  vec2 c = vec2(gl_VertexID & 1, gl_VertexID >> 1) * 8.0 + 4.0;  // x, y in [4, 12]
  gl_Position = uClipFromWorld * vec4(c, 7.5, 1.0);
})",
                          R"(#version 450 core
out vec4 colour;
void main() { colour = vec4(1, 0, 0, 1); })");
  ASSERT_TRUE(prog) << prog.error().str();
  const Camera cam = orthoCamera({7.5, 7.5, 7.5}, {0, 0, 1}, 8.0, 16);
  auto cursor = [&](const glm::dmat4& clipFromWorld) {
    const glm::mat4 m(clipFromWorld);
    glUseProgram(prog->id());
    glUniformMatrix4fv(glGetUniformLocation(prog->id(), "uClipFromWorld"), 1, GL_FALSE, &m[0][0]);
    glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  };
  auto img = r->render(cam, settingsFor(CompositeMode::kDvr), cursor);
  ASSERT_TRUE(img) << img.error().str();
  const double front = 1.0 - std::pow(0.9, 8.0);  // slices z = 8 .. 15 are in front
  EXPECT_NEAR(img->at(8, 8, 1), front, 1e-3);
  EXPECT_NEAR(img->at(8, 8, 0), 1.0, 1e-3);
  EXPECT_NEAR(img->at(1, 1, 1), 1.0 - std::pow(0.9, 16.0), 1e-3);
}

// Chromostereopsis colours an opaque surface by its depth between the box's near and far
// planes (red near, violet far); atmospheric depth darkens it by 1 − strength·t.
TEST(TextureStack, DepthCuesFollowDepth) {
  DC_REQUIRE_GL();
  // Near block (x < 4) has its front face at z = 13, the far one (x ≥ 4) at z = 3.
  Volume vol = makeVolume({8, 8, 16}, [](int i, int, int k) {
    return (i < 4 && (k == 12 || k == 13)) || (i >= 4 && (k == 2 || k == 3)) ? 1000 : 0;
  });
  TransferFunction tf({{0, glm::dvec3(1)}}, {{0, 0.0}, {1000, 1.0}});
  auto r = TextureStackRenderer::create(vol, tf);
  ASSERT_TRUE(r);
  const Camera cam = orthoCamera({3.5, 3.5, 7.5}, {0, 0, 1}, 4.0, 8);
  // The box spans depths [front face z = 15.5, back face z = −0.5]: t = (15.5 − z)/16.
  const double tNear = 2.5 / 16, tFar = 12.5 / 16;
  RenderSettings s = settingsFor(CompositeMode::kDvr);
  s.depthCue.cue = DepthCue::kChromo;
  auto img = r->render(cam, s);
  ASSERT_TRUE(img);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(img->at(1, 4, c), depthCueSpectrum(tNear)[c], 2e-3) << c;
    EXPECT_NEAR(img->at(6, 4, c), depthCueSpectrum(tFar)[c], 2e-3) << c;
  }
  s.depthCue.cue = DepthCue::kAtmos;
  s.depthCue.strength = 0.8;
  img = r->render(cam, s);
  ASSERT_TRUE(img);
  EXPECT_NEAR(img->at(1, 4, 1), 1.0 - 0.8 * tNear, 2e-3);
  EXPECT_NEAR(img->at(6, 4, 1), 1.0 - 0.8 * tFar, 2e-3);
}

// Shading a field with zero gradient leaves it unshaded (no NaN from normalising zero).
TEST(TextureStack, ZeroGradientIsUnshaded) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({8, 8, 8}, [](int, int, int) { return 7; });
  auto r = TextureStackRenderer::create(vol, flatTf(0.2, {0.3, 0.6, 0.9}));
  ASSERT_TRUE(r);
  const Camera cam = orbitCamera({3.5, 3.5, 3.5}, 30, 30, 20, 40, 16, 16);
  RenderSettings s = settingsFor(CompositeMode::kDvr);
  auto plain = r->render(cam, s);
  s.shading = true;
  auto shaded = r->render(cam, s);
  ASSERT_TRUE(plain && shaded);
  EXPECT_LE(testing::compareImages(*plain, *shaded).max, 1e-6);
}

// Bad sizes and limits are reported as usage errors.
TEST(TextureStack, RejectsBadArguments) {
  DC_REQUIRE_GL();
  Volume vol = makeVolume({2, 2, 2}, [](int, int, int) { return 0; });
  auto bad = TextureStackRenderer::create(vol, flatTf(0.1), {.brickLimit = 1});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, ErrorCode::kBadUsage);
  EXPECT_FALSE(TextureStackRenderer::create(Volume(), flatTf(0.1)));
  auto r = TextureStackRenderer::create(vol, flatTf(0.1));
  ASSERT_TRUE(r);
  Camera cam = orthoCamera({0.5, 0.5, 0.5}, {0, 0, 1}, 2, 4);
  RenderSettings nanStep = settingsFor(CompositeMode::kDvr);
  nanStep.sampleStep = std::nan("");
  auto img = r->render(cam, nanStep);
  ASSERT_FALSE(img);
  EXPECT_EQ(img.error().code, ErrorCode::kBadUsage);
  nanStep.sampleStep = 0.0;
  EXPECT_FALSE(r->render(cam, nanStep));
  cam.width = 0;
  img = r->render(cam, settingsFor(CompositeMode::kDvr));
  ASSERT_FALSE(img);
  EXPECT_EQ(img.error().code, ErrorCode::kBadUsage);
}

}  // namespace
}  // namespace dc::volume::gl
