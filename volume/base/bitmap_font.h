// A 5×7 bitmap font for printable ASCII (column-major, bit 0 the top row), for labels in
// rasterised plots and on-screen text.
#pragma once

#include <array>
#include <cstdint>

namespace dc {

// The five column bytes of a character; unknown characters draw as a hollow box.
[[nodiscard]] std::array<std::uint8_t, 5> glyph(char c);

}  // namespace dc
