// Plot text through OpenImageIO's TrueType rendering: antialiased glyphs with descenders at
// the requested place and alignment; an unreadable font is an error naming its file.
#include "volume/image_text.h"

#include <gtest/gtest.h>

namespace dc::volume {
namespace {

// Rows [first, last] and columns [left, right] that hold ink (a pixel darker than white).
struct Ink {
  int top = 1 << 20, bottom = -1, left = 1 << 20, right = -1;
  int gray = 0;  // pixels neither white nor black: antialiasing
};

Ink inkOf(const Image& img) {
  Ink ink;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const float v = img.at(x, y, 0);
      if (v > 0.98f) continue;
      ink.top = std::min(ink.top, y), ink.bottom = std::max(ink.bottom, y);
      ink.left = std::min(ink.left, x), ink.right = std::max(ink.right, x);
      if (v > 0.1f) ++ink.gray;
    }
  return ink;
}

TEST(ImageText, DescendersFallBelowTheBaselineAndEdgesAreAntialiased) {
  // "gy" reaches below its baseline and "Ab" does not; both have gray edge pixels.
  const std::string font = plotFontPath();
  if (font.empty()) GTEST_SKIP() << "fonts-dejavu-core is not installed";
  Image a(120, 60, 3, 1.0f), g(120, 60, 3, 1.0f);
  ASSERT_TRUE(drawText(a, 10, 40, "Ab", 24, {0, 0, 0}, TextAlign::kLeft, font));
  ASSERT_TRUE(drawText(g, 10, 40, "gy", 24, {0, 0, 0}, TextAlign::kLeft, font));
  const Ink ia = inkOf(a), ig = inkOf(g);
  EXPECT_LE(ia.bottom, 40);
  EXPECT_GE(ig.bottom, 44);  // DejaVu's descender is about 0.24 em
  EXPECT_LT(ia.top, 25);     // cap height about 0.73 em above the baseline
  EXPECT_GT(ia.gray, 10);
  EXPECT_GE(ia.left, 10);
}

TEST(ImageText, AlignmentPlacesTheTextAroundX) {
  // Centred text straddles x; right-aligned text ends at x.
  const std::string font = plotFontPath();
  if (font.empty()) GTEST_SKIP() << "fonts-dejavu-core is not installed";
  Image c(200, 40, 3, 1.0f), r(200, 40, 3, 1.0f);
  ASSERT_TRUE(drawText(c, 100, 30, "median", 16, {0, 0, 0}, TextAlign::kCenter, font));
  ASSERT_TRUE(drawText(r, 100, 30, "median", 16, {0, 0, 0}, TextAlign::kRight, font));
  const Ink ic = inkOf(c), ir = inkOf(r);
  EXPECT_LT(ic.left, 90);
  EXPECT_GT(ic.right, 110);
  EXPECT_LE(ir.right, 101);
  EXPECT_GT(ir.right, 94);
}

TEST(ImageText, UnreadableFontNamesItsFile) {
  // A font file that is not a font is an error naming the file, and the image is unchanged.
  Image img(40, 20, 3, 1.0f);
  const std::string bad = "/proc/self/status";
  auto r = drawText(img, 2, 15, "x", 12, {0, 0, 0}, TextAlign::kLeft, bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().str().find(bad), std::string::npos) << r.error().str();
  EXPECT_EQ(inkOf(img).bottom, -1);
}

}  // namespace
}  // namespace dc::volume
