#include "study/run/volume_source.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "study/run/commands.h"
#include "study/run/option_checks.h"
#include "volume/volume_io.h"

namespace dc::study::cli {
using namespace dc::volume;

void addGeometryOptions(CLI::App* sub, SourceGeometry& geometry) {
  sub->add_option("--spacing", geometry.spacing,
                  "voxel spacing X,Y,Z in mm (for raw slice series; overrides the file's)")
      ->delimiter(',')
      ->expected(3)
      ->check(realIn(1e-6, 1e6));  // the readers' voxel-size range (volume_geometry.h)
  sub->add_option("--orientation", geometry.orientation,
                  "patient directions of voxel axes i, j, k, e.g. LPS or LPI (for files "
                  "without orientation; overrides the file's)");
}

std::string viewNameList() {
  return "auto, volume, " + nameList(kAnatomicalViewNames);
}

void addViewOption(CLI::App* sub, std::string& view) {
  sub->add_option("--view", view,
                  "anatomical view (" + viewNameList() +
                      "); auto: anterior for files, the volume's axes for phantoms; "
                      "--azimuth/--elevation turn from it")
      ->capture_default_str();
}

Result<Volume> openSource(const std::string& source, const std::optional<glm::dvec3>& spacing,
                          const std::string& orientation, const std::string& option) {
  std::optional<glm::dmat3> axes;
  if (!orientation.empty()) {
    auto m = parseVoxelOrientation(orientation, option);
    if (!m) return std::unexpected(m.error());
    axes = *m;
  }
  LoadOptions opts;
  opts.spacing = spacing;
  auto vol = openVolume(source, opts);
  if (!vol) return vol;
  if (axes) setVoxelOrientation(*vol, *axes);
  if (!vol->patientOriented() && !vol->isPhantom()) {
    noteOnSuccess(assumedOrientationNote(source));
  }
  return vol;
}

Result<Volume> openSource(const std::string& source, const SourceGeometry& geometry) {
  std::optional<glm::dvec3> s;
  const auto& v = geometry.spacing;
  if (v.size() == 3) s = glm::dvec3(v[0], v[1], v[2]);
  return openSource(source, s, geometry.orientation);
}

Result<std::optional<AnatomicalView>> resolveView(const std::string& spec,
                                                  const std::string& source,
                                                  const std::string& option) {
  if (spec == "volume") return std::optional<AnatomicalView>{};
  if (spec == "auto") {
    if (source.starts_with("phantom:")) return std::optional<AnatomicalView>{};
    return std::optional<AnatomicalView>{AnatomicalView::kAnterior};
  }
  if (auto v = parseName(kAnatomicalViewNames, spec)) return std::optional<AnatomicalView>{*v};
  return badUsage(option + " must be " + viewNameList() + ", not \"" + spec + "\"");
}

glm::dmat3 viewRotation(const Volume& volume, const std::optional<AnatomicalView>& view) {
  return view ? viewFromWorld(volume, *view) : glm::dmat3(1.0);
}

}  // namespace dc::study::cli
