#include "xray/scanner_geometry.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dc::xray {
namespace {

Result<ScannerGeometry> parse(const char* text) {
  return geometryFromJson(nlohmann::json::parse(text), "g.json");
}

TEST(ScannerGeometry, StatscanDefaultsAreConsistent) {
  // The defaults: 60 µm square pixels, resolution matching the detector, rotation 0–90°.
  const ScannerGeometry g = ScannerGeometry::statscan();
  EXPECT_TRUE(g.validate("defaults"));
  EXPECT_DOUBLE_EQ(g.pixelPitchXMm, 0.06);
  EXPECT_NEAR(g.widthPx * g.pixelPitchXMm, g.detectorWidthMm, g.pixelPitchXMm);
  EXPECT_NEAR(g.heightPx * g.pixelPitchYMm, g.scanLengthMm, g.pixelPitchYMm);
  EXPECT_EQ(g.gantryMaxDeg, 90.0);
  auto empty = parse("{}");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->widthPx, g.widthPx);
}

TEST(ScannerGeometry, PitchGivesResolutionAndResolutionGivesPitch) {
  // Two of length, pitch and resolution decide the third, as the seed says.
  auto a = parse(R"({"detector_width_mm": 100, "scan_length_mm": 50, "pixel_pitch_mm": 0.5})");
  ASSERT_TRUE(a) << a.error().str();
  EXPECT_EQ(a->widthPx, 200);
  EXPECT_EQ(a->heightPx, 100);
  auto b = parse(R"({"detector_width_mm": 100, "scan_length_mm": 50,
                     "image_width_px": 400, "image_height_px": 250})");
  ASSERT_TRUE(b);
  EXPECT_DOUBLE_EQ(b->pixelPitchXMm, 0.25);
  EXPECT_DOUBLE_EQ(b->pixelPitchYMm, 0.2);
  auto c = parse(R"({"detector_width_mm": 100, "pixel_pitch_mm": 0.5, "image_width_px": 300})");
  ASSERT_FALSE(c);
  EXPECT_NE(c.error().message.find("does not match"), std::string::npos);
}

TEST(ScannerGeometry, PixelUnitsUseTheAcrossFanPitchForXAndZ) {
  // x and z share the across-fan pitch (the rotation mixes them); y uses the scan step.
  auto g = parse(R"({"pixel_pitch_x_mm": 0.1, "pixel_pitch_y_mm": 0.2,
                     "detector_width_mm": 10, "scan_length_mm": 10})");
  ASSERT_TRUE(g);
  glm::dvec3 px = g->pixelFromMm({1, 1, 1});
  EXPECT_DOUBLE_EQ(px.x, 10);
  EXPECT_DOUBLE_EQ(px.y, 5);
  EXPECT_DOUBLE_EQ(px.z, 10);
  EXPECT_DOUBLE_EQ(g->mmFromPixel(px).y, 1);
  EXPECT_DOUBLE_EQ(g->sourceToDetectorPx(), 13000);
}

TEST(ScannerGeometry, MalformedInputIsRefusedWithTheFileName) {
  // Unknown keys, wrong types, negative or inconsistent values: bad input naming the file.
  for (const char* text : {
           R"({"source_to_detector": 1000})",
           R"({"source_to_detector_mm": "far"})",
           R"({"source_to_detector_mm": -5})",
           R"({"detector_width_mm": 0})",
           R"({"pixel_pitch_mm": -0.06})",
           R"({"image_width_px": 10.5})",
           R"({"image_width_px": 1e12})",
           R"({"centre_of_rotation_mm": [0]})",
           R"({"centre_of_rotation_mm": [0, 2000]})",
           R"({"centre_of_rotation_mm": [0, -1]})",
           R"({"gantry_range_deg": [90, 0]})",
           R"({"pixel_pitch_mm": 0.1, "pixel_pitch_x_mm": 0.1})",
           R"([1, 2])",
       }) {
    auto g = parse(text);
    ASSERT_FALSE(g) << text;
    EXPECT_EQ(g.error().code, ErrorCode::kBadInput) << text;
    EXPECT_EQ(g.error().file, "g.json") << text;
  }
}

