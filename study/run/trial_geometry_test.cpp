// A data set's "spacing" and "view" reach the viewer: the spacing as given, each view word as
// its anatomical view, auto as anterior for a file and the volume's own axes for a phantom.
#include <gtest/gtest.h>

#include "study/run/trial_view_params.h"

namespace dc::study {
namespace {

viewer::TrialViewParams mappedDataset(const std::string& source, const std::string& extra) {
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "g",
    "datasets": [{"id": "d", "source": ")" +
                           source + "\"," + extra +
                           R"( "features": [{"id": "f", "unit": [0.5, 0.5, 0.5]}]}],
    "systems": [{"system": "volume", "dataset": "d"}],
    "cues": ["motion"], "trials": {"per_condition": 1}})";
  // A data set file must exist; it is never opened here.
  auto p = parseProtocol(text, "g.json", DEPTHCUE_SOURCE_DIR);
  EXPECT_TRUE(p) << (p ? "" : p.error()[0].str());
  if (!p) return {};
  const PlannedTrial trial{1, StudySystem::kVolume, Cue::kMotion, true, "d", "f", {}};
  const TrialStimulus st{*p, p->systems.at(0), p->datasets.at(0), trial, {}, 1, 1};
  return trialViewParams(st);
}

TEST(TrialGeometry, SpacingAndViewReachTheViewer) {
  // "spacing" is passed on as given; every view word maps to its view.
  const auto p = mappedDataset("README.md", R"( "spacing": [1, 1, 2], "view": "superior",)");
  ASSERT_TRUE(p.spacingMm);
  EXPECT_EQ(*p.spacingMm, (std::array<double, 3>{1, 1, 2}));
  EXPECT_EQ(p.view, volume::AnatomicalView::kSuperior);
  for (const auto& [view, name] : volume::kAnatomicalViewNames) {
    const auto q = mappedDataset("README.md", " \"view\": \"" + std::string(name) + "\",");
    EXPECT_EQ(q.view, view) << name;
  }
  EXPECT_FALSE(mappedDataset("README.md", R"( "view": "volume",)").view);
}

TEST(TrialGeometry, AutoIsAnteriorForFilesAndTheOwnAxesForPhantoms) {
  // Without "view" a file is shown from the front, a phantom as before views existed.
  EXPECT_EQ(mappedDataset("README.md", "").view, volume::AnatomicalView::kAnterior);
  EXPECT_FALSE(mappedDataset("phantom:head:8", "").view);
  EXPECT_FALSE(mappedDataset("phantom:head:8", "").spacingMm);
}

}  // namespace
}  // namespace dc::study
