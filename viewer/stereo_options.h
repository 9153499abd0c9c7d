// The stereo settings as the command line spells them (`depthcue view`, `depthcue render
// --stereo`, `depthcue bench stereo`), turned into scene parameters with one clear error
// per bad value.
#pragma once

#include <string>

#include "viewer/volume_scene.h"

namespace dc::viewer {

struct StereoOptions {
  std::string mode;  // empty: the display profile's default
  std::string cue = "stereo";
  std::string display = "desktop";
  std::string camera = "off-axis";
  std::string strategy = "exact";
  std::string motion = "rocking";
  double eyeSeparationMm = -1;  // < 0: from the parallax budget
  double budgetDeg = kDefaultParallaxBudgetDeg;
  int size = 512;  // pixels per eye side; 0: from the display and mode
  double azimuthDeg = 0, elevationDeg = 0;
  double amplitudeDeg = 10, periodS = 2;
  int frames = 60;
  volume::TechniqueParams technique;  // plain or region (seed 000), checked by the scene
  bool regionFollowsCursor = false;   // the viewer: the region's centre is the 3D cursor
  int regionPartialStorage = 0;       // its two-stage n; 0: chosen within the budget
};

[[nodiscard]] Result<VolumeSceneParams> sceneParamsFromOptions(const StereoOptions& o);
// A preset name (TransferFunction::presetNames, in the preset's own units) or a JSON file.
[[nodiscard]] Result<volume::TransferFunction> resolveTransferFunction(
    const std::string& nameOrPath);
// For `volume`: presets fitted to its data units, "auto" from its histogram (volume/tf_fit.h).
[[nodiscard]] Result<volume::TransferFunction> resolveTransferFunction(
    const std::string& nameOrPath, const volume::Volume& volume,
    volume::CompositeMode mode = volume::CompositeMode::kDvr);
[[nodiscard]] std::string cameraModelList();  // "off-axis, on-axis, toe-in"

// The composed stereo image of a volume for the scene parameters, headless (no GL needed),
// and the rig's one-line summary (eye separation and parallax report) for the log.
struct StereoImage {
  volume::Image image;
  std::string summary;
};
[[nodiscard]] Result<StereoImage> renderStereoImage(const volume::Volume& volume,
                                                    volume::TransferFunction tf,
                                                    const VolumeSceneParams& p);

}  // namespace dc::viewer
