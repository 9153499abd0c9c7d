// NRRD (teem's "nearly raw raster data"): attached (.nrrd) and detached (.nhdr) headers,
// raw and gzip encodings, either endian; `sizes`, `spacings`, `space directions`,
// `space origin`. Writer: attached header, raw or gzip.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"
#include "volume/volume_io.h"

namespace dc::volume {

struct NrrdHeader {
  ScalarType type = ScalarType::kU8;
  Dims dims{0, 0, 0};
  Endian endian = Endian::kLittle;
  Encoding encoding = Encoding::kRaw;
  glm::dmat4 worldFromVoxel{1.0};  // RAS (an LPS space is converted)
  bool patientOriented = false;    // space is RAS or LPS (a patient frame)
  ValueScaling scaling;            // from our key "depthcue_scaling:=slope intercept"
  std::string dataFile;            // as written in the header; empty when attached
  std::int64_t byteSkip = 0;       // −1: the data are the last bytes of a raw file
  std::uint64_t headerBytes = 0;   // where attached data begin
};

// Parses the header at the start of `text` (the first bytes of the file; attached data may
// follow the blank line). Errors name `path` and the header line.
[[nodiscard]] Result<NrrdHeader> parseNrrdHeader(std::string_view text, const std::string& path);

[[nodiscard]] Result<Volume> readNrrd(const std::string& path);

// Attached header, native endian; gzip when compress is true.
[[nodiscard]] Result<void> writeNrrd(const Volume& volume, const std::string& path,
                                     bool compress = false);

}  // namespace dc::volume
