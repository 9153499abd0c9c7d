// What `depthcue render` (and its bench) turn the command line into: the volume's transfer
// function, the camera and the render settings. One function builds them so that other
// options (stereo, display profiles) can extend the same path.
#pragma once

#include <string>
#include <vector>

#include "study/run/volume_source.h"
#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::study::cli {

struct RenderOptions {
  std::string source;
  std::string out;
  SourceGeometry sourceGeometry;  // --spacing, --orientation
  std::string view = "auto";      // study/run/volume_source.h resolveView
  // Offsets from an anatomical view (0 unless given); about the volume's axes otherwise.
  double azimuth = 30.0, elevation = 15.0;
  bool azimuthGiven = false, elevationGiven = false;
  double distance = 0.0;  // ≤ 0: the volume's bounding sphere just fills the view
  double fov = 30.0;
  int width = 512, height = 512;
  std::string mode = "dvr";
  std::string tf = "auto";  // preset name or JSON file; auto picks one from the data
  bool shading = false;
  std::string classification = "post";
  double step = 0.5;
  std::string depthCue = "none";
  double cueStrength = -1.0;  // < 0: the cue's default (chromo 1, atmos 0.7)
  int threads = 0;
};

struct RenderView {
  volume::TransferFunction tf;
  volume::Camera camera;
  volume::RenderSettings settings;
};

// The transfer function named by `spec` ("auto", a preset or a JSON file) for `volume` in
// `mode`: presets fitted to the data's units (volume/tf_fit.h); auto: "phantom-beads" for DVR
// of the built-in phantoms, else volume::autoTransferFunction from the data's histogram.
[[nodiscard]] Result<volume::TransferFunction> chooseTransferFunction(
    const std::string& spec, const std::string& source, const volume::Volume& volume,
    volume::CompositeMode mode = volume::CompositeMode::kDvr);
// The distance at which a camera with vertical field of view fovDeg sees the whole bounding
// sphere of the volume.
[[nodiscard]] double fitDistance(const volume::Volume& volume, double fovDeg, int width,
                                 int height);
// The azimuth and elevation the camera turns by (degrees): the given ones; for an anatomical
// view, 0 where not given (the view itself); else the options' defaults.
[[nodiscard]] glm::dvec2 viewAngles(const RenderOptions& o, bool anatomicalView);
[[nodiscard]] Result<RenderView> buildRenderView(const RenderOptions& o,
                                                 const volume::Volume& volume);

}  // namespace dc::study::cli
