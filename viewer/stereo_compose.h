// Stereo output modes (seed 004 §4.3): the two eye images laid out, interleaved or colour-
// multiplexed into one image, and the inverse: where a mouse position in that image lands.
#pragma once

#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "viewer/output_mode.h"
#include "viewer/parallax.h"
#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::viewer {

// The composed image's size for eye images of w × h.
[[nodiscard]] glm::ivec2 composedSize(OutputMode mode, int w, int h);

// Composes two eye images of equal size and channel count (1, 3 or 4). Mono modes read only
// their eye (the other may be empty). Quad-buffer is not an image layout and is refused.
[[nodiscard]] Result<volume::Image> composeStereo(const volume::Image& left,
                                                  const volume::Image& right, OutputMode mode);
// The same into a reused image (resized as needed): no allocation per presented frame.
[[nodiscard]] Result<void> composeStereoInto(const volume::Image& left, const volume::Image& right,
                                             OutputMode mode, volume::Image& out);

// Recomposes only the output pixels fed by eye pixels in eyeRect = (x0, y0, x1, y1), into an
// output already composed for these eyes (the cursor's window on a cached frame). The eyes
// need valid pixels only inside eyeRect (side-by-side-half reads 2 columns beyond it).
[[nodiscard]] Result<void> composeStereoRegion(const volume::Image& left,
                                               const volume::Image& right, OutputMode mode,
                                               const glm::ivec4& eyeRect, volume::Image& out);

// The output rectangles (x0, y0, x1, y1) composeStereoRegion writes for that eye rectangle.
[[nodiscard]] std::vector<glm::ivec4> composedRects(OutputMode mode, int w, int h,
                                                    const glm::ivec4& eyeRect);

// Where a position in the composed image (pixels, top-left origin, continuous) lands in the
// eyes. Overlaid modes (anaglyph, interlaced, checkerboard) show both eyes at the same place:
// bothEyes is set and eye names the one whose sample is displayed there. nullopt: outside.
struct EyePixel {
  Eye eye = Eye::kLeft;
  bool bothEyes = false;
  glm::dvec2 pixel{0};
};
[[nodiscard]] std::optional<EyePixel> eyePixelFromComposed(OutputMode mode, int w, int h,
                                                           const glm::dvec2& composed);

// Shifts an image horizontally by dx whole pixels (the on-axis pan), filling with zeros.
[[nodiscard]] volume::Image shiftImage(const volume::Image& image, int dx);
// Luminance (Rec. 601 weights) of pixel (x, y).
[[nodiscard]] float luminance(const volume::Image& image, int x, int y);

}  // namespace dc::viewer
