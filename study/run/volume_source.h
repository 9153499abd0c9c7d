// The options every command that reads a volume from the command line shares: --spacing (the
// voxel size a raw slice series lacks, or an override) and, for the renderers, --view (an
// anatomical view of the patient, README "Orientation").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/patient_frame.h"
#include "volume/volume.h"

namespace dc::study::cli {

// What the command line says of a volume's geometry where the file is silent or wrong.
struct SourceGeometry {
  std::vector<double> spacing;  // --spacing X,Y,Z (mm); empty: the file's
  std::string orientation;      // --orientation (volume/patient_frame.h); empty: the file's
};
// --spacing X,Y,Z and --orientation IJK.
void addGeometryOptions(CLI::App* sub, SourceGeometry& geometry);
// --view auto|volume|anterior|…, stored in `view`.
void addViewOption(CLI::App* sub, std::string& view);
[[nodiscard]] std::string viewNameList();  // "auto, volume, anterior, …, inferior"

// Opens a volume with the --spacing and --orientation overrides (empty: none) and, for a file
// that states no patient orientation and is given none, prints
// volume::assumedOrientationNote once on stderr. `option` names the orientation's source in
// its error.
[[nodiscard]] Result<volume::Volume> openSource(const std::string& source,
                                                const SourceGeometry& geometry);
[[nodiscard]] Result<volume::Volume> openSource(const std::string& source,
                                                const std::optional<glm::dvec3>& spacing,
                                                const std::string& orientation = {},
                                                const std::string& option = "--orientation");

// The anatomical view `spec` asks for: nullopt for "volume" (the volume's own axes, azimuth
// about +y from +z, as before views existed); "auto": anterior for a file, the volume's own
// axes for a built-in phantom (whose stimuli and golden images keep their look). A bad name
// is a usage error naming `option`.
[[nodiscard]] Result<std::optional<volume::AnatomicalView>> resolveView(
    const std::string& spec, const std::string& source, const std::string& option = "--view");

// The rotation a renderer applies to world coordinates for the view (identity: none).
[[nodiscard]] glm::dmat3 viewRotation(const volume::Volume& volume,
                                      const std::optional<volume::AnatomicalView>& view);

}  // namespace dc::study::cli