TEST(ScannerGeometry, FieldsOutsideTheirStatedRangesAreRefusedNamingTheField) {
  // Absurd but finite numbers (1e300 mm, 1e-300 mm pixels, a centre 1e300 mm off the ray) are
  // bad input naming the file and the field; the ends of each range are accepted.
  const struct {
    const char* text;
    const char* field;
  } cases[] = {
      {R"({"source_to_detector_mm": 1e300})", "\"source_to_detector_mm\" must be in [1, 100000]"},
      {R"({"source_to_detector_mm": 0.5})", "\"source_to_detector_mm\" must be in [1, 100000]"},
      {R"({"detector_width_mm": 1e6})", "\"detector_width_mm\" must be in [1, 100000]"},
      {R"({"scan_length_mm": 1e300})", "\"scan_length_mm\" must be in [1, 100000]"},
      {R"({"pixel_pitch_mm": 1e-300})", "\"pixel_pitch_mm\" must be in [0.001, 100]"},
      {R"({"pixel_pitch_x_mm": 1e3, "pixel_pitch_y_mm": 0.1})", "\"pixel_pitch_x_mm\""},
      {R"({"pixel_pitch_x_mm": 0.1, "pixel_pitch_y_mm": 1e-9})", "\"pixel_pitch_y_mm\""},
      {R"({"image_height_px": 1e12})", "\"image_height_px\" must be in [1, 1048576]"},
      {R"({"centre_of_rotation_mm": [1e300, 800]})", "\"centre_of_rotation_mm\" x_off"},
      {R"({"gantry_range_deg": [0, 1e300]})", "gantry_range_deg"},
  };
  for (const auto& c : cases) {
    auto g = parse(c.text);
    ASSERT_FALSE(g) << c.text;
    EXPECT_EQ(g.error().exitStatus(), 2) << c.text;
    EXPECT_EQ(g.error().file, "g.json") << c.text;
    EXPECT_NE(g.error().message.find(c.field), std::string::npos) << g.error().message;
  }
  auto ends = parse(R"({"source_to_detector_mm": 100000, "detector_width_mm": 1,
                        "scan_length_mm": 100000, "pixel_pitch_x_mm": 0.001,
                        "pixel_pitch_y_mm": 100, "centre_of_rotation_mm": [-100000, 800]})");
  ASSERT_TRUE(ends) << ends.error().str();
  EXPECT_EQ(ends->widthPx, 1000);
  EXPECT_EQ(ends->heightPx, 1000);
}

TEST(ScannerGeometry, NumberPastTheDoubleRangeNamesTheFile) {
  // 1e400 cannot be read as a double: bad input naming the file and the overflow.
  const std::string path = testing::TempDir() + "/overflow_geometry.json";
  std::ofstream(path) << R"({"source_to_detector_mm": 1e400})";
  auto g = loadGeometry(path);
  ASSERT_FALSE(g);
  EXPECT_EQ(g.error().exitStatus(), 2);
  EXPECT_EQ(g.error().file, path);
  EXPECT_NE(g.error().message.find("1e400"), std::string::npos) << g.error().message;
}

TEST(ScannerGeometry, LoadsFilesAndRefusesBrokenOnes) {
  // The shipped Statscan file loads; broken JSON and missing files name the path.
  auto g = loadGeometry(std::string(DEPTHCUE_SOURCE_DIR) + "/protocols/geometry/statscan.json");
  ASSERT_TRUE(g) << g.error().str();
  EXPECT_DOUBLE_EQ(g->pixelPitchXMm, 0.06);
  const std::string bad = testing::TempDir() + "/broken_geometry.json";
  std::ofstream(bad) << "{\"source_to_detector_mm\": 1300,";
  auto b = loadGeometry(bad);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().file, bad);
  EXPECT_FALSE(loadGeometry(testing::TempDir() + "/no_such_geometry.json"));
}

TEST(ScannerGeometry, BinningScalesPitchAndResolutionAndJsonRoundTrips) {
  // Binning keeps the detector's physical size; toJson reads back to the same geometry.
  const ScannerGeometry g = ScannerGeometry::statscan();
  const ScannerGeometry b = g.binned(8);
  EXPECT_DOUBLE_EQ(b.pixelPitchXMm, 0.48);
  EXPECT_EQ(b.widthPx, g.widthPx / 8);
  EXPECT_NEAR(b.sourceToDetectorPx() * 8, g.sourceToDetectorPx(), 1e-9);
  auto back = geometryFromJson(toJson(g), "round trip");
  ASSERT_TRUE(back) << back.error().str();
  EXPECT_EQ(back->widthPx, g.widthPx);
  EXPECT_DOUBLE_EQ(back->centreZOffMm, g.centreZOffMm);
}

}  // namespace
}  // namespace dc::xray
