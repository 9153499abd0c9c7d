// vtk.js HttpDataSet image layout: a folder with index.json (vtkImageData: extent, spacing,
// origin, direction, one scalar array) and data/<id>.gz (gzip of the raw array) or data/<id>.
#pragma once

#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/byte_stream.h"
#include "volume/volume.h"

namespace dc::volume {

struct VtkJsIndex {
  Dims dims{0, 0, 0};
  ScalarType type = ScalarType::kU8;
  Endian endian = Endian::kLittle;
  glm::dmat4 worldFromVoxel{1.0};  // origin + direction · spacing, shifted to the extent start
  std::string dataPath;            // basepath/id relative to the folder, without ".gz"
  // A direction other than the identity was given (taken as RAS); vtk.js writes the identity
  // for images that never had one, so it says nothing about the patient.
  bool patientOriented = false;
};

[[nodiscard]] Result<VtkJsIndex> parseVtkJsIndex(std::string_view json, const std::string& path);

// folder: the dataset folder (holding index.json).
[[nodiscard]] Result<Volume> readVtkJs(const std::string& folder);

}  // namespace dc::volume
