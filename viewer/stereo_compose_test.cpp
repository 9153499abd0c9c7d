#include "viewer/stereo_compose.h"

#include <cmath>

#include <gtest/gtest.h>

namespace dc::viewer {
using namespace dc::volume;
namespace {

// An eye image whose every pixel encodes (eye, x, y) so layouts can be read back.
Image tagged(int w, int h, float eye) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      im.at(x, y, 0) = eye;
      im.at(x, y, 1) = static_cast<float>(x) / w;
      im.at(x, y, 2) = static_cast<float>(y) / h;
    }
  }
  return im;
}

Image solid(int w, int h, glm::vec3 c) {
  Image im(w, h, 3);
  for (int i = 0; i < w * h; ++i) {
    im.pixels[3 * i] = c.r;
    im.pixels[3 * i + 1] = c.g;
    im.pixels[3 * i + 2] = c.b;
  }
  return im;
}

// Full side-by-side and top-bottom put each eye's pixel (x, y) where the layout says.
TEST(StereoCompose, FullLayouts) {
  const Image l = tagged(8, 6, 0.25f), r = tagged(8, 6, 0.75f);
  auto sbs = composeStereo(l, r, OutputMode::kSideBySideFull);
  ASSERT_TRUE(sbs);
  EXPECT_EQ(sbs->width, 16);
  EXPECT_EQ(sbs->at(3, 2, 0), 0.25f);
  EXPECT_EQ(sbs->at(8 + 3, 2, 0), 0.75f);
  EXPECT_EQ(sbs->at(8 + 3, 2, 1), l.at(3, 2, 1));
  auto tb = composeStereo(l, r, OutputMode::kTopBottom);
  ASSERT_TRUE(tb);
  EXPECT_EQ(tb->height, 12);
  EXPECT_EQ(tb->at(5, 1, 0), 0.25f);
  EXPECT_EQ(tb->at(5, 6 + 1, 0), 0.75f);
  EXPECT_EQ(tb->at(5, 6 + 1, 2), r.at(5, 1, 2));
}

// Half side-by-side low-pass filters before decimating: a one-pixel stripe pattern (the
// Nyquist frequency) becomes flat grey instead of aliasing to all-black or all-white.
TEST(StereoCompose, HalfSideBySideFiltersBeforeDecimation) {
  Image stripes(16, 4, 1);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 16; ++x) stripes.at(x, y, 0) = x % 2 ? 1.0f : 0.0f;
  }
  auto half = composeStereo(stripes, stripes, OutputMode::kSideBySideHalf);
  ASSERT_TRUE(half);
  EXPECT_EQ(half->width, 16);
  for (int x = 1; x < 15; ++x) {
    if (x == 7 || x == 8) continue;  // the clamped edges of each half
    EXPECT_NEAR(half->at(x, 2, 0), 0.5f, 1e-6) << x;
  }
  // A smooth ramp survives: composed pixel k is the eye's value at 2k + 0.5.
  const Image l = tagged(16, 4, 0.0f);
  auto ramp = composeStereo(l, l, OutputMode::kSideBySideHalf);
  EXPECT_NEAR(ramp->at(3, 1, 1), (2 * 3 + 0.5f) / 16, 1e-6);
}

// Interlaced and checkerboard take alternate rows, columns or cells from each eye.
TEST(StereoCompose, InterleavedLayouts) {
  const Image l = tagged(6, 6, 0.25f), r = tagged(6, 6, 0.75f);
  auto rows = composeStereo(l, r, OutputMode::kRowInterlaced);
  auto cols = composeStereo(l, r, OutputMode::kColumnInterlaced);
  auto check = composeStereo(l, r, OutputMode::kCheckerboard);
  ASSERT_TRUE(rows && cols && check);
  for (int y = 0; y < 6; ++y) {
    for (int x = 0; x < 6; ++x) {
      EXPECT_EQ(rows->at(x, y, 0), y % 2 ? 0.75f : 0.25f);
      EXPECT_EQ(cols->at(x, y, 0), x % 2 ? 0.75f : 0.25f);
      EXPECT_EQ(check->at(x, y, 0), (x + y) % 2 ? 0.75f : 0.25f);
      EXPECT_EQ(check->at(x, y, 1), l.at(x, y, 1));
    }
  }
}

