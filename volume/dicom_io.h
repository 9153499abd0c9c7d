// DICOM image series: a folder of single-frame slices (uncompressed transfer syntaxes:
// implicit/explicit VR little endian, explicit VR big endian), sorted by ImagePositionPatient
// along the slice normal, with RescaleSlope/RescaleIntercept as the volume's ValueScaling.
//
// Why not OpenImageIO: its DICOM reader (through DCMTK's DicomImage) hands out rendered
// pixels rescaled to its own output range and does not expose ImagePositionPatient,
// ImageOrientationPatient or PixelSpacing, so it can neither sort a series nor keep the
// stored values. This small parser reads what a volume needs and nothing else.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"

namespace dc::volume {

struct DicomSlice {
  std::int64_t rows = 0, columns = 0;
  int bitsAllocated = 0;
  bool signedPixels = false;
  std::optional<glm::dvec3> position;                    // ImagePositionPatient (LPS, mm)
  std::optional<std::array<glm::dvec3, 2>> orientation;  // row and column directions
  glm::dvec2 pixelSpacing{1.0, 1.0};                     // (between rows, between columns)
  ValueScaling scaling;
  std::int64_t instanceNumber = 0;
  std::string seriesUid;
  Endian endian = Endian::kLittle;
  std::uint64_t pixelOffset = 0, pixelBytes = 0;  // within the file
};

// True when the file has the DICOM preamble ("DICM" at byte 128).
[[nodiscard]] bool looksLikeDicom(const std::string& path);

// Parses one DICOM file's bytes up to the pixel data.
[[nodiscard]] Result<DicomSlice> parseDicom(std::span<const std::byte> bytes,
                                            const std::string& path);

// All DICOM files of `folder` (of one series; `seriesOf` picks the series of that file).
[[nodiscard]] Result<Volume> readDicomSeries(const std::string& folder,
                                             const std::string& seriesOf = {});

}  // namespace dc::volume
