#include "volume/image.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <mutex>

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

// libpng prints its errors on stderr itself before OIIO hands them to us (a truncated PNG gave
// three lines); while a file is decoded, stderr goes to /dev/null and the error comes back
// once, through the reader's error text. One decode at a time holds the redirection.
class QuietStderr {
 public:
  QuietStderr() : lock_(mutex()) {
    std::fflush(stderr);
    saved_ = ::dup(STDERR_FILENO);
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDERR_FILENO);
    if (null >= 0) ::close(null);
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, STDERR_FILENO);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  int saved_ = -1;
};

// The first line of a reader's error text (OIIO may repeat the error on further lines).
std::string firstLine(const std::string& text) {
  return text.substr(0, text.find('\n'));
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
  QuietStderr quiet;
  auto in = OIIO::ImageInput::open(path);
  if (!in) return badInput(path, "cannot read image: " + firstLine(OIIO::geterror()));
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
      static_cast<long long>(spec.width) * spec.height > (1LL << 30)) {
    return badInput(path, "image has an invalid size");
  }
  Image img(spec.width, spec.height, spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
    return badInput(path, "cannot decode image: " + firstLine(in->geterror()));
  }
  in->close();
  return img;
}

}  // namespace dc::volume
