// A float image in memory and its I/O: PNG written here, everything else (and PNG reading)
// through OpenImageIO in the image module, loaded on first use (volume/image_module_abi.h).
#pragma once

#include <string>
#include <vector>

#include "volume/base/result.h"

namespace dc::volume {

// Interleaved channels, row 0 at the top, values nominally in [0, 1].
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> pixels;

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, fill) {}
  [[nodiscard]] float& at(int x, int y, int c) {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  [[nodiscard]] float at(int x, int y, int c) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

enum class PixelDepth { kAuto, kU8, kU16, kF32 };

// Writes by the file's extension (.png, .tif/.tiff, .exr, ...). kAuto: 8-bit PNG, 16-bit TIFF,
// float EXR. Values are clamped to [0, 1] for integer formats.
[[nodiscard]] Result<void> writeImage(const std::string& path, const Image& image,
                                      PixelDepth depth = PixelDepth::kAuto);
// Reads any format OpenImageIO knows; integer formats are mapped to [0, 1].
[[nodiscard]] Result<Image> readImage(const std::string& path);

}  // namespace dc::volume
