// Small synthetic scenes for seed 000's tests: a float volume with nested shells and a
// gradient (so every ray sees structure), a context and a focus transfer function, and the
// face-on camera of the paper's Table 1.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "volume/camera.h"
#include "volume/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume::testing {

inline Volume shellVolume(int n, float phase = 0.0f) {
  Volume v = *Volume::allocate({n, n, n}, ScalarType::kF32, "shells");
  auto vox = v.voxels<float>();
  const float c = 0.5f * static_cast<float>(n - 1);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float r = glm::length(glm::vec3(i, j, k) - c) / c;
        vox[i + n * (j + static_cast<std::size_t>(n) * k)] =
            0.5f + 0.4f * std::sin(9.0f * r + phase) + 0.1f * static_cast<float>(i) / n;
      }
  return v;
}

// Context: faint grey over the whole range; focus: red, much more opaque on the shells.
inline TransferFunction contextTf() {
  return TransferFunction({{0.0, {0.6, 0.6, 0.6}}, {1.0, {0.9, 0.9, 0.9}}},
                          {{0.0, 0.0}, {0.5, 0.02}, {1.0, 0.05}});
}
inline TransferFunction focusTf() {
  return TransferFunction({{0.0, {1.0, 0.2, 0.1}}, {1.0, {1.0, 0.9, 0.2}}},
                          {{0.0, 0.0}, {0.6, 0.0}, {0.8, 0.3}, {1.0, 0.6}});
}

// Table 1's view of an n³ cube: face-on along −z, 40° field of view, the front face just
// filling the n² image.
inline Camera faceOnCamera(const Volume& v, int pixels) {
  const auto box = v.worldBounds();
  const glm::dvec3 c = 0.5 * (box[0] + box[1]);
  const double half = 0.5 * (box[1].x - box[0].x);
  const double dist = half / std::tan(glm::radians(20.0));
  const glm::dvec3 eye(c.x, c.y, box[1].z + dist);
  return Camera::lookAt(eye, c, {0, 1, 0}, 40.0, pixels, pixels, 0.25 * dist,
                        dist + 4.0 * (box[1].z - box[0].z));
}

inline double maxDiff(const Image& a, const Image& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  return m;
}

}  // namespace dc::volume::testing
