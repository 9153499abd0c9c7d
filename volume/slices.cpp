#include "volume/slices.h"

#include <algorithm>
#include <cmath>

namespace dc::volume {

Image orthogonalSlices(const Volume& volume, const glm::ivec3& at, const Window& window,
                       int panelSize) {
  const auto& d = volume.dims();
  const glm::dvec3 sp = volume.spacing();
  const glm::dvec3 extent = glm::dvec3(d[0], d[1], d[2]) * sp;
  Image img(3 * panelSize, panelSize, 1);
  // Panel p shows axes (u, v) with the remaining axis fixed at `at`.
  const int axes[3][2] = {{0, 1}, {0, 2}, {1, 2}};
  for (int p = 0; p < 3; ++p) {
    const int u = axes[p][0], v = axes[p][1];
    const double scale = std::max(extent[u], extent[v]) / panelSize;  // mm per pixel
    for (int y = 0; y < panelSize; ++y) {
      for (int x = 0; x < panelSize; ++x) {
        glm::i64vec3 idx(at);
        // Centre the data in the panel; rows run downwards, so flip v for an upright view.
        const double mmU = (x + 0.5) * scale - (panelSize * scale - extent[u]) / 2;
        const double mmV = (panelSize - y - 0.5) * scale - (panelSize * scale - extent[v]) / 2;
        const auto iu = static_cast<std::int64_t>(std::floor(mmU / sp[u]));
        const auto iv = static_cast<std::int64_t>(std::floor(mmV / sp[v]));
        float grey = 0.0f;
        if (iu >= 0 && iu < d[u] && iv >= 0 && iv < d[v]) {
          idx[u] = iu;
          idx[v] = iv;
          for (int a = 0; a < 3; ++a) idx[a] = std::clamp<std::int64_t>(idx[a], 0, d[a] - 1);
          grey = window.map(volume.valueAt(idx.x, idx.y, idx.z)) / 255.0f;
        }
        img.at(p * panelSize + x, y, 0) = grey;
      }
    }
  }
  return img;
}

}  // namespace dc::volume
