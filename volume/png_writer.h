// PNG files written without OpenImageIO (zlib only): the images most commands write.
#pragma once

#include <string>

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::volume {

// 1 to 4 channels (grey, grey + alpha, RGB, RGBA) at 8 or 16 bits. Values are clamped to
// [0, 1] and rounded half away from zero (NaN as 0), and colour is divided by a 2- or
// 4-channel image's alpha (ours is premultiplied, PNG's straight), as OpenImageIO does.
[[nodiscard]] Result<void> writePng(const std::string& path, const Image& image, int bits);

}  // namespace dc::volume
