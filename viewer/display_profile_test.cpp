#include "viewer/display_profile.h"

#include <fstream>

#include <gtest/gtest.h>

namespace dc::viewer {
namespace {

// The built-in profiles exist, are physically plausible and pick their documented modes.
TEST(DisplayProfile, BuiltinsHaveTheirModes) {
  for (const auto& name : builtinDisplayProfileNames()) {
    auto p = builtinDisplayProfile(name);
    ASSERT_TRUE(p) << name;
    EXPECT_GT(p->screenWidthMm, 0);
    EXPECT_GT(p->viewingDistanceMm, 0);
  }
  EXPECT_EQ(builtinDisplayProfile("3dtv")->defaultMode, OutputMode::kSideBySideHalf);
  EXPECT_EQ(builtinDisplayProfile("stereoscope")->defaultMode, OutputMode::kSideBySideFull);
  auto bad = resolveDisplayProfile("cinema");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("desktop"), std::string::npos);
}

// A JSON profile round-trips and its pixel pitch turns pixels into millimetres.
TEST(DisplayProfile, JsonRoundTripAndViewport) {
  auto p = displayProfileFromJson(
      R"({"name": "lab", "screen_mm": [400, 300], "resolution_px": [1600, 1200],
          "viewing_distance_mm": 700, "output_mode": "row-interlaced"})",
      "lab.json");
  ASSERT_TRUE(p) << p.error().str();
  EXPECT_EQ(p->defaultMode, OutputMode::kRowInterlaced);
  EXPECT_DOUBLE_EQ(p->interpupillaryMm, 63.0);
  auto again = displayProfileFromJson(toJson(*p));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->widthPx, 1600);
  EXPECT_DOUBLE_EQ(again->viewingDistanceMm, 700);
  const EyeViewport full = eyeViewport(*p, OutputMode::kSideBySideFull);
  EXPECT_EQ(full.widthPx, 800);
  EXPECT_DOUBLE_EQ(full.widthMm, 200);
  const EyeViewport tb = eyeViewport(*p, OutputMode::kTopBottom);
  EXPECT_EQ(tb.heightPx, 600);
  const EyeViewport own = eyeViewport(*p, OutputMode::kAnaglyphDubois, 512, 512);
  EXPECT_DOUBLE_EQ(own.widthMm, 128);
  EXPECT_DOUBLE_EQ(own.pixelsPerMm(), 4.0);
}

// Malformed profiles are refused with the file named and the problem stated.
TEST(DisplayProfile, ValidationErrorsNameTheFile) {
  const char* cases[] = {
      "not json",
      "[1, 2]",
      R"({"screen_mm": [400], "resolution_px": [1, 1], "viewing_distance_mm": 1})",
      R"({"screen_mm": [400, -3], "resolution_px": [1, 1], "viewing_distance_mm": 1})",
      R"({"screen_mm": [400, 300], "resolution_px": [1.5, 1], "viewing_distance_mm": 1})",
      R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 0})",
      R"({"screen_mm": [400, 300], "resolution_px": [100, 100]})",
      R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 500,
          "output_mode": "hologram"})",
      R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 500,
          "interpupillary_mm": 300})",
      R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 500,
          "colour": 1})",
  };
  for (const char* text : cases) {
    auto p = displayProfileFromJson(text, "bad.json");
    ASSERT_FALSE(p) << text;
    EXPECT_EQ(p.error().file, "bad.json");
    EXPECT_EQ(p.error().exitStatus(), 2);
  }
  auto missing = loadDisplayProfile("no/such/profile.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().file, "no/such/profile.json");
}

// Sizes and distances outside [1, 1e5] mm and numbers past the double range are bad input
// naming the file and the field; the ends of the ranges are accepted.
TEST(DisplayProfile, NumbersOutsideTheirRangesAreRefusedNamingTheField) {
  const struct {
    const char* text;
    const char* field;
  } cases[] = {
      {R"({"screen_mm": [1e300, 300], "resolution_px": [100, 100], "viewing_distance_mm": 500})",
       "\"screen_mm\" must be millimetres in [1, 1e5]"},
      {R"({"screen_mm": [400, 0.001], "resolution_px": [100, 100], "viewing_distance_mm": 500})",
       "\"screen_mm\" must be millimetres in [1, 1e5]"},
      {R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 1e300})",
       "\"viewing_distance_mm\" must be a number in [1, 1e5]"},
      {R"({"screen_mm": [400, 300], "resolution_px": [1e300, 100], "viewing_distance_mm": 500})",
       "\"resolution_px\""},
      {R"({"screen_mm": [400, 300], "resolution_px": [100, 100], "viewing_distance_mm": 1e400})",
       "not valid JSON"},
  };
  for (const auto& c : cases) {
    auto p = displayProfileFromJson(c.text, "screen.json");
    ASSERT_FALSE(p) << c.text;
    EXPECT_EQ(p.error().exitStatus(), 2) << c.text;
    EXPECT_EQ(p.error().file, "screen.json") << c.text;
    EXPECT_NE(p.error().message.find(c.field), std::string::npos) << p.error().message;
  }
  auto ends = displayProfileFromJson(
      R"({"screen_mm": [1, 100000], "resolution_px": [1, 65536], "viewing_distance_mm": 1})");
  ASSERT_TRUE(ends) << ends.error().str();
  EXPECT_EQ(ends->heightPx, 65536);
}

// Every output mode name parses back to itself.
TEST(OutputMode, NamesRoundTrip) {
  for (const auto& name : outputModeNames()) {
    auto m = parseOutputMode(name);
    ASSERT_TRUE(m) << name;
    EXPECT_EQ(toString(*m), name);
  }
  EXPECT_FALSE(parseOutputMode("interlaced"));
  EXPECT_EQ(outputModeList(false).find("quad-buffer"), std::string::npos);
}

}  // namespace
}  // namespace dc::viewer
