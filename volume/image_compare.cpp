#include "volume/image_compare.h"

#include <algorithm>
#include <cmath>

#include "volume/base/format.h"

namespace dc::volume {

Result<ImageError> compareRgb(const Image& image, const Image& reference) {
  if (image.width != reference.width || image.height != reference.height)
    return badUsage(strf("images differ in size: %dx%d against %dx%d", image.width, image.height,
                         reference.width, reference.height));
  if (image.channels < 3 || reference.channels < 3)
    return badUsage("images need at least three (colour) channels to compare");
  ImageError e;
  double sum = 0;
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  for (std::size_t p = 0; p < n; ++p) {
    for (int c = 0; c < 3; ++c) {
      const double d = static_cast<double>(image.pixels[p * image.channels + c]) -
                       reference.pixels[p * reference.channels + c];
      sum += d * d;
      e.max = std::max(e.max, std::abs(d));
    }
  }
  e.rmse = n > 0 ? std::sqrt(sum / (3.0 * n)) : 0.0;
  return e;
}

}  // namespace dc::volume
