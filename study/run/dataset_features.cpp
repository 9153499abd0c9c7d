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
      d.features.push_back(FeaturePoint{"bead" + std::to_string(i + 1), {u.x, u.y, u.z}});
    }
  }
  return {};
}

}  // namespace dc::study
