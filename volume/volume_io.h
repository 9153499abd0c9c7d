// Reading and writing volumes in the formats of real data sets.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/volume.h"

namespace dc::volume {

// What the command line can add to a file that does not say it (raw slice series).
struct LoadOptions {
  std::optional<glm::dvec3> spacing;  // overrides or supplies voxel spacing (aspect)
};

// A volume from a path (the format is told from the file, see volume_io.cpp) or a built-in
// phantom: "phantom:head" or "phantom:head:N" (N³, default 128), "phantom:head:NXxNYxNZ".
[[nodiscard]] Result<Volume> openVolume(std::string_view source, const LoadOptions& options = {});

// Parses "phantom:head[:N|:NXxNYxNZ]"; nullopt when source is not a phantom spec.
[[nodiscard]] std::optional<Result<Volume>> openPhantom(std::string_view source);

// Reads a volume file, dispatching on its content and extension.
[[nodiscard]] Result<Volume> readVolumeFile(const std::string& path, const LoadOptions& options);

}  // namespace dc::volume
