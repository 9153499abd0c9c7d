#include "volume/transfer_function.h"

#include <cmath>

#include <gtest/gtest.h>

#include "volume/tf_table.h"

namespace dc::volume {
namespace {

// α' = 1 − (1 − α)^r: exact at the ends, identity at r = 1, stable for tiny α and r.
TEST(TransferFunction, OpacityCorrectionEdges) {
  EXPECT_EQ(correctOpacity(0.0, 3.0), 0.0);
  EXPECT_EQ(correctOpacity(1.0, 0.125), 1.0);
  EXPECT_NEAR(correctOpacity(0.3, 1.0), 0.3, 1e-15);
  EXPECT_NEAR(correctOpacity(0.5, 2.0), 0.75, 1e-15);
  EXPECT_NEAR(correctOpacity(1e-12, 0.5), 0.5e-12, 1e-24);  // no cancellation
  EXPECT_EQ(correctOpacity(0.7, 0.0), 0.0);
  EXPECT_EQ(correctOpacity(-0.1, 1.0), 0.0);
  EXPECT_EQ(correctOpacity(1.5, 1.0), 1.0);
}

// Piecewise-linear lookups hold the end values outside and interpolate inside.
TEST(TransferFunction, PiecewiseLinear) {
  const TransferFunction tf({{0, glm::dvec3(0)}, {10, glm::dvec3(1)}}, {{0, 0}, {10, 0.5}});
  EXPECT_EQ(tf.colour(-5), glm::dvec3(0));
  EXPECT_EQ(tf.colour(50), glm::dvec3(1));
  EXPECT_NEAR(tf.opacity(4), 0.2, 1e-15);
  EXPECT_NEAR(tf.opacity(4, 2.0), 1 - 0.8 * 0.8, 1e-15);
  EXPECT_EQ(tf.firstVisibleValue(), 0.0);
}

// JSON round-trips; malformed JSON names the problem; every preset loads.
TEST(TransferFunction, JsonAndPresets) {
  const TransferFunction tf({{-5, {0.1, 0.2, 0.3}}, {7, {1, 1, 1}}}, {{-5, 0}, {7, 0.9}}, 0.5);
  auto back = TransferFunction::fromJson(tf.toJson());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->referenceSpacing(), 0.5);
  EXPECT_EQ(back->colourPoints().size(), 2u);
  EXPECT_NEAR(back->opacity(1), tf.opacity(1), 1e-15);
  EXPECT_FALSE(TransferFunction::fromJson("{", "x.json"));
  auto bad = TransferFunction::fromJson(R"({"colour":[[0,2,0,0]],"opacity":[[0,0]]})", "y.json");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().str().find("y.json"), std::string::npos);
  EXPECT_FALSE(TransferFunction::fromJson(R"({"colour":[[0,0,0,0]],"opacity":[[0,1.5]]})"));
  for (const auto& name : TransferFunction::presetNames())
    EXPECT_TRUE(TransferFunction::preset(name)) << name;
  EXPECT_FALSE(TransferFunction::preset("no-such"));
}

// Numbers past the double range (1e999), values beyond ±1e30 and reference spacings outside
// [1e-6, 1e6] are bad input naming the file and what is wrong; the ends are accepted.
TEST(TransferFunction, NumbersOutsideTheirRangesAreRefusedNamingTheFile) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {R"({"colour":[[1e999,0,0,0]],"opacity":[[0,0]]})", "not valid JSON"},
      {R"({"colour":[[0,0,0,0]],"opacity":[[-1e999,0]]})", "not valid JSON"},
      {R"({"colour":[[1e300,0,0,0]],"opacity":[[0,0]]})", "colour point value 1e+300"},
      {R"({"colour":[[0,0,0,0]],"opacity":[[-1e31,0]]})", "opacity point value -1e+31"},
      {R"({"colour":[[0,0,0,0]],"opacity":[[0,0]],"reference_spacing":1e-300})",
       "reference_spacing must be a number in [1e-6, 1e6]"},
      {R"({"colour":[[0,0,0,0]],"opacity":[[0,0]],"reference_spacing":1e7})",
       "reference_spacing must be a number in [1e-6, 1e6]"},
  };
  for (const auto& c : cases) {
    auto tf = TransferFunction::fromJson(c.text, "tf.json");
    ASSERT_FALSE(tf) << c.text;
    EXPECT_EQ(tf.error().exitStatus(), 2) << c.text;
    EXPECT_EQ(tf.error().file, "tf.json") << c.text;
    EXPECT_NE(tf.error().message.find(c.message), std::string::npos) << tf.error().message;
  }
  auto ends = TransferFunction::fromJson(
      R"({"colour":[[-1e30,0,0,0],[1e30,1,1,1]],"opacity":[[-1e30,0],[1e30,1]],
          "reference_spacing":1e-6})");
  ASSERT_TRUE(ends) << ends.error().str();
  EXPECT_NEAR(ends->opacity(0.0), 0.5, 1e-12);
}

// The baked table matches the function, folds in the value scaling, and reports visibility
// exactly at the first opaque entry.
TEST(TfTable, MatchesFunctionAndVisibility) {
  const TransferFunction tf({{0, glm::dvec3(1, 0.5, 0)}, {100, glm::dvec3(1, 0.5, 0)}},
                            {{0, 0}, {40, 0}, {100, 0.8}});
  const ValueScaling sc{2.0, -20.0};  // physical = 2·stored − 20
  const TfTable t(tf, sc, -20.0, 180.0, 0.5, 2001);
  const float stored = 45.0f;  // physical 70: α = 0.4
  const glm::vec4 ref = t.reference(t.indexOfStored(stored));
  EXPECT_NEAR(ref.a, 0.4, 1e-4);
  EXPECT_NEAR(ref.r, 0.4, 1e-4);  // premultiplied
  EXPECT_NEAR(t.corrected(t.indexOfStored(stored)).a, correctOpacity(0.4, 0.5), 1e-4);
  EXPECT_FALSE(t.anyVisible(0.0f, 29.0f));    // physical −20 … 38
  EXPECT_TRUE(t.anyVisible(0.0f, 31.0f));     // reaches past 40
  EXPECT_TRUE(t.anyVisible(200.0f, 100.0f));  // order does not matter
}

}  // namespace
}  // namespace dc::volume
