// MetaImage (ITK/VTK): .mhd header with a separate data file, or .mha with the data after
// the header ("ElementDataFile = LOCAL"); raw or zlib-compressed (CompressedData = True).
// ITK's world is LPS; worldFromVoxel is converted to our RAS.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"

namespace dc::volume {

struct MetaImageHeader {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::kU8;
  Endian endian = Endian::kLittle;
  Encoding encoding = Encoding::kRaw;
  glm::dmat4 worldFromVoxel{1.0};
  bool patientOriented = false;   // a TransformMatrix was given (LPS, converted to RAS)
  std::string dataFile;           // "LOCAL" or a file relative to the header
  std::int64_t headerSize = 0;    // HeaderSize: bytes to skip in the data file (−1: at the end)
  std::uint64_t headerBytes = 0;  // where LOCAL data begin
};

[[nodiscard]] Result<MetaImageHeader> parseMetaImageHeader(std::string_view text,
                                                           const std::string& path);

[[nodiscard]] Result<Volume> readMetaImage(const std::string& path);

}  // namespace dc::volume
