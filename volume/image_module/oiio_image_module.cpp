// The image module: reading and writing images through OpenImageIO (TIFF, EXR, DICOM, PNG
// reading, ...) behind the C interface of volume/image_module_abi.h.
#include <cstdio>
#include <string>

#include <OpenImageIO/imageio.h>

#include "volume/image_module_abi.h"

namespace {

int fail(char* error, size_t size, int status, const std::string& message) {
  if (size > 0) std::snprintf(error, size, "%s", message.c_str());
  return status;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int dc_image_write(const char* path,
                                                                     const float* pixels, int width,
                                                                     int height, int channels,
                                                                     int depth, char* error,
                                                                     size_t errorSize) {
  try {
    auto out = OIIO::ImageOutput::create(path);
    if (!out)
      return fail(error, errorSize, 1,
                  "no image writer for this file type (" + OIIO::geterror() + ")");
    const OIIO::TypeDesc type = depth == 32   ? OIIO::TypeDesc::FLOAT
                                : depth == 16 ? OIIO::TypeDesc::UINT16
                                              : OIIO::TypeDesc::UINT8;
    OIIO::ImageSpec spec(width, height, channels, type);
    if (!out->open(path, spec))
      return fail(error, errorSize, 2, "cannot write image: " + out->geterror());
    // OIIO converts from float, clamping to [0, 1] for integer files.
    if (!out->write_image(OIIO::TypeDesc::FLOAT, pixels))
      return fail(error, errorSize, 2, "cannot write image: " + out->geterror());
    if (!out->close()) return fail(error, errorSize, 2, "cannot finish image: " + out->geterror());
    return 0;
  } catch (const std::exception& e) {
    return fail(error, errorSize, 2, std::string("cannot write image: ") + e.what());
  }
}

extern "C" __attribute__((visibility("default"))) int dc_image_read(const char* path,
                                                                    DcImageAlloc alloc,
                                                                    void* context, char* error,
                                                                    size_t errorSize) {
  try {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return fail(error, errorSize, 1, "cannot read image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0 ||
        static_cast<long long>(spec.width) * spec.height > (1LL << 30)) {
      return fail(error, errorSize, 1, "image has an invalid size");
    }
    float* pixels = alloc(context, spec.width, spec.height, spec.nchannels);
    if (pixels == nullptr) return fail(error, errorSize, 1, "image is too large");
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels))
      return fail(error, errorSize, 1, "cannot decode image: " + in->geterror());
    in->close();
    return 0;
  } catch (const std::exception& e) {
    return fail(error, errorSize, 1, std::string("cannot decode image: ") + e.what());
  }
}
