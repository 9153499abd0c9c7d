// Fills in feature points that a protocol takes from a built-in phantom (its bead centres).
#pragma once

#include "study/data/protocol.h"

namespace dc::study {

// For each data set with "features": "phantom", builds the phantom and copies its beads
// (ids bead1, bead2, ...). Other data sets are left as declared.
[[nodiscard]] Result<void> resolvePhantomFeatures(Protocol& protocol);

}  // namespace dc::study
