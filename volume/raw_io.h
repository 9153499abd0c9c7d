// Raw voxels described by a JSON sidecar, and our raw + sidecar writer.
//
// Sidecar (`file.raw.json` beside `file.raw`, or `file.json`; or opened itself):
//   {"dims": [nx, ny, nz], "type": "i16", "endian": "big", "spacing": [1, 1, 2],
//    "origin": [0, 0, 0], "world_from_voxel": [[...4], [...4], [...4], [0, 0, 0, 1]],
//    "scaling": {"slope": 1, "intercept": 0}, "encoding": "raw" | "gzip", "offset": 0,
//    "data": "file.raw"}
// or, for a numbered slice series, "slices": "CThead.%d", "first": 1, "last": 113 with
// "dims": [nx, ny] (one file per slice, in numeric order). Paths are relative to the sidecar.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"

namespace dc::volume {

struct RawSidecar {
  Dims dims{0, 0, 0};  // for a series dims[2] is last − first + 1
  ScalarType type = ScalarType::kU8;
  Endian endian = Endian::kLittle;
  Encoding encoding = Encoding::kRaw;
  std::uint64_t offset = 0;
  glm::dmat4 worldFromVoxel{1.0};
  bool patientOriented = false;  // "world_from_voxel" given: RAS, like every world frame
  ValueScaling scaling;
  std::string data;    // data file, empty when the sidecar's name tells it
  std::string slices;  // printf pattern with one %d for a series, else empty
  std::int64_t first = 0;
};

// Type names accepted in sidecars: u8/uint8/uchar, i16/int16/short, u16/uint16/ushort, f32/float.
[[nodiscard]] std::optional<ScalarType> parseTypeName(std::string_view name);

[[nodiscard]] Result<RawSidecar> parseRawSidecar(std::string_view json, const std::string& path);

// The sidecar of a raw data file: path + ".json", else path with its extension replaced.
[[nodiscard]] std::optional<std::string> findSidecar(const std::string& dataPath);

// Reads the volume a sidecar describes; dataPath overrides its "data" (or its own name).
[[nodiscard]] Result<Volume> readRawWithSidecar(const std::string& sidecarPath,
                                                const std::string& dataPath = {});

// Writes path (raw voxels, native endian) and path + ".json".
[[nodiscard]] Result<void> writeRaw(const Volume& volume, const std::string& path);

}  // namespace dc::volume
