// Enum <-> name tables: names round-trip, unknown names are refused, lists read as written.
#include "volume/base/enum_names.h"

#include <gtest/gtest.h>

#include "volume/base/conditions.h"

namespace dc {
namespace {

enum class Colour { kRed, kGreen, kBlue };
constexpr EnumNames<Colour, 3> kColourNames{{
    {Colour::kRed, "red"},
    {Colour::kGreen, "green"},
    {Colour::kBlue, "blue"},
}};

TEST(EnumNames, EveryValueRoundTrips) {
  // toName and parseName are inverse over the table, at compile time too.
  static_assert(parseName(kColourNames, "green") == Colour::kGreen);
  static_assert(toName(kColourNames, Colour::kBlue) == "blue");
  for (const auto& [value, name] : kColourNames) {
    EXPECT_EQ(toName(kColourNames, value), name);
    EXPECT_EQ(parseName(kColourNames, name), value);
  }
}

TEST(EnumNames, UnknownNamesAreRefused) {
  // Matching is exact: no case folding, no prefix, no empty name.
  EXPECT_FALSE(parseName(kColourNames, "Red"));
  EXPECT_FALSE(parseName(kColourNames, "re"));
  EXPECT_FALSE(parseName(kColourNames, ""));
  EXPECT_EQ(toName(kColourNames, static_cast<Colour>(7)), "?");
}

TEST(EnumNames, ListsFollowTheTable) {
  // The lists for messages and --help keep the table's order and the given separators.
  EXPECT_EQ(nameList(kColourNames), "red, green, blue");
  EXPECT_EQ(nameList(kColourNames, "|"), "red|green|blue");
  EXPECT_EQ(nameList(kColourNames, ", ", " or "), "red, green or blue");
  EXPECT_EQ(names(kColourNames), (std::vector<std::string>{"red", "green", "blue"}));
}

TEST(Conditions, FileSpellingsAreStable) {
  // The study's factors keep the spellings stored in protocols and databases.
  EXPECT_EQ(nameList(kStudySystemNames), "xray, volume");
  EXPECT_EQ(nameList(kCueNames), "stereo, motion, stereo_motion");
  EXPECT_EQ(parseCue("stereo_motion"), Cue::kStereoMotion);
  EXPECT_FALSE(parseCue("stereo-motion"));
  EXPECT_TRUE(needsSecondEye(Cue::kStereoMotion));
  EXPECT_FALSE(needsSecondEye(Cue::kMotion));
  EXPECT_FALSE(needsSequence(Cue::kStereo));
}

}  // namespace
}  // namespace dc
