#include "study/run/dataset_features.h"

#include "volume/phantom.h"
#include "volume/volume_io.h"

namespace dc::study {
using namespace dc::volume;

Result<void> resolvePhantomFeatures(Protocol& protocol) {
  for (DatasetSpec& d : protocol.datasets) {
    if (!d.phantomFeatures || !d.features.empty()) continue;
    // openPhantom parses and checks the size; the beads come from the same dims.
    auto vol = openPhantom(d.source);
    if (!vol) return badInput(protocol.file, "data set \"" + d.id + "\": not a phantom source");
    if (!*vol) return std::unexpected(vol->error());
    auto ph = makeHeadPhantom((*vol)->dims());
    if (!ph) return std::unexpected(ph.error());
    for (std::size_t i = 0; i < ph->featuresUnit.size(); ++i) {
      const glm::dvec3& u = ph->featuresUnit[i];
      FeaturePoint f;
      f.id = "bead" + std::to_string(i + 1);
      f.unit = {u.x, u.y, u.z};
      f.name = "bead " + std::to_string(i + 1);
      // With the highlight cue the target is the one red bead, with the reference cue the
      // ringed one; as text only its number.
      switch (protocol.trials.targetCue) {
        case TargetCue::kHighlight:
          f.instruction = "the red bead";
          break;
        case TargetCue::kReference:
          f.instruction = "the ringed bead";
          break;
        case TargetCue::kText:
          f.instruction = f.name;
          break;
      }
      f.radiusUnit = ph->featureRadiiUnit[i];
      d.features.push_back(std::move(f));
    }
  }
  return {};
}

const FeaturePoint* findFeature(const DatasetSpec& dataset, std::string_view id) {
  for (const FeaturePoint& f : dataset.features) {
    if (f.id == id) return &f;
  }
  return nullptr;
}

}  // namespace dc::study
