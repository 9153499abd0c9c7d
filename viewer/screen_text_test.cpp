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

TEST(ScreenText, PictureIsScaledByAWholeFactorAndCentred) {
  // A picture is enlarged by the largest whole factor that fits 80 % × 60 % of the screen (or
  // shrunk by the smallest that does), drawn centred across, each pixel its source's colour.
  EXPECT_EQ(pictureScale(100, 50, 800, 600), 8);
  EXPECT_EQ(pictureScale(100, 100, 800, 360), 3);
  EXPECT_EQ(pictureScale(1000, 100, 800, 600), -2);
  EXPECT_EQ(pictureScale(2401, 10, 800, 600), -3);
  EXPECT_EQ(pictureScale(2403, 10, 800, 600), -4);
  volume::Image pic(10, 10, 3, 0.0f);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) pic.at(x, y, 0) = x < 5 ? 1.0f : 0.5f;
  ScreenText t;
  t.heading = "Find it";
  t.lines = {"Press Enter."};
  t.picture = &pic;
  const volume::Image out = composeScreen(t, 1000, 500);  // picture ×30: 300 px
  int x0 = out.width, x1 = -1, bright = 0;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      if (out.at(x, y, 0) < 0.99f || out.at(x, y, 1) > 0.01f) continue;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      ++bright;
    }
  EXPECT_EQ(bright, 150 * 300);  // the left half: 150 × 300 pixels of pure red
  EXPECT_EQ(x0, (1000 - 300) / 2);
  EXPECT_EQ(x1, x0 + 149);
}

}  // namespace
}  // namespace dc::viewer
