// The protocol keys of the techniques with a second volume: the data set's "second", seed
// 000's "dual" and seed 003's "visibility", their ranges and what each stores with a trial.
#include "study/data/protocol_two_volume.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace dc::study {
namespace {

std::string twoVolumeMessages(const ProtocolErrors& errors) {
  std::string s;
  for (const Error& e : errors) s += e.str() + "\n";
  return s;
}

auto parse(const std::string& technique, const std::string& second = R"("phantom:tumour")") {
  const std::string secondKey = second.empty() ? "" : R"(, "second": )" + second;
  return parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:10", "features": "phantom")" +
                           secondKey + R"(}],
      "systems": [{"system": "volume", "dataset": "d", "settings": {"technique": )" +
                           technique + R"(}}],
      "cues": ["stereo"], "trials": {"per_condition": 1}})",
                       "t.json", ".");
}

TEST(ProtocolTwoVolume, DualAndVisibilityAreReadAndStored) {
  // Dual keeps the region's keys and its focus; visibility its window or ellipsoid and the
  // iteration parameters; both are stored as JSON with each trial, visibility saying that its
  // modulation is shared by the sequence.
  auto dual = parse(R"({"name": "dual", "focus": "first", "roi": [0.4, 0.5, 0.6], "r0": 0.2,
                        "l": 0.1, "context_threshold": 0.05})");
  ASSERT_TRUE(dual) << twoVolumeMessages(dual.error());
  const TechniqueSetting& d = dual->systems[0].volume.technique;
  EXPECT_EQ(d.name, VolumeTechnique::kDual);
  EXPECT_TRUE(d.focusIsFirst);
  EXPECT_TRUE(d.needsSecond());
  EXPECT_EQ(dual->datasets[0].second, "phantom:tumour");
  const auto dj = nlohmann::json::parse(d.paramsJson());
  EXPECT_EQ(dj.at("focus"), "first");
  EXPECT_DOUBLE_EQ(dj.at("r0").get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(dj.at("context_threshold").get<double>(), 0.05);

  auto vis = parse(R"({"name": "visibility", "window": [0.8, 1.0, 0.05], "visibility": 0.7,
                       "iterations": 2, "exponent": 2, "discard_below": 0.1, "bins": 8})");
  ASSERT_TRUE(vis) << twoVolumeMessages(vis.error());
  const VisibilitySetting& v = vis->systems[0].volume.technique.visibility;
  ASSERT_TRUE(v.window);
  EXPECT_EQ(*v.window, (std::array<double, 3>{0.8, 1.0, 0.05}));
  EXPECT_EQ(v.iterations, 2);
  EXPECT_EQ(v.bins, 8);
  const auto vj = nlohmann::json::parse(vis->systems[0].volume.technique.paramsJson());
  EXPECT_EQ(vj.at("window").size(), 3u);
  EXPECT_DOUBLE_EQ(vj.at("exponent").get<double>(), 2.0);
  EXPECT_EQ(vj.at("modulation"), "once_per_sequence");
  EXPECT_FALSE(vj.contains("roi_radii"));

  // A two-number window is a box; an ellipsoid needs no second volume at all.
  auto box = parse(R"({"name": "visibility", "window": [1, 2]})");
  ASSERT_TRUE(box) << twoVolumeMessages(box.error());
  EXPECT_EQ(*box->systems[0].volume.technique.visibility.window, (std::array<double, 3>{1, 2, 0}));
  auto ellipsoid =
      parse(R"({"name": "visibility", "roi": [0.5, 0.4, 0.5], "roi_radii": [0.1, 0.2, 0.1]})", "");
  ASSERT_TRUE(ellipsoid) << twoVolumeMessages(ellipsoid.error());
  EXPECT_FALSE(ellipsoid->systems[0].volume.technique.needsSecond());
  const auto ej = nlohmann::json::parse(ellipsoid->systems[0].volume.technique.paramsJson());
  EXPECT_EQ(ej.at("roi_radii").size(), 3u);
}

TEST(ProtocolTwoVolume, MistakesAreNamedOnTheirLine) {
  // Missing second volumes, unused keys, both or neither ROI, and values out of range are each
  // reported with the file and what is wrong.
  const std::vector<std::tuple<std::string, std::string, std::string>> cases{
      {R"({"name": "dual"})", "", "needs data set \"d\" to name its \"second\""},
      {R"({"name": "visibility", "window": [1, 2]})", "", "\"second\""},
      {R"({"name": "visibility"})", R"("phantom:tumour")", "needs \"window\""},
      {R"({"name": "visibility", "window": [1, 2], "roi_radii": [0.1, 0.1, 0.1]})",
       R"("phantom:tumour")", "not both"},
      {R"({"name": "visibility", "window": [2, 1]})", R"("phantom:tumour")", "lo <= hi"},
      {R"({"name": "visibility", "window": [1, 2, -1]})", R"("phantom:tumour")", "ramp"},
      {R"({"name": "visibility", "window": [1, 2], "bins": 12})", R"("phantom:tumour")", "bins"},
      {R"({"name": "visibility", "window": [1, 2], "iterations": 11})", R"("phantom:tumour")",
       "iterations"},
      {R"({"name": "visibility", "window": [1, 2], "r0": 0.3})", R"("phantom:tumour")",
       "does not use \"r0\""},
      {R"({"name": "dual", "focus": "both"})", R"("phantom:tumour")", "focus must be"},
      {R"({"name": "dual", "window": [1, 2]})", R"("phantom:tumour")", "does not use \"window\""},
      {R"({"name": "region", "visibility": 0.5})", R"("phantom:tumour")",
       "only with technique dual or visibility"},
      {R"({"name": "dual"})", R"("phantom:head")", "phantom:tumour"},
      {R"({"name": "dual"})", R"("no/such/pet.nii")", "second volume file does not exist"},
  };
  for (const auto& [technique, second, says] : cases) {
    auto p = parse(technique, second);
    ASSERT_FALSE(p) << technique;
    const std::string m = twoVolumeMessages(p.error());
    EXPECT_NE(m.find("t.json:"), std::string::npos) << m;
    EXPECT_NE(m.find(says), std::string::npos) << technique << ": " << m;
  }
}

}  // namespace
}  // namespace dc::study
