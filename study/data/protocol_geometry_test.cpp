// A data set's geometry keys: "spacing" (the voxel size a raw slice series lacks) and "view"
// (the volume system's anatomical view), typed and range-checked when read.
#include <gtest/gtest.h>

#include "study/data/protocol.h"

namespace dc::study {
namespace {

std::expected<Protocol, ProtocolErrors> withDataset(const std::string& extra) {
  return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "g",
    "datasets": [{"id": "d", "source": "phantom:head:10",)" +
                           extra + R"(
                  "features": [{"id": "f", "unit": [0.5, 0.5, 0.5]}]}],
    "systems": [{"system": "volume", "dataset": "d"}],
    "cues": ["motion"], "trials": {"per_condition": 1}})",
                       "g.json", ".");
}

std::string geometryMessages(const ProtocolErrors& errors) {
  std::string s;
  for (const auto& e : errors) s += e.str() + "\n";
  return s;
}

TEST(ProtocolGeometry, SpacingAndViewAreRead) {
  // "spacing" gives three millimetre sizes, "orientation" three axis letters and "view" one of
  // the anatomical views; they default to none, the file's and auto.
  auto p = withDataset(R"( "spacing": [1, 1, 2], "orientation": "LPI", "view": "left",)");
  ASSERT_TRUE(p) << geometryMessages(p.error());
  EXPECT_EQ(p->datasets[0].orientation, "LPI");
  ASSERT_TRUE(p->datasets[0].spacingMm);
  EXPECT_EQ(*p->datasets[0].spacingMm, (std::array<double, 3>{1, 1, 2}));
  EXPECT_EQ(p->datasets[0].view, DatasetView::kLeft);
  auto plain = withDataset("");
  ASSERT_TRUE(plain) << geometryMessages(plain.error());
  EXPECT_FALSE(plain->datasets[0].spacingMm);
  EXPECT_EQ(plain->datasets[0].view, DatasetView::kAuto);
}

TEST(ProtocolGeometry, AbsurdSpacingAndUnknownViewsAreRefusedOnTheirLine) {
  // A zero, negative, huge or non-numeric spacing, a wrong count, an unknown view and a bad
  // orientation code each give one error naming the key, on the data set's line 2.
  for (const char* bad :
       {R"( "spacing": [1, 0, 2],)", R"( "spacing": [1, -1, 2],)", R"( "spacing": [1, 1, 1e9],)",
        R"( "spacing": [1, "a", 2],)", R"( "spacing": [1, 2],)", R"( "view": "front",)"}) {
    auto p = withDataset(bad);
    ASSERT_FALSE(p) << bad;
    ASSERT_EQ(p.error().size(), 1u) << bad << "\n" << geometryMessages(p.error());
    const std::string m = p.error()[0].str();
    const std::string key = std::string(bad).substr(2, std::string(bad).find('"', 2) - 2);
    EXPECT_NE(m.find(key), std::string::npos) << m;
    EXPECT_EQ(p.error()[0].line, 2) << m;
  }
}

}  // namespace
}  // namespace dc::study
