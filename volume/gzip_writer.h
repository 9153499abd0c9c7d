// Writing a volume file: a plain header followed by the voxel bytes, raw or gzip-compressed
// in streaming chunks (no compressed copy of the whole volume in memory).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "volume/base/result.h"

namespace dc::volume {

[[nodiscard]] Result<void> writeVolumeBytes(const std::string& path, std::string_view header,
                                            std::span<const std::byte> data, bool compress);

}  // namespace dc::volume
