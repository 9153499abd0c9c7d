// NIfTI-1: single file (.nii, .nii.gz, magic "n+1") and header/image pairs (.hdr/.img,
// "ni1"), either endian; scl_slope/scl_inter (slope 0 means none); sform, else qform, else
// pixdim gives worldFromVoxel (RAS, NIfTI's world).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"

namespace dc::volume {

inline constexpr std::size_t kNiftiHeaderBytes = 348;

struct NiftiHeader {
  ScalarType type = ScalarType::kU8;
  Dims dims{0, 0, 0};
  Endian endian = Endian::kLittle;
  bool pair = false;  // "ni1": the voxels are in a separate .img file
  std::uint64_t voxOffset = 0;
  glm::dmat4 worldFromVoxel{1.0};
  bool patientOriented = false;  // sform_code or qform_code > 0: worldFromVoxel is RAS
  ValueScaling scaling;
};

// Parses the 348 header bytes; errors name `path` and the offending field.
[[nodiscard]] Result<NiftiHeader> parseNiftiHeader(std::span<const std::byte> bytes,
                                                   const std::string& path);

[[nodiscard]] Result<Volume> readNifti(const std::string& path);

}  // namespace dc::volume
