#include "volume/image.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <new>

#include "volume/base/input_file.h"
#include "volume/dynamic_library.h"
#include "volume/image_module_abi.h"
#include "volume/png_writer.h"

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
std::string firstLine(const char* text) {
  const std::string s(text);
  return s.substr(0, s.find('\n'));
}

struct ImageModule {
  DcImageWrite write = nullptr;
  DcImageRead read = nullptr;
};

// OpenImageIO's module, loaded on the first image that needs it (once per process).
Result<ImageModule> imageModule() {
  static std::once_flag once;
  static Result<ImageModule> module = makeError(ErrorCode::kInternal, "not loaded");
  std::call_once(once, [] {
    module = [&]() -> Result<ImageModule> {
      constexpr std::string_view kWhat = "the image module (OpenImageIO)";
      const auto library = loadLibrary(moduleCandidates(kDcImageModuleFile), kWhat);
      if (!library) return std::unexpected(library.error());
      const auto write = librarySymbol(*library, kDcImageWriteSymbol, kWhat);
      if (!write) return std::unexpected(write.error());
      const auto read = librarySymbol(*library, kDcImageReadSymbol, kWhat);
      if (!read) return std::unexpected(read.error());
      return ImageModule{reinterpret_cast<DcImageWrite>(*write),
                         reinterpret_cast<DcImageRead>(*read)};
    }();
  });
  return module;
}

// Status 1 from the module is the file's fault, 2 the environment's.
std::unexpected<Error> moduleError(const std::string& path, int status, const char* message) {
  return status == 1 ? badInput(path, firstLine(message)) : ioError(path, firstLine(message));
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
  if (ext == ".png" && depth != PixelDepth::kF32 && image.channels <= 4)
    return writePng(path, image, depth == PixelDepth::kU16 ? 16 : 8);
  const auto module = imageModule();
  if (!module) return std::unexpected(module.error());
  const int bits = depth == PixelDepth::kF32 ? 32 : depth == PixelDepth::kU16 ? 16 : 8;
  std::array<char, 512> message{};
  const int status = module->write(path.c_str(), image.pixels.data(), image.width, image.height,
                                   image.channels, bits, message.data(), message.size());
  if (status == 1) return badUsage(path + ": " + message.data());
  if (status != 0) return ioError(path, message.data());
  return {};
}

Result<Image> readImage(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return badInput(path, "image file does not exist");
  if (auto size = fileSize(path); !size) return std::unexpected(size.error());
  const auto module = imageModule();
  if (!module) return std::unexpected(module.error());
  Image img;
  const DcImageAlloc alloc = [](void* context, int width, int height, int channels) -> float* {
    try {
      auto* target = static_cast<Image*>(context);
      *target = Image(width, height, channels);
      return target->pixels.data();
    } catch (const std::bad_alloc&) {
      return nullptr;
    }
  };
  std::array<char, 512> message{};
  QuietStderr quiet;
  if (const int status = module->read(path.c_str(), alloc, &img, message.data(), message.size());
      status != 0) {
    return moduleError(path, status, message.data());
  }
  return img;
}

}  // namespace dc::volume
