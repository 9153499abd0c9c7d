// The one way a file the user names is opened for reading. A missing file, a folder, a device
// (/dev/zero) or a FIFO is bad input naming the file, found before the file is opened: opening
// a FIFO blocks until a writer comes, and a device may never end.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "volume/base/result.h"

namespace dc {

struct InputFileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
using InputFile = std::unique_ptr<std::FILE, InputFileCloser>;

// Size of a regular file, or bad input naming it (missing, a folder, not a regular file).
[[nodiscard]] Result<std::uint64_t> fileSize(const std::string& path);
// Opens a regular file for binary reading after the checks of fileSize; the open itself never
// blocks (a file replaced by a FIFO in between is refused too).
[[nodiscard]] Result<InputFile> openInputFile(const std::string& path);
// A whole file as text; refuses files above maxBytes before reading them.
[[nodiscard]] Result<std::string> readTextFile(const std::string& path,
                                               std::uint64_t maxBytes = std::uint64_t{16} << 20);

}  // namespace dc
