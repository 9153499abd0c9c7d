#include "viewer/screen_text.h"

#include <gtest/gtest.h>

namespace dc::viewer {
using namespace dc::volume;
namespace {

int litPixels(const Image& im, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += im.at(x, y, 0) > 0.5f ? 1 : 0;
  return n;
}

// Text lands where drawText is told and nowhere else; an edge clips instead of writing out.
TEST(ScreenText, DrawTextStaysInItsBox) {
  Image im(100, 30, 4, 0.0f);
  drawText(im, 10, 5, "Hi", 2, glm::vec3(1.0f));
  EXPECT_GT(litPixels(im, 10, 5, 10 + textWidthPx("Hi", 2), 5 + 14), 20);
  EXPECT_EQ(litPixels(im, 0, 0, 100, 30), litPixels(im, 10, 5, 34, 19));
  drawText(im, 95, 25, "XYZ", 3, glm::vec3(1.0f));  // mostly outside: clipped, no fault
  EXPECT_GT(litPixels(im, 95, 25, 100, 30), 0);
}

// Lines never exceed the width asked for, words stay whole where they fit, nothing is lost.
TEST(ScreenText, WrapKeepsEveryWord) {
  const auto lines = wrapText("Block 2 of 3: stereo + motion. Press Enter when ready", 16);
  std::string joined;
  for (const auto& l : lines) {
    EXPECT_LE(l.size(), 16u) << l;
    joined += (joined.empty() ? "" : " ") + l;
  }
  EXPECT_EQ(joined, "Block 2 of 3: stereo + motion. Press Enter when ready");
  EXPECT_EQ(wrapText("abcdefghij", 4).size(), 3u);
  EXPECT_EQ(wrapText("", 10).size(), 1u);
}

// The progress bar's filled part grows with the fraction shown.
TEST(ScreenText, ProgressBarFillsByFraction) {
  auto filled = [](double f) {
    ScreenText s;
    s.heading = "Preparing";
    s.progress = f;
    const Image im = composeScreen(s, 400, 300);
    int n = 0;  // the accent colour (blue high, red low) marks the filled part
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) n += im.at(x, y, 2) > 0.9f && im.at(x, y, 0) < 0.5f;
    return n;
  };
  const int quarter = filled(0.25), full = filled(1.0);
  EXPECT_GT(quarter, 0);
  EXPECT_NEAR(static_cast<double>(full - filled(0.0)) / (quarter - filled(0.0)), 4.0, 0.2);
}

}  // namespace
}  // namespace dc::viewer
