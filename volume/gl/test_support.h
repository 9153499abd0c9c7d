// Shared pieces of the GL tests: one offscreen context per test binary, tiny synthetic volumes,
// orthographic cameras whose pixels line up with voxels, and image comparison.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "volume/camera.h"
#include "volume/gl/offscreen_context.h"
#include "volume/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume::gl::testing {

// The context shared by a test binary (created on first use; tests skip without OSMesa).
inline OffscreenContext* sharedContext() {
  static auto ctx = OffscreenContext::create(16, 16);
  if (!ctx) return nullptr;
  (void)ctx->makeCurrent();
  return &*ctx;
}

#define DC_REQUIRE_GL()                                                \
  do {                                                                 \
    if (::dc::volume::gl::testing::sharedContext() == nullptr) {       \
      GTEST_SKIP() << "no OSMesa GL 4.5 core context on this machine"; \
    }                                                                  \
  } while (0)

// An i16 volume with value f(i, j, k), spacing 1, origin at voxel 0.
inline Volume makeVolume(const Dims& d, const std::function<double(int, int, int)>& f) {
  Volume v = *Volume::allocate(d, ScalarType::kI16, "test");
  auto vox = v.voxels<std::int16_t>();
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        vox[v.index(i, j, k)] = static_cast<std::int16_t>(std::lround(f(i, j, k)));
  return v;
}

// Constant colour and opacity over all values.
inline TransferFunction flatTf(double alpha, glm::dvec3 rgb = glm::dvec3(1.0)) {
  return TransferFunction({{0, rgb}}, {{0, alpha}});
}

// Orthographic camera looking along −dir (from +dir towards the volume centre), showing the
// window [−half, half]² around `centre` on `size` pixels.
inline Camera orthoCamera(const glm::dvec3& centre, const glm::dvec3& dir, double half, int size,
                          const glm::dvec3& up = {0, 1, 0}) {
  Camera c;
  c.width = c.height = size;
  const double dist = 4.0 * half + 100.0;
  c.cameraFromWorld = glm::lookAt(centre + dist * glm::normalize(dir), centre, up);
  c.clipFromCamera = glm::ortho(-half, half, -half, half, 1.0, 2.0 * dist);
  return c;
}

struct ImageError {
  double rmse = 0.0;
  double max = 0.0;
};

// Error over the RGB channels (on [0, 1], values clamped), and alpha.
inline ImageError compareImages(const Image& a, const Image& b) {
  ImageError e;
  if (a.width != b.width || a.height != b.height) return {1e9, 1e9};
  double sum = 0.0;
  std::size_t n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::clamp(a.at(x, y, c), 0.0f, 1.0f) -
                         std::clamp(b.at(x, y, std::min(c, b.channels - 1)), 0.0f, 1.0f);
        sum += d * d;
        e.max = std::max(e.max, std::abs(d));
        ++n;
      }
  e.rmse = std::sqrt(sum / static_cast<double>(n));
  return e;
}

}  // namespace dc::volume::gl::testing
