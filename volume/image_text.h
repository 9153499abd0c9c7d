// Text drawn into an image with a TrueType font through FreeType (libfreetype-dev): antialiased
// glyphs with descenders, for the study's PNG plots (the SVG stays the vector version). The
// font is DejaVu Sans from Debian's fonts-dejavu-core.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::volume {

enum class TextAlign { kLeft, kCenter, kRight };

// The plot font's file, or "" when it is not installed.
[[nodiscard]] std::string plotFontPath();

// Draws `text` with its baseline at row `baselineY`, starting at, centred on or ending at
// column x, blended over the pixels by the glyphs' coverage; fontPx is the em size in pixels
// (as SVG's font-size). Errors: a font that cannot be read (naming the file), an image that is
// not 3- or 4-channel, a size outside [1, 1000].
[[nodiscard]] Result<void> drawText(Image& image, int x, int baselineY, std::string_view text,
                                    int fontPx, std::array<float, 3> rgb, TextAlign align,
                                    const std::string& fontPath);

}  // namespace dc::volume
