#include "volume/window.h"

#include <cmath>

namespace dc::volume {

std::uint8_t Window::map(double v) const {
  if (!(v > lo)) return 0;  // NaN maps to 0 too
  if (v >= hi) return 255;
  return static_cast<std::uint8_t>(std::lround((v - lo) / (hi - lo) * 255.0));
}

Result<Volume> windowTo8Bit(const Volume& volume, const Window& window) {
  if (!(window.hi > window.lo) || !std::isfinite(window.lo) || !std::isfinite(window.hi)) {
    return badUsage("window cut-offs must be finite with lo < hi");
  }
  auto out = Volume::allocate(volume.dims(), ScalarType::kU8, "windowed volume");
  if (!out) return out;
  out->setWorldFromVoxel(volume.worldFromVoxel());
  auto dst = out->voxels<std::uint8_t>();
  const auto s = volume.scaling();
  visitVoxels(volume, [&](auto src) {
    for (std::size_t i = 0; i < src.size(); ++i) {
      dst[i] = window.map(s.apply(static_cast<double>(src[i])));
    }
  });
  return out;
}

}  // namespace dc::volume
