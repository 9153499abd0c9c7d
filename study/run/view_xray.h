// `depthcue view --system xray`: the stereo X-ray scene in the viewer's loop, from a volume
// (radiographs synthesised in the LODOX geometry) or from a prepared sequence
// (`depthcue xray prepare` writes sequence.json: frames, gantry angles, markers).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "study/run/volume_source.h"
#include "viewer/xray_scene.h"
#include "volume/base/result.h"
#include "volume/volume.h"
#include "xray/stereo_plan.h"

namespace dc::study {

struct XrayViewRequest {
  std::string source;    // volume, phantom:..., or a sequence.json
  std::string geometry;  // scanner JSON; empty: fitted to the volume, or a sequence index's own
  int widthPx = 512;     // detector columns of the fitted geometry
  cli::SourceGeometry sourceGeometry;  // --spacing, --orientation of a volume source
  viewer::XraySceneParams scene;
  int framesApart = 1;  // stereo-motion from a sequence: pairs of frames i, i + framesApart
  // Set: the right image's angle is planned for this parallax budget (a volume source only).
  std::optional<xray::ParallaxBudget> planBudget;
};

struct XrayView {
  std::unique_ptr<viewer::XrayScene> scene;
  glm::dvec3 cursorStart{0};        // world: the volume's centre, or the centre of rotation
  std::vector<glm::dvec3> markers;  // a sequence's markers, triangulated (world)
  // Set when the request's planBudget planned the right image's angle.
  std::optional<xray::StereoPlan> plan;
  std::vector<std::string> log;  // the planned pair, the triangulated markers (residual, condition)
};

// What a source holds once read: the volume, or the sequence's images, angles and markers.
struct LoadedSequence;
struct XraySourceCache {
  std::shared_ptr<const volume::Volume> volume;
  std::shared_ptr<const LoadedSequence> sequence;
};

// Builds the scene for the request's cue; called again (with another cue) by the C key. The
// source is read once into `cache` and reused by later calls.
[[nodiscard]] Result<XrayView> makeXrayView(const XrayViewRequest& r, XraySourceCache& cache);

}  // namespace dc::study
