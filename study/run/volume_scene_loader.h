// A volume and its stereo scene from a source and the stereo options: what `depthcue view`
// shows and what `depthcue bench stereo` takes its scene parameters from.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "study/run/volume_source.h"
#include "viewer/stereo_options.h"
#include "viewer/volume_scene.h"
#include "volume/base/result.h"
#include "volume/volume.h"

namespace dc::study::cli {

struct LoadedScene {
  std::unique_ptr<volume::Volume> volume;
  std::unique_ptr<volume::Volume> second;  // dual's other modality, visibility's functional one
  std::unique_ptr<viewer::VolumeScene> scene;
  volume::TransferFunction tf;  // the scene's (the texture stack is made from it too)
};

// second: the source of a dual or visibility technique's second volume (technique_visibility.h's
// openSecondVolume), opened only when so's technique needs it; secondTf its transfer function
// (auto: a hot ramp).
// tfName empty: "phantom-beads" for phantoms, else "ct-bone". geometry: --spacing and
// --orientation; view: --view (study/run/volume_source.h), so's azimuth and elevation turn from it.
// compositing: the scene's compositing mode (the transfer function is fitted for it).
[[nodiscard]] Result<LoadedScene> loadVolumeScene(
    const std::string& source, const std::string& tfName, const viewer::StereoOptions& so,
    const SourceGeometry& geometry = {}, const std::string& view = "auto",
    volume::CompositeMode compositing = volume::CompositeMode::kDvr, const std::string& second = "",
    const std::string& secondTf = "auto");

}  // namespace dc::study::cli
