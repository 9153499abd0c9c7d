// The C interface between volume/image.cpp and the image module (volume/image_module/), a
// shared object loaded with dlopen on first use. OpenImageIO and the ~260 libraries it pulls
// in stay out of every command that reads or writes no image other than PNG.
#pragma once

#include <stddef.h>

extern "C" {

// Allocates a width x height x channels float buffer on the caller's side; null on refusal.
using DcImageAlloc = float* (*)(void* context, int width, int height, int channels);

// depth: 8, 16 or 32 (float). Both return 0 on success; on failure they write a sentence
// (no file name) into error and return 1 for bad input (unknown type, undecodable file) or
// 2 for an environment failure (cannot open or write).
using DcImageWrite = int (*)(const char* path, const float* pixels, int width, int height,
                             int channels, int depth, char* error, size_t errorSize);
using DcImageRead = int (*)(const char* path, DcImageAlloc alloc, void* context, char* error,
                            size_t errorSize);

}  // extern "C"

// The symbols the module exports and the file it is built as.
inline constexpr const char* kDcImageWriteSymbol = "dc_image_write";
inline constexpr const char* kDcImageReadSymbol = "dc_image_read";
inline constexpr const char* kDcImageModuleFile = "dc_image_oiio.so";
