// A protocol's settings reach the viewer as its own types: each protocol word maps to the
// viewer value it always meant, the display block becomes the viewer's display profile, and
// the transfer function is a preset the viewer has (or the protocol's file).
#include "study/run/trial_view_params.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "volume/transfer_function.h"

namespace dc::study {
namespace {

Protocol protocolWith(const std::string& source, const std::string& display,
                      const std::string& volume) {
  const std::string text = R"({"format": "depthcue-protocol", "version": 1, "name": "m",
    "datasets": [{"id": "d", "source": ")" +
                           source +
                           R"(", "features": [{"id": "f", "unit": [0.5, 0.5, 0.5]}]}],
    "systems": [{"system": "volume", "dataset": "d", "settings": )" +
                           volume + R"(}],
    "cues": ["motion"], "trials": {"per_condition": 1}, "display": )" +
                           display + "}";
  // A data set file must exist; it is never opened here.
  auto p = parseProtocol(text, "m.json", DEPTHCUE_SOURCE_DIR);
  EXPECT_TRUE(p) << (p ? "" : p.error()[0].str());
  return p ? *p : Protocol{};
}

viewer::TrialViewParams mapped(const Protocol& p) {
  const PlannedTrial trial{2, StudySystem::kVolume, Cue::kMotion, true, "d", "f", {}};
  const TrialStimulus st{p, p.systems.at(0), p.datasets.at(0), trial, {}, 3, 9};
  return trialViewParams(st);
}

TEST(TrialViewParams, TechniqueReachesTheVolumeScene) {
  // The protocol's region technique and its ROI become the scene's; plain stays plain.
  const auto plain = mapped(protocolWith("phantom:head:8", "{}", "{}"));
  EXPECT_EQ(plain.technique.technique, volume::Technique::kPlain);
  const auto region = mapped(
      protocolWith("phantom:head:8", "{}",
                   R"({"technique": {"name": "region", "roi": [0.3, 0.4, 0.5], "r0": 0.2, "a0": 0.1,
          "l": 0.05, "h": 0.8, "context_threshold": 0.02, "partial_storage": 2}})"));
  EXPECT_EQ(region.technique.technique, volume::Technique::kRegion);
  EXPECT_EQ(region.technique.roi.centre, glm::dvec3(0.3, 0.4, 0.5));
  EXPECT_DOUBLE_EQ(region.technique.roi.r0, 0.2);
  EXPECT_DOUBLE_EQ(region.technique.roi.a0, 0.1);
  EXPECT_DOUBLE_EQ(region.technique.roi.l, 0.05);
  EXPECT_DOUBLE_EQ(region.technique.roi.h, 0.8);
  EXPECT_DOUBLE_EQ(region.technique.contextThreshold, 0.02);
  EXPECT_EQ(region.technique.partialStorage, 2);
}

TEST(TrialViewParams, RendererReachesTheTrialView) {
  // The protocol's volume renderer becomes the viewer's: auto by default, raycast, stack.
  EXPECT_EQ(mapped(protocolWith("phantom:head:8", "{}", "{}")).renderer,
            viewer::VolumeRenderer::kAuto);
  EXPECT_EQ(mapped(protocolWith("phantom:head:8", "{}", R"({"renderer": "raycast"})")).renderer,
            viewer::VolumeRenderer::kRaycast);
  EXPECT_EQ(mapped(protocolWith("phantom:head:8", "{}", R"({"renderer": "stack"})")).renderer,
            viewer::VolumeRenderer::kStack);
}

TEST(TrialViewParams, ProtocolWordsMapToTheViewersValues) {
  // anaglyph is Dubois, interlaced is row-interlaced, wap is additive, off_axis is off-axis.
  const std::pair<const char*, const char*> outputs[] = {{"anaglyph", "anaglyph-dubois"},
                                                         {"quad_buffer", "quad-buffer"},
                                                         {"side_by_side", "side-by-side"},
                                                         {"interlaced", "row-interlaced"}};
  for (const auto& [word, mode] : outputs) {
    const auto p = mapped(
        protocolWith("phantom:head:8", std::string(R"({"stereo_output": ")") + word + "\"}", "{}"));
    EXPECT_EQ(toString(p.mode), mode) << word;
    EXPECT_EQ(p.display.defaultMode, p.mode) << word;
  }
  const std::pair<const char*, const char*> composites[] = {
      {"dvr", "dvr"}, {"mip", "mip"}, {"minip", "minip"}, {"wap", "additive"}};
  for (const auto& [word, mode] : composites) {
    const auto p = mapped(
        protocolWith("phantom:head:8", "{}", std::string(R"({"compositing": ")") + word + "\"}"));
    EXPECT_EQ(toString(p.render.mode), mode) << word;
  }
  const std::pair<const char*, const char*> cameras[] = {
      {"off_axis", "off-axis"}, {"on_axis", "on-axis"}, {"toe_in", "toe-in"}};
  for (const auto& [word, model] : cameras) {
    const auto p = mapped(
        protocolWith("phantom:head:8", "{}", std::string(R"({"stereo_camera": ")") + word + "\"}"));
    EXPECT_EQ(toString(p.camera), model) << word;
  }
}

TEST(TrialViewParams, DisplayAndTrialCarryOver) {
  // The display block's numbers are the viewer's display profile; the trial's cue, system and
  // numbers pass through unchanged; the title names the trial.
  const auto p = mapped(
      protocolWith("phantom:head:8",
                   R"({"screen_width_mm": 600, "screen_height_mm": 340, "viewing_distance_mm": 810,
          "resolution": [2560, 1440], "parallax_budget_deg": 0.9})",
                   R"({"motion_amplitude_deg": 12, "motion_period_s": 3, "image_size": 256})"));
  EXPECT_EQ(p.display.screenWidthMm, 600);
  EXPECT_EQ(p.display.screenHeightMm, 340);
  EXPECT_EQ(p.display.viewingDistanceMm, 810);
  EXPECT_EQ(p.display.widthPx, 2560);
  EXPECT_EQ(p.display.heightPx, 1440);
  EXPECT_EQ(p.budgetDeg, 0.9);
  EXPECT_EQ(p.system, StudySystem::kVolume);
  EXPECT_EQ(p.cue, Cue::kMotion);
  EXPECT_EQ(p.imageSize, 256);
  EXPECT_EQ(p.motion.amplitudeDeg, 12);
  EXPECT_EQ(p.motion.periodS, 3);
  EXPECT_EQ(p.title, "DepthCue study: m - trial 3 of 9 (practice)");
}

