// Test support: a float volume with NaN/±inf voxels around and inside finite material, for the
// non-finite voxel policy's tests (README, "Volumes"); see volume/non_finite_test.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "volume/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume::testing {

inline constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
inline constexpr float kInf = std::numeric_limits<float>::infinity();

// 32³: a spherical shell of material (values in [0.25, 0.75]) at radius 6..8 about the centre,
// background B elsewhere in the core [4, 27]³; outside the core and in a pocket of radius 1 at
// the centre, NaN, +inf and −inf in turn (or B, for the reference).
inline Volume shellVolume(float background, bool nonFinite) {
  Volume v = *Volume::allocate({32, 32, 32}, ScalarType::kF32);
  const float bad[3] = {kNaN, kInf, -kInf};
  auto vox = v.voxels<float>();
  for (int k = 0; k < 32; ++k) {
    for (int j = 0; j < 32; ++j) {
      for (int i = 0; i < 32; ++i) {
        const double r =
            std::sqrt((i - 15.5) * (i - 15.5) + (j - 15.5) * (j - 15.5) + (k - 15.5) * (k - 15.5));
        const bool core = i >= 4 && i <= 27 && j >= 4 && j <= 27 && k >= 4 && k <= 27;
        float x = background;
        if (!core || r <= 1.0) {
          x = nonFinite ? bad[(i + j + k) % 3] : background;
        } else if (r >= 6.0 && r <= 8.0) {
          x = static_cast<float>(0.25 + 0.5 * (0.5 + 0.5 * std::sin(0.7 * i + 0.3 * j - 0.5 * k)));
        }
        vox[static_cast<std::size_t>(v.index(i, j, k))] = x;
      }
    }
  }
  v.setSpacingOrigin({1.0, 1.2, 0.9});
  return v;
}

// Transparent on [0, 0.1] and [0.9, 1] (so B = 0 and B = 1 are), opaque in the middle.
inline TransferFunction tentTf() {
  return TransferFunction({{0, glm::dvec3(0.2, 0.4, 1.0)}, {1, glm::dvec3(1.0, 0.6, 0.1)}},
                          {{0, 0}, {0.1, 0}, {0.5, 0.6}, {0.9, 0}, {1, 0}});
}

// The largest per-channel difference of two images of one size; infinite when a holds a
// non-finite value.
inline double maxAbsDiff(const Image& a, const Image& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i) {
    if (!std::isfinite(a.pixels[i])) return std::numeric_limits<double>::infinity();
    m = std::max(m, static_cast<double>(std::abs(a.pixels[i] - b.pixels[i])));
  }
  return m;
}

// Sum of the colour channels (the default background is opaque black).
inline double colourSum(const Image& im) {
  double s = 0.0;
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      for (int c = 0; c < 3; ++c) s += im.at(x, y, c);
  return s;
}

}  // namespace dc::volume::testing
