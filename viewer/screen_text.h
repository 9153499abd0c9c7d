// Text in the study window, drawn into images with the base library's 5×7 font: the screens
// between trials (instructions, preparation progress, block breaks, confirmations, a text box)
// and the labels beside a trial's stimulus ("trial k of N").
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "volume/image.h"

namespace dc::viewer {

// Width in pixels of one line of `text` at `scale` (6 × scale per character).
[[nodiscard]] int textWidthPx(std::string_view text, int scale);
// Draws one line with its top-left at (x, y) into an RGB or RGBA image; clipped at the edges.
void drawText(volume::Image& image, int x, int y, std::string_view text, int scale,
              const glm::vec3& colour);
// Breaks `text` at spaces into lines of at most `maxChars` characters (longer words are cut).
[[nodiscard]] std::vector<std::string> wrapText(std::string_view text, int maxChars);

struct ScreenText {
  std::string heading;
  std::vector<std::string> lines;    // paragraphs, wrapped to the screen
  std::optional<double> progress;    // 0..1: a progress bar under the text
  std::optional<std::string> entry;  // a text box holding what was typed so far
  // A picture (grey, RGB or RGBA) between the heading and the paragraphs, scaled by a whole
  // factor (up to fit, or down) into at most 60 % of the height and 80 % of the width.
  const volume::Image* picture = nullptr;
  std::string shotName;  // the screenshot's name (TrialView::setScreenshotDir); else the heading's
};

// The whole scale factor composeScreen draws a w × h picture with into at most maxW × maxH:
// an integer ≥ 1 when it fits enlarged, else 1/k for the smallest k that fits (as a negative −k).
[[nodiscard]] int pictureScale(int w, int h, int maxW, int maxH);

// The screen as an RGBA image of width × height: text centred, large enough to read at a
// viewing distance (the font scale follows the height), white on dark grey.
[[nodiscard]] volume::Image composeScreen(const ScreenText& s, int width, int height);
// A one-line label on a dark box (drawn beside the stimulus, not over it).
[[nodiscard]] volume::Image textLabel(std::string_view text, int scale);

}  // namespace dc::viewer