// Anaglyphs: red carries the left eye, green/blue the right (green-magenta the reverse), and
// Dubois maps white in both eyes to (about) white.
TEST(StereoCompose, AnaglyphChannels) {
  const Image l = solid(4, 4, {1, 0, 0}), r = solid(4, 4, {0, 0, 1});
  auto grey = composeStereo(l, r, OutputMode::kAnaglyphGrey);
  ASSERT_TRUE(grey);
  EXPECT_NEAR(grey->at(1, 1, 0), 0.299f, 1e-6);
  EXPECT_NEAR(grey->at(1, 1, 1), 0.114f, 1e-6);
  EXPECT_NEAR(grey->at(1, 1, 2), 0.114f, 1e-6);
  auto half = composeStereo(l, r, OutputMode::kAnaglyphHalfColour);
  EXPECT_NEAR(half->at(1, 1, 0), 0.299f, 1e-6);
  EXPECT_NEAR(half->at(1, 1, 1), 0.0f, 1e-6);
  EXPECT_NEAR(half->at(1, 1, 2), 1.0f, 1e-6);
  auto gm = composeStereo(l, r, OutputMode::kAnaglyphGreenMagenta);
  EXPECT_NEAR(gm->at(1, 1, 1), 0.299f, 1e-6);
  EXPECT_NEAR(gm->at(1, 1, 0), 0.114f, 1e-6);
  const Image white = solid(4, 4, {1, 1, 1});
  auto dubois = composeStereo(white, white, OutputMode::kAnaglyphDubois);
  ASSERT_TRUE(dubois);
  EXPECT_NEAR(dubois->at(0, 0, 0), 1.0f, 0.06f);
  EXPECT_NEAR(dubois->at(0, 0, 1), 1.0f, 0.06f);
  EXPECT_NEAR(dubois->at(0, 0, 2), 1.0f, 0.06f);
  auto duboisLeft = composeStereo(l, solid(4, 4, {0, 0, 0}), OutputMode::kAnaglyphDubois);
  EXPECT_NEAR(duboisLeft->at(0, 0, 0), 0.437f, 1e-6);
  EXPECT_EQ(duboisLeft->at(0, 0, 1), 0.0f);  // negative coefficients clamp
}

// Mono modes need one eye only; mismatched eyes and quad-buffer give clear errors.
TEST(StereoCompose, MonoAndErrors) {
  const Image l = tagged(4, 4, 0.25f);
  auto mono = composeStereo(l, Image{}, OutputMode::kMonoLeft);
  ASSERT_TRUE(mono);
  EXPECT_EQ(mono->pixels, l.pixels);
  EXPECT_FALSE(composeStereo(l, Image{}, OutputMode::kMonoRight));
  EXPECT_FALSE(composeStereo(l, tagged(5, 4, 0), OutputMode::kSideBySideFull));
  auto quad = composeStereo(l, l, OutputMode::kQuadBuffer);
  ASSERT_FALSE(quad);
  EXPECT_NE(quad.error().message.find("side-by-side"), std::string::npos);
}

// Mouse positions map back through every layout to the eye and pixel under them.
TEST(StereoCompose, MouseRemapping) {
  const int w = 100, h = 80;
  auto p = eyePixelFromComposed(OutputMode::kSideBySideFull, w, h, {130.5, 20.25});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->eye, Eye::kRight);
  EXPECT_DOUBLE_EQ(p->pixel.x, 30.5);
  EXPECT_DOUBLE_EQ(p->pixel.y, 20.25);
  p = eyePixelFromComposed(OutputMode::kSideBySideHalf, w, h, {60.0, 10.0});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->eye, Eye::kRight);
  EXPECT_DOUBLE_EQ(p->pixel.x, 20.0);
  p = eyePixelFromComposed(OutputMode::kSideBySideHalf, w, h, {12.25, 10.0});
  EXPECT_EQ(p->eye, Eye::kLeft);
  EXPECT_DOUBLE_EQ(p->pixel.x, 24.5);
  p = eyePixelFromComposed(OutputMode::kTopBottom, w, h, {10, 95});
  EXPECT_EQ(p->eye, Eye::kRight);
  EXPECT_DOUBLE_EQ(p->pixel.y, 15);
  p = eyePixelFromComposed(OutputMode::kRowInterlaced, w, h, {10.5, 3.5});
  EXPECT_TRUE(p->bothEyes);
  EXPECT_EQ(p->eye, Eye::kRight);
  EXPECT_DOUBLE_EQ(p->pixel.x, 10.5);
  p = eyePixelFromComposed(OutputMode::kAnaglyphDubois, w, h, {99.9, 79.9});
  EXPECT_TRUE(p->bothEyes);
  EXPECT_FALSE(eyePixelFromComposed(OutputMode::kAnaglyphDubois, w, h, {100, 5}));
  EXPECT_FALSE(eyePixelFromComposed(OutputMode::kSideBySideFull, w, h, {-0.1, 5}));
  // Round trip: a composed side-by-side pixel centre holds the eye pixel it maps to.
  const Image l = tagged(w, h, 0.25f), r = tagged(w, h, 0.75f);
  auto sbs = composeStereo(l, r, OutputMode::kSideBySideFull);
  auto hit = eyePixelFromComposed(OutputMode::kSideBySideFull, w, h, {170.5, 40.5});
  const Image& eye = hit->eye == Eye::kLeft ? l : r;
  EXPECT_EQ(sbs->at(170, 40, 1), eye.at(static_cast<int>(hit->pixel.x), 40, 1));
}

// The on-axis pan shifts whole pixels and fills the uncovered edge with zeros.
TEST(StereoCompose, ShiftImage) {
  const Image l = tagged(10, 2, 0.5f);
  const Image s = shiftImage(l, 3);
  EXPECT_EQ(s.at(0, 0, 0), 0.0f);
  EXPECT_EQ(s.at(3, 1, 1), l.at(0, 1, 1));
  const Image back = shiftImage(l, -4);
  EXPECT_EQ(back.at(0, 0, 1), l.at(4, 0, 1));
  EXPECT_EQ(back.at(9, 0, 0), 0.0f);
  EXPECT_EQ(shiftImage(l, 20).at(5, 0, 0), 0.0f);
}

}  // namespace
}  // namespace dc::viewer
