#include "study/run/render_view.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <glm/gtc/constants.hpp>

#include "study/run/volume_source.h"
#include "volume/data_units.h"
#include "volume/patient_frame.h"
#include "volume/tf_fit.h"

namespace dc::study::cli {
using namespace dc::volume;

Result<TransferFunction> chooseTransferFunction(const std::string& spec, const std::string& source,
                                                const Volume& volume, CompositeMode mode) {
  if (spec != "auto" && (spec.ends_with(".json") || std::filesystem::exists(spec)))
    return TransferFunction::load(spec);
  // The phantom's own preset keeps its stimuli as they were (the goldens).
  if (spec == "auto" && source.starts_with("phantom:") && mode == CompositeMode::kDvr)
    return TransferFunction::preset("phantom-beads");
  if (spec != "auto") {
    if (auto known = TransferFunction::preset(spec); !known) return known;
  }
  const DataUnits units = detectDataUnits(volume);
  if (spec == "auto") return autoTransferFunction(units, mode);
  return fittedPreset(spec, units);
}

double fitDistance(const Volume& volume, double fovDeg, int width, int height) {
  const auto box = volume.worldBounds();
  const double radius = 0.5 * glm::length(box[1] - box[0]);
  const double halfY = glm::radians(fovDeg) * 0.5;
  const double halfX = std::atan(std::tan(halfY) * width / height);
  return radius / std::sin(std::min(halfX, halfY));
}

glm::dvec2 viewAngles(const RenderOptions& o, bool anatomicalView) {
  return {anatomicalView && !o.azimuthGiven ? 0.0 : o.azimuth,
          anatomicalView && !o.elevationGiven ? 0.0 : o.elevation};
}

Result<RenderView> buildRenderView(const RenderOptions& o, const Volume& volume) {
  if (o.width < 1 || o.height < 1 || o.width > 16384 || o.height > 16384)
    return badUsage("--width and --height must lie in 1..16384");
  if (!(o.fov > 0.0 && o.fov < 180.0)) return badUsage("--fov must lie in (0, 180) degrees");
  if (!(o.step > 0.0) || !std::isfinite(o.step)) return badUsage("--step must be positive");
  if (auto ok = requireFiniteVoxel(volume, o.source); !ok) return std::unexpected(ok.error());
  auto view = resolveView(o.view, o.source);
  if (!view) return std::unexpected(view.error());
  RenderView v;
  auto mode = parseCompositeMode(o.mode);
  if (!mode) {
    return badUsage("--mode must be " + nameList(kCompositeModeNames, ", ", " or ") + ", not \"" +
                    o.mode + "\"");
  }
  auto tf = chooseTransferFunction(o.tf, o.source, volume, *mode);
  if (!tf) return std::unexpected(tf.error());
  v.tf = std::move(*tf);
  auto cls = parseClassification(o.classification);
  if (!cls)
    return badUsage("--classification must be " + nameList(kClassificationNames, ", ", " or "));
  auto cue = parseDepthCue(o.depthCue);
  if (!cue) return badUsage("--depth-cue must be " + nameList(kDepthCueNames, ", ", " or "));
  v.settings.mode = *mode;
  v.settings.classification = *cls;
  v.settings.shading = o.shading;
  v.settings.sampleStep = o.step;
  v.settings.depthCue.cue = *cue;
  v.settings.depthCue.strength =
      o.cueStrength >= 0.0 ? std::min(o.cueStrength, 1.0) : (*cue == DepthCue::kAtmos ? 0.7 : 1.0);
  v.settings.threads = o.threads;
  const auto box = volume.worldBounds();
  const glm::dvec3 target = 0.5 * (box[0] + box[1]);
  const double dist = o.distance > 0.0 ? o.distance : fitDistance(volume, o.fov, o.width, o.height);
  const glm::dvec2 angles = viewAngles(o, view->has_value());
  v.camera = orbitCameraInView(viewRotation(volume, *view), target, dist, angles.x, angles.y, o.fov,
                               o.width, o.height);
  return v;
}

}  // namespace dc::study::cli
