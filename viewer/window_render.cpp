#include "viewer/window_render.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

// Bilinear interpolation of the coarse window `c` (its pixel centres spread evenly over rect)
// into rect of `out`.
void upsample(const Image& c, const PixelRect& rect, Image& out) {
  const double sx = static_cast<double>(c.width) / rect.width();
  const double sy = static_cast<double>(c.height) / rect.height();
  const int ch = out.channels;
  for (int y = rect.y0; y < rect.y1; ++y) {
    const double v = std::clamp((y - rect.y0 + 0.5) * sy - 0.5, 0.0, c.height - 1.0);
    const int v0 = static_cast<int>(v), v1 = std::min(v0 + 1, c.height - 1);
    const auto fy = static_cast<float>(v - v0);
    for (int x = rect.x0; x < rect.x1; ++x) {
      const double u = std::clamp((x - rect.x0 + 0.5) * sx - 0.5, 0.0, c.width - 1.0);
      const int u0 = static_cast<int>(u), u1 = std::min(u0 + 1, c.width - 1);
      const auto fx = static_cast<float>(u - u0);
      for (int k = 0; k < ch; ++k) {
        const float top = c.at(u0, v0, k) + fx * (c.at(u1, v0, k) - c.at(u0, v0, k));
        const float bottom = c.at(u0, v1, k) + fx * (c.at(u1, v1, k) - c.at(u0, v1, k));
        out.at(x, y, k) = top + fy * (bottom - top);
      }
    }
  }
}

}  // namespace

void copyWindow(const Image& from, const PixelRect& rect, Image& to) {
  const std::size_t c = from.channels, n = static_cast<std::size_t>(rect.width()) * c;
  for (int y = rect.y0; y < rect.y1; ++y) {
    const std::size_t at = (static_cast<std::size_t>(y) * from.width + rect.x0) * c;
    std::copy(&from.pixels[at], &from.pixels[at] + n, &to.pixels[at]);
  }
}

Result<std::int64_t> renderWindow(const RayCaster& caster, const Camera& camera,
                                  const PixelRect& rect, int stride, const RenderSettings& settings,
                                  const SampleHooks& hooks, Image& out) {
  if (stride < 1) return makeError(ErrorCode::kInternal, strf("window stride %d", stride));
  if (out.width != camera.width || out.height != camera.height || out.channels != 4)
    return makeError(ErrorCode::kInternal,
                     strf("window render into %dx%dx%d for a %dx%d camera", out.width, out.height,
                          out.channels, camera.width, camera.height));
  if (rect.empty()) return 0;
  Camera window = cropCamera(camera, {rect.x0, rect.y0}, {rect.width(), rect.height()});
  if (stride > 1) {
    // The same frustum at fewer pixels: its rays spread evenly over the window.
    window.width = std::max(1, (rect.width() + stride - 1) / stride);
    window.height = std::max(1, (rect.height() + stride - 1) / stride);
  }
  auto im = caster.render(window, settings, hooks);
  if (!im) return std::unexpected(im.error());
  if (stride > 1) {
    upsample(*im, rect, out);
  } else {
    const std::size_t c = out.channels, n = static_cast<std::size_t>(rect.width()) * c;
    for (int y = 0; y < rect.height(); ++y)
      std::copy(&im->pixels[static_cast<std::size_t>(y) * n],
                &im->pixels[static_cast<std::size_t>(y) * n] + n,
                &out.pixels[(static_cast<std::size_t>(y + rect.y0) * out.width + rect.x0) * c]);
  }
  return static_cast<std::int64_t>(window.width) * window.height;
}

}  // namespace dc::viewer
