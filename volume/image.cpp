#include "volume/image.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <mutex>
#include <new>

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
  return status == 1 ? badInput(path, message) : ioError(path, message);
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
  if (!std::filesystem::is_regular_file(path, ec))
    return badInput(path, "is not a regular file (a folder, device, FIFO or socket)");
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
  if (const int status = module->read(path.c_str(), alloc, &img, message.data(), message.size());
      status != 0) {
    return moduleError(path, status, message.data());
  }
  return img;
}

}  // namespace dc::volume
