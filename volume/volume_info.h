// A JSON summary of a volume: what `depthcue info` prints.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include "volume/volume.h"

namespace dc::volume {

// dims, spacing, scalar type, scaling, value range, world bounds, histogram summary.
[[nodiscard]] nlohmann::json volumeInfo(const Volume& volume);

}  // namespace dc::volume
