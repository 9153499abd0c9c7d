#include "volume/png_writer.h"

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>

#include "volume/dynamic_library.h"
#include "volume/image.h"
#include "volume/image_module_abi.h"

namespace dc::volume {
namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

// Values that probe every conversion edge: out of range, NaN, exact and half steps.
Image edgeImage(int width, int height, int channels, float levels) {
  Image img(width, height, channels);
  const float specials[] = {0.0f,
                            1.0f,
                            -0.25f,
                            1.75f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            0.5f / levels,
                            1.5f / levels,
                            2.5f / levels,
                            (levels - 0.5f) / levels,
                            1e-30f};
  std::size_t n = 0;
  for (float& v : img.pixels) {
    v = n < std::size(specials) ? specials[n] : static_cast<float>((n * 7919) % 1009) / 1008.0f;
    ++n;
  }
  return img;
}

// Writes a PNG through OpenImageIO in the image module, as every PNG was written before.
void writeThroughModule(const std::string& path, const Image& img, int bits) {
  const auto library = loadLibrary(moduleCandidates(kDcImageModuleFile), "image module");
  ASSERT_TRUE(library) << library.error().str();
  const auto symbol = librarySymbol(*library, kDcImageWriteSymbol, "image module");
  ASSERT_TRUE(symbol) << symbol.error().str();
  std::array<char, 256> error{};
  const int status = reinterpret_cast<DcImageWrite>(*symbol)(path.c_str(), img.pixels.data(),
                                                             img.width, img.height, img.channels,
                                                             bits, error.data(), error.size());
  ASSERT_EQ(status, 0) << error.data();
}

// Our PNG decodes (through OpenImageIO) to exactly the values OpenImageIO's own PNG writer
// gives, for 1 to 4 channels at 8 and 16 bits, including NaN, infinities, out-of-range values
// and values half-way between two levels.
TEST(PngWriter, MatchesOpenImageIoBitForBitInEveryLayout) {
  for (const int bits : {8, 16}) {
    for (int channels = 1; channels <= 4; ++channels) {
      const float levels = bits == 16 ? 65535.0f : 255.0f;
      for (const auto& [w, h] : {std::pair{37, 23}, std::pair{1, 9}, std::pair{64, 1}}) {
        const Image img = edgeImage(w, h, channels, levels);
        const std::string ours = tempPath("ours.png"), theirs = tempPath("theirs.png");
        ASSERT_TRUE(writePng(ours, img, bits));
        writeThroughModule(theirs, img, bits);
        const auto a = readImage(ours);
        const auto b = readImage(theirs);
        ASSERT_TRUE(a) << a.error().str();
        ASSERT_TRUE(b) << b.error().str();
        ASSERT_EQ(a->width, w);
        ASSERT_EQ(a->height, h);
        ASSERT_EQ(a->channels, channels);
        ASSERT_EQ(a->pixels, b->pixels)
            << bits << "-bit, " << channels << " channels, " << w << "x" << h;
      }
    }
  }
}

// Values come back quantised to the nearest level (halves up) and clamped; NaN and negatives are 0.
TEST(PngWriter, QuantisesToTheNearestLevel) {
  Image img(4, 1, 1);
  img.pixels = {0.2f, 2.0f, -1.0f, std::numeric_limits<float>::quiet_NaN()};
  const std::string path = tempPath("levels.png");
  ASSERT_TRUE(writeImage(path, img, PixelDepth::kU16));
  const auto back = readImage(path);
  ASSERT_TRUE(back) << back.error().str();
  EXPECT_FLOAT_EQ(back->pixels[0], std::floor(0.2f * 65535.0f + 0.5f) / 65535.0f);
  EXPECT_EQ(back->pixels[1], 1.0f);
  EXPECT_EQ(back->pixels[2], 0.0f);
  EXPECT_EQ(back->pixels[3], 0.0f);
}

// Layouts PNG cannot hold and unwritable places are one clear error, not a crash.
TEST(PngWriter, RefusesWhatPngCannotHold) {
  const Image five(2, 2, 5);
  const auto r = writePng(tempPath("five.png"), five, 8);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("1 to 4 channels"), std::string::npos);
  const auto missing = writePng("/nonexistent-folder/x.png", Image(2, 2, 1), 8);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kIo);
  EXPECT_NE(missing.error().str().find("/nonexistent-folder/x.png"), std::string::npos);
}

}  // namespace
}  // namespace dc::volume