TEST(TrialViewParams, TransferFunctionsArePresetsTheViewerHas) {
  // The tissue words name CT presets; a phantom shows its beads; anything else is passed on.
  const auto presets = volume::TransferFunction::presetNames();
  const auto has = [&](const std::string& n) {
    return std::find(presets.begin(), presets.end(), n) != presets.end();
  };
  const std::pair<const char*, const char*> tissues[] = {
      {"bone", "ct-bone"}, {"soft-tissue", "ct-soft-tissue"}, {"skin", "ct-skin"}};
  for (const auto& [word, preset] : tissues) {
    const auto p = mapped(protocolWith("protocols/demo.json", "{}",
                                       std::string(R"({"transfer_function": ")") + word + "\"}"));
    EXPECT_EQ(p.transferFunction, preset) << word;
    EXPECT_TRUE(has(p.transferFunction)) << preset;
  }
  EXPECT_EQ(mapped(protocolWith("protocols/demo.json", "{}", R"({"transfer_function": "mr"})"))
                .transferFunction,
            "mr");
  const auto phantom = mapped(protocolWith("phantom:head:8", "{}", "{}"));
  EXPECT_EQ(phantom.transferFunction, "phantom-beads");
  EXPECT_TRUE(has(phantom.transferFunction));
}

}  // namespace
}  // namespace dc::study
