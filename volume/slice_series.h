// Numbered raw slice series: one headerless file per z slice (like Stanford's CThead.1 …
// CThead.113), read in NUMERIC order of the number in the name, straight into one volume.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "volume/byte_stream.h"
#include "volume/volume.h"
#include "volume/volume_io.h"

namespace dc::volume {

// A printf pattern must hold exactly one %d (optionally %0Nd) and no other conversion.
[[nodiscard]] Result<void> checkSlicePattern(const std::string& pattern);
[[nodiscard]] std::vector<std::string> sliceFilesFromPattern(const std::string& pattern,
                                                             std::int64_t first,
                                                             std::int64_t count);

// The largest group of files in `folder` named prefix + number + suffix, sorted by number;
// fails when there is none or the numbers have gaps.
[[nodiscard]] Result<std::vector<std::string>> numberedFiles(const std::string& folder);

// Reads slice files of nx·ny voxels each into one volume; `what` names the series in errors.
[[nodiscard]] Result<Volume> readSliceFiles(const std::vector<std::string>& files, std::int64_t nx,
                                            std::int64_t ny, ScalarType type, Endian endian,
                                            const std::string& what);

// A folder (or pattern "dir/name.%d") of headerless slices: a sidecar in the folder with
// "slices" decides the layout; without one, the slice size tells it (square 8- or 16-bit
// slices; 16-bit read as int16 with the byte order under which neighbours vary least).
[[nodiscard]] Result<Volume> readSliceFolder(const std::string& folder, const LoadOptions& options);

// A pattern "dir/CThead.%d": files numbered from 0 or 1 up to the first missing number.
[[nodiscard]] Result<Volume> readSlicePattern(const std::string& pattern);

// Of the two byte orders, the one under which 16-bit neighbours differ least (real images
// are smooth; the wrong order looks like noise).
[[nodiscard]] Endian guessEndian16(std::span<const std::byte> bytes, std::int64_t rowLength);

}  // namespace dc::volume
