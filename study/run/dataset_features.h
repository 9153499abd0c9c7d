// Fills in feature points that a protocol takes from a built-in phantom (its bead centres).
#pragma once

#include "study/data/protocol.h"

namespace dc::study {

// For each data set with "features": "phantom", builds the phantom and copies its beads
// (ids bead1, bead2, ..., their radii, and the instruction the protocol's target cue calls
// for: "the red bead" when highlighted). Other data sets are left as declared.
[[nodiscard]] Result<void> resolvePhantomFeatures(Protocol& protocol);

// The feature of a data set with this id, or null.
[[nodiscard]] const FeaturePoint* findFeature(const DatasetSpec& dataset, std::string_view id);

}  // namespace dc::study
