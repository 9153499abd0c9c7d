#include "volume/raycaster.h"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/phantom.h"

namespace dc::volume {
namespace {

Volume constantVolume(const Dims& d, float value) {
  Volume v = *Volume::allocate(d, ScalarType::kF32);
  for (float& x : v.voxels<float>()) x = value;
  return v;
}

// White, constant opacity a for every value.
TransferFunction flatTf(double a, glm::dvec3 rgb = glm::dvec3(1.0)) {
  return TransferFunction({{0, rgb}, {1, rgb}}, {{0, a}, {1, a}});
}

// Colour white; opacity ramps linearly 0 at value 0 to `top` at value 1.
TransferFunction rampTf(double top) {
  return TransferFunction({{0, glm::dvec3(1)}, {1, glm::dvec3(1)}}, {{0, 0}, {1, top}});
}

Camera orthoCamera(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                   double halfWidth, int w, int h) {
  Camera c;
  c.width = w;
  c.height = h;
  c.cameraFromWorld = glm::lookAt(eye, target, up);
  const double halfH = halfWidth * h / w;
  c.clipFromCamera = glm::ortho(-halfWidth, halfWidth, -halfH, halfH, 0.01, 1000.0);
  return c;
}

RenderSettings exactSettings(double step) {
  RenderSettings s;
  s.sampleStep = step;
  s.terminationOpacity = 1.0;  // no early termination: results are closed forms
  return s;
}

float centre(const Image& im, int c) {
  return im.at(im.width / 2, im.height / 2, c);
}

double slabAlpha(double a, double length) {
  return 1.0 - std::pow(1.0 - a, length);
}

// A constant slab of opacity a (per unit length) and thickness L composites to 1 − (1 − a)^L
// for any step, including steps that do not divide L.
TEST(RayCaster, ConstantSlabMatchesClosedForm) {
  const Volume v = constantVolume({4, 4, 10}, 0.5f);
  const Camera cam = orthoCamera({1.5, 1.5, 50}, {1.5, 1.5, 0}, {0, 1, 0}, 1.0, 9, 9);
  for (double step : {1.0, 0.5, 0.3, 0.125, 3.7}) {
    auto im = renderRayCast(v, flatTf(0.2), cam, exactSettings(step));
    ASSERT_TRUE(im);
    EXPECT_NEAR(centre(*im, 0), slabAlpha(0.2, 10.0), 2e-5) << "step " << step;
    EXPECT_FLOAT_EQ(centre(*im, 3), 1.0f);
  }
}

// Thousands of samples per ray (1/1024 voxel over 10 voxels) still give the closed form.
TEST(RayCaster, ThousandsOfSamplesPerRay) {
  const Volume v = constantVolume({2, 2, 10}, 0.5f);
  const Camera cam = orthoCamera({0.5, 0.5, 50}, {0.5, 0.5, 0}, {0, 1, 0}, 0.5, 3, 3);
  RenderStats stats;
  const RayCaster rc(v, flatTf(0.05));
  auto im = rc.render(cam, exactSettings(1.0 / 1024), {}, &stats);
  ASSERT_TRUE(im);
  EXPECT_NEAR(centre(*im, 0), slabAlpha(0.05, 10.0), 2e-4);
  EXPECT_GE(stats.samples / std::max<std::int64_t>(stats.rays, 1), 10000);
}

// Opacity 0 everywhere leaves the background; opacity 1 shows the first sample's colour.
TEST(RayCaster, OpacityZeroAndOne) {
  const Volume v = constantVolume({6, 6, 6}, 0.5f);
  const Camera cam = orthoCamera({2.5, 2.5, 40}, {2.5, 2.5, 0}, {0, 1, 0}, 2.0, 8, 8);
  RenderSettings s = exactSettings(0.5);
  s.background = {0.1, 0.2, 0.3, 1.0};
  auto zero = renderRayCast(v, flatTf(0.0), cam, s);
  ASSERT_TRUE(zero);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      EXPECT_FLOAT_EQ(zero->at(x, y, 0), 0.1f);
      EXPECT_FLOAT_EQ(zero->at(x, y, 2), 0.3f);
    }
  auto one = renderRayCast(v, flatTf(1.0, {0.2, 0.4, 0.6}), cam, s);
  ASSERT_TRUE(one);
  EXPECT_NEAR(centre(*one, 0), 0.2f, 1e-6);
  EXPECT_NEAR(centre(*one, 1), 0.4f, 1e-6);
  EXPECT_NEAR(centre(*one, 2), 0.6f, 1e-6);
  EXPECT_FLOAT_EQ(centre(*one, 3), 1.0f);
}

// MIP of a single bright voxel is its classified value on the ray through it, background
// elsewhere; MinIP of a single dark voxel likewise.
TEST(RayCaster, MipAndMinipOfSingleVoxel) {
  Volume v = constantVolume({5, 5, 5}, 0.0f);
  v.voxels<float>()[v.index(2, 2, 2)] = 1.0f;
  const Camera cam = orthoCamera({2, 2, 30}, {2, 2, 0}, {0, 1, 0}, 2.5, 5, 5);
  RenderSettings s = exactSettings(1.0);
  s.mode = CompositeMode::kMip;
  auto mip = renderRayCast(v, rampTf(0.8), cam, s);
  ASSERT_TRUE(mip);
  EXPECT_NEAR(mip->at(2, 2, 0), 0.8f, 1e-6);  // α·white over black
  EXPECT_NEAR(mip->at(0, 0, 0), 0.0f, 1e-6);
  for (float& x : v.voxels<float>()) x = 1.0f - x;  // now one dark voxel in a bright cube
  s.mode = CompositeMode::kMinip;
  auto minip = renderRayCast(v, rampTf(0.8), cam, s);
  ASSERT_TRUE(minip);
  EXPECT_NEAR(minip->at(2, 2, 0), 0.0f, 1e-6);
  EXPECT_NEAR(minip->at(0, 0, 0), 0.8f, 1e-6);
}

// Additive projection of a box: Σ α·Δs / D equals the box's integral over the depth extent.
TEST(RayCaster, AdditiveProjectionOfBox) {
  Volume v = constantVolume({8, 8, 8}, 0.0f);
  for (int k = 2; k <= 5; ++k)
    for (int j = 2; j <= 5; ++j)
      for (int i = 2; i <= 5; ++i) v.voxels<float>()[v.index(i, j, k)] = 1.0f;
  const Camera cam = orthoCamera({3, 3, 40}, {3, 3, 0}, {0, 1, 0}, 0.5, 3, 3);
  for (double step : {1.0, 0.5, 0.25}) {
    RenderSettings s = exactSettings(step);
    s.mode = CompositeMode::kAdditive;
    auto im = renderRayCast(v, rampTf(0.5), cam, s);
    ASSERT_TRUE(im);
    // Through voxel column (3, 3): the interpolated profile integrates to 4 over depth 8.
    EXPECT_NEAR(centre(*im, 0), 0.5 * 4.0 / 8.0, 1e-5) << "step " << step;
    s.additiveDepth = 4.0;
    im = renderRayCast(v, rampTf(0.5), cam, s);
    EXPECT_NEAR(centre(*im, 0), 0.5, 1e-5);
  }
}

// A 1×1×1 volume and a 1×N×1 column render their closed forms from several sides.
TEST(RayCaster, DegenerateVolumes) {
  const Volume one = constantVolume({1, 1, 1}, 0.5f);
  auto a =
      renderRayCast(one, flatTf(0.3), orthoCamera({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 0.25, 3, 3),
                    exactSettings(0.5));
  ASSERT_TRUE(a);
  EXPECT_NEAR(centre(*a, 0), 0.3, 1e-5);
  auto p = renderRayCast(one, flatTf(0.3),
                         Camera::lookAt({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 10, 9, 9, 0.1, 100),
                         exactSettings(0.5));
  ASSERT_TRUE(p);
  EXPECT_NEAR(centre(*p, 0), 0.3, 1e-5);
  const Volume column = constantVolume({1, 7, 1}, 0.5f);
  auto side =
      renderRayCast(column, flatTf(0.3), orthoCamera({0, 3, 10}, {0, 3, 0}, {0, 1, 0}, 0.25, 3, 3),
                    exactSettings(0.5));
  ASSERT_TRUE(side);
  EXPECT_NEAR(centre(*side, 0), 0.3, 1e-5);
  auto along =
      renderRayCast(column, flatTf(0.3), orthoCamera({0, 20, 0}, {0, 3, 0}, {0, 0, -1}, 0.25, 3, 3),
                    exactSettings(0.5));
  ASSERT_TRUE(along);
  EXPECT_NEAR(centre(*along, 0), slabAlpha(0.3, 7.0), 1e-5);
}

// A view exactly on the cube's diagonal crosses √3·n of constant material at the centre.
TEST(RayCaster, DiagonalView) {
  const Volume v = constantVolume({6, 6, 6}, 0.5f);
  const glm::dvec3 c(2.5);
  const Camera cam = orthoCamera(c + glm::dvec3(30), c, {0, 1, 0}, 0.5, 5, 5);
  for (double step : {1.0, 0.37}) {
    auto im = renderRayCast(v, flatTf(0.05), cam, exactSettings(step));
    ASSERT_TRUE(im);
    EXPECT_NEAR(centre(*im, 0), slabAlpha(0.05, std::sqrt(3.0) * 6.0), 1e-4);
  }
}

// A camera inside the volume composites only what lies between its near plane and the box.
TEST(RayCaster, CameraInsideVolume) {
  const Volume v = constantVolume({21, 21, 21}, 0.5f);
  const double nearDist = 0.5;
  const Camera cam = Camera::lookAt({10, 10, 10}, {10, 10, 0}, {0, 1, 0}, 30, 9, 9, nearDist, 100);
  auto im = renderRayCast(v, flatTf(0.02), cam, exactSettings(0.25));
  ASSERT_TRUE(im);
  EXPECT_NEAR(centre(*im, 0), slabAlpha(0.02, 10.5 - nearDist), 1e-4);
}

// An off-axis (asymmetric) frustum: each pixel's path through a slab is thickness/|dir.z|,
// with dir from Camera::rayThroughPixel, so the caster's rays match the camera's.
TEST(RayCaster, OffAxisFrustumMatchesCameraRays) {
  const Volume v = constantVolume({64, 64, 4}, 0.5f);
  Camera cam;
  cam.width = 16;
  cam.height = 12;
  cam.cameraFromWorld =
      glm::lookAt(glm::dvec3(31.5, 31.5, 40), glm::dvec3(31.5, 31.5, 0), glm::dvec3(0, 1, 0));
  cam.clipFromCamera = Camera::frustum(-0.1, 0.3, -0.05, 0.2, 1.0, 200.0);
  auto im = renderRayCast(v, flatTf(0.1), cam, exactSettings(0.5));
  ASSERT_TRUE(im);
  for (int y = 0; y < cam.height; y += 3)
    for (int x = 0; x < cam.width; x += 5) {
      const Ray r = cam.rayThroughPixel(x + 0.5, y + 0.5);
      EXPECT_NEAR(im->at(x, y, 0), slabAlpha(0.1, 4.0 / std::abs(r.direction.z)), 1e-4);
    }
}

// Pixels are culled by the box's projected footprint: every pixel whose ray meets the box is
// still marched (the ray count equals a brute-force count over all pixels), for a volume off
// the image's centre, a distant one, an orthographic view and an eye close beside the box.
TEST(RayCaster, FootprintKeepsEveryRayThatMeetsTheBox) {
  const Volume v = constantVolume({24, 16, 20}, 0.5f);
  const glm::dmat4 voxelFromWorld = glm::inverse(v.worldFromVoxel());
  const auto bruteForce = [&](const Camera& cam) {
    int hits = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const Ray r = cam.rayThroughPixel(x + 0.5, y + 0.5);
        const glm::dvec3 o(voxelFromWorld * glm::dvec4(r.origin, 1.0));
        const glm::dvec3 d(voxelFromWorld * glm::dvec4(r.direction, 0.0));
        double t0 = 0, t1 = 1e30;
        for (int a = 0; a < 3; ++a) {
          double ta = (-0.5 - o[a]) / d[a], tb = (v.dims()[a] - 0.5 - o[a]) / d[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        hits += t1 > t0 ? 1 : 0;
      }
    return hits;
  };
  const glm::dvec3 c(11.5, 7.5, 9.5);
  const Camera cams[] = {
      Camera::lookAt(c + glm::dvec3(30, 20, 60), c + glm::dvec3(12, -9, 0), {0, 1, 0}, 40, 64, 48,
                     0.1, 500),
      Camera::lookAt(c + glm::dvec3(-80, 30, 150), c, {0, 1, 0}, 30, 64, 64, 0.1, 500),
      orthoCamera(c + glm::dvec3(20, 30, 40), c + glm::dvec3(5, 0, 0), {0, 1, 0}, 25.0, 40, 40),
      Camera::lookAt(glm::dvec3(26, 7, 9), glm::dvec3(26, 7, -20), {0, 1, 0}, 60, 48, 48, 0.1,
                     500)};
  for (const Camera& cam : cams) {
    RenderStats st;
    const RayCaster rc(v, flatTf(0.02));
    ASSERT_TRUE(rc.render(cam, exactSettings(1.0), {}, &st));
    const int want = bruteForce(cam);
    EXPECT_GT(want, 0);
    EXPECT_LT(want, cam.width * cam.height);
    EXPECT_NEAR(static_cast<double>(st.rays), want, 2.0);
  }
}

// Constant data has a zero gradient: shading leaves it exactly as unshaded.
TEST(RayCaster, ZeroGradientIsUnshaded) {
  const Volume v = constantVolume({8, 8, 8}, 0.5f);
  const Camera cam = Camera::lookAt({3.5, 3.5, 30}, {3.5, 3.5, 3.5}, {0, 1, 0}, 20, 16, 16, 1, 100);
  RenderSettings s = exactSettings(0.5);
  auto flat = renderRayCast(v, flatTf(0.1, {0.5, 0.6, 0.7}), cam, s);
  s.shading = true;
  auto shaded = renderRayCast(v, flatTf(0.1, {0.5, 0.6, 0.7}), cam, s);
  ASSERT_TRUE(flat && shaded);
  EXPECT_EQ(flat->pixels, shaded->pixels);
}

// Shading a sphere: a surface facing the eye is brighter than its silhouette.
TEST(RayCaster, ShadingDarkensGrazingSurfaces) {
  auto ph = makeBeadsPhantom({32, 32, 32}, {1, 1, 1}, {{{15.5, 15.5, 15.5}, 10.0, 1000.0}});
  ASSERT_TRUE(ph);
  TransferFunction tf({{0, glm::dvec3(1)}, {1000, glm::dvec3(1)}}, {{0, 0}, {400, 0}, {500, 1}});
  const Camera cam = orthoCamera({15.5, 15.5, 80}, {15.5, 15.5, 15.5}, {0, 1, 0}, 16, 32, 32);
  RenderSettings s = exactSettings(0.25);
  s.shading = true;
  s.phong.specular = 0.0;
  auto im = renderRayCast(ph->volume, tf, cam, s);
  ASSERT_TRUE(im);
  EXPECT_NEAR(im->at(16, 16, 0), 1.0, 0.05);       // ambient + diffuse·1
  EXPECT_LT(im->at(16 + 9, 16, 0), 0.85f);         // near the rim: n·l small
  EXPECT_GT(im->at(16 + 9, 16, 0), 0.3f - 1e-3f);  // never below ambient on the surface
}

}  // namespace
}  // namespace dc::volume
