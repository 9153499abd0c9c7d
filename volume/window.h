// Window mapping of scaled values to 8 bits between two cut-offs (seed 004 §5.2.3).
#pragma once

#include <cstdint>
#include <vector>

#include "volume/volume.h"

namespace dc::volume {

struct Window {
  double lo;  // maps to 0
  double hi;  // maps to 255
  [[nodiscard]] std::uint8_t map(double v) const;
};

// A new u8 volume with the same geometry; built only when a renderer asks for 8-bit data.
[[nodiscard]] Result<Volume> windowTo8Bit(const Volume& volume, const Window& window);

}  // namespace dc::volume
