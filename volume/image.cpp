#include "volume/image.h"

#include <algorithm>
#include <filesystem>

#include <OpenImageIO/imageio.h>

#include "volume/base/input_file.h"

namespace dc::volume {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

Result<void> writeImage(const std::string& path, const Image& image, PixelDepth depth) {
  if (image.width <= 0 || image.height <= 0 || image.channels <= 0 ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * image.height * image.channels) {
    return makeError(ErrorCode::kInternal, "writeImage: image has inconsistent size");
  }
  const std::string ext = lowerExtension(path);
  if (depth == PixelDepth::kAuto) {
    depth = ext == ".exr"                       ? PixelDepth::kF32
            : (ext == ".tif" || ext == ".tiff") ? PixelDepth::kU16
                                                : PixelDepth::kU8;
  }
  auto out = OIIO::ImageOutput::create(path);
  if (!out)
    return badUsage(path + ": no image writer for this file type (" + OIIO::geterror() + ")");
  OIIO::TypeDesc type = depth == PixelDepth::kF32   ? OIIO::TypeDesc::FLOAT
                        : depth == PixelDepth::kU16 ? OIIO::TypeDesc::UINT16
                                                    : OIIO::TypeDesc::UINT8;
  OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
  if (!out->open(path, spec)) return ioError(path, "cannot write image: " + out->geterror());
  // OIIO converts from float, clamping to [0, 1] for integer files.
  if (!out->write_image(OIIO::TypeDesc::FLOAT, image.pixels.data()))
    return ioError(path, "cannot write image: " + out->geterror());
  if (!out->close()) return ioError(path, "cannot finish image: " + out->geterror());
  return {};
}

Result<Image> readImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return badInput(path, "image file does not exist");
  if (auto size = fileSize(path); !size) return std::unexpected(size.error());
  auto in = OIIO::ImageInput::open(path);
  if (!in) return badInput(path, "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
      static_cast<long long>(spec.width) * spec.height > (1LL << 30)) {
    return badInput(path, "image has an invalid size");
  }
  Image img(spec.width, spec.height, spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
    return badInput(path, "cannot decode image: " + in->geterror());
  }
  in->close();
  return img;
}

}  // namespace dc::volume
