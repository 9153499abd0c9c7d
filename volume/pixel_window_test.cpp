// Pixel windows: a sphere's screen footprint holds every pixel whose ray meets the sphere
// (and little more), and a cropped camera casts the full camera's rays.
#include "volume/pixel_window.h"

#include <random>

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

// Whether the ray through pixel (px, py)'s centre passes within `radius` of `centre` in front
// of its start on the near plane.
bool rayMeets(const Camera& cam, int px, int py, const glm::dvec3& centre, double radius) {
  const Ray r = cam.rayThroughPixel(px + 0.5, py + 0.5);
  const double t = std::max(0.0, glm::dot(centre - r.origin, r.direction));
  return glm::length(r.origin + t * r.direction - centre) <= radius;
}

// Every pixel whose ray meets a random sphere lies in the footprint; the footprint is not much
// larger than the pixels that do (a margin of a few pixels around the projected sphere).
TEST(PixelWindow, SphereFootprintHoldsEveryPixelItsRaysMeet) {
  const Camera cam = Camera::lookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40, 64, 48, 0.5, 100);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-4, 4), rad(0.05, 2.5);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const glm::dvec3 c(pos(rng), pos(rng), pos(rng));
    const double radius = rad(rng);
    const PixelRect f = sphereFootprint(cam, c, radius);
    PixelRect hit;
    for (int py = 0; py < cam.height; ++py)
      for (int px = 0; px < cam.width; ++px) {
        if (!rayMeets(cam, px, py, c, radius)) continue;
        EXPECT_TRUE(f.contains(px, py)) << k << " pixel " << px << "," << py;
        hit = unite(hit, {px, py, px + 1, py + 1});
      }
    if (hit.empty()) continue;
    ++checked;
    // The box of a sphere far from the axis projects wider than the sphere itself.
    EXPECT_LE(f.width(), 2 * hit.width() + 6) << k;
    EXPECT_LE(f.height(), 2 * hit.height() + 6) << k;
  }
  EXPECT_GT(checked, 100);
}

// A sphere around the eye or reaching its plane covers the whole image; one behind the camera,
// beside the frustum or of radius 0 covers nothing.
TEST(PixelWindow, SphereFootprintEdges) {
  const Camera cam = Camera::lookAt({0, 0, 10}, {0, 0, 0}, {0, 1, 0}, 40, 64, 48, 0.5, 100);
  const PixelRect whole{0, 0, 64, 48};
  EXPECT_EQ(sphereFootprint(cam, {0, 0, 10}, 1.0), whole);
  EXPECT_EQ(sphereFootprint(cam, {0.5, 0, 9.5}, 1.0), whole);
  EXPECT_EQ(sphereFootprint(cam, {3, 0, 10.5}, 3.0), whole);   // straddles the eye's plane
  EXPECT_TRUE(sphereFootprint(cam, {0, 0, 20}, 1.0).empty());  // behind the eye
  EXPECT_TRUE(sphereFootprint(cam, {40, 0, 0}, 1.0).empty());  // beside the frustum
  EXPECT_TRUE(sphereFootprint(cam, {0, 0, 0}, 0.0).empty());
  const PixelRect part = sphereFootprint(cam, {4.5, 0, 0}, 1.0);  // across the right edge
  EXPECT_EQ(part.x1, 64);
  EXPECT_GT(part.x0, 32);
  Camera ortho = cam;
  ortho.clipFromCamera = glm::dmat4(1.0);
  ortho.clipFromCamera[0][0] = ortho.clipFromCamera[1][1] = 0.2;
  ortho.clipFromCamera[2][2] = -0.02;
  const PixelRect o = sphereFootprint(ortho, {0, 0, 0}, 1.0);
  EXPECT_FALSE(o.empty());
  EXPECT_LT(o.area(), whole.area() / 4);
}

// The cropped camera's ray through its pixel (x, y) is the full camera's through (x + x0, y + y0).
TEST(PixelWindow, CropCameraCastsTheSameRays) {
  const Camera cam = Camera::lookAt({1, 2, 10}, {0, 0, 0}, {0, 1, 0}, 40, 64, 48, 0.5, 100);
  const Camera crop = cropCamera(cam, {10, 7}, {20, 9});
  EXPECT_EQ(crop.width, 20);
  EXPECT_EQ(crop.height, 9);
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 20; ++x) {
      const Ray a = crop.rayThroughPixel(x + 0.5, y + 0.5);
      const Ray b = cam.rayThroughPixel(x + 10.5, y + 7.5);
      EXPECT_LT(glm::length(a.origin - b.origin), 1e-9);
      EXPECT_LT(glm::length(a.direction - b.direction), 1e-12);
    }
}

}  // namespace
}  // namespace dc::volume
