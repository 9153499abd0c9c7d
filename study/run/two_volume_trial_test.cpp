// A protocol's dual and visibility techniques through the trial window's own parameters and
// scene construction (rendered headless): every eye of every sampled motion frame differs from
// the same trial rendered plain.
#include <gtest/gtest.h>

#include "study/data/session_plan.h"
#include "study/run/trial_view_params.h"
#include "viewer/trial_stimulus.h"

namespace dc::study {
namespace {

Protocol protocolWith(const std::string& technique) {
  auto p = parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "t",
      "datasets": [{"id": "d", "source": "phantom:head:32", "second": "phantom:tumour",
                    "features": [{"id": "c", "unit": [0.5, 0.5, 0.5]}]}],
      "systems": [{"system": "volume", "dataset": "d",
                   "settings": {"image_size": 48,
                                "technique": )" +
                             technique + R"(}}],
      "cues": ["stereo_motion"], "trials": {"per_condition": 1, "practice_per_condition": 0}})",
                         "t.json", ".");
  EXPECT_TRUE(p);
  return *p;
}

std::vector<viewer::StimulusEyes> eyesOf(const Protocol& protocol) {
  auto plan = makeSessionPlan(protocol, 1);
  EXPECT_TRUE(plan);
  const PlannedTrial& trial = plan->trials.at(0);
  const TrialStimulus st{protocol, protocol.systems[0],         protocol.datasets[0],
                         trial,    protocol.trials.cursorStart, 1,
                         1};
  const viewer::TrialViewParams p = trialViewParams(st);
  auto eyes = viewer::renderStimulusEyes(p, {}, 3);
  EXPECT_TRUE(eyes) << eyes.error().str();
  return eyes ? *eyes : std::vector<viewer::StimulusEyes>{};
}

double diffSum(const volume::Image& a, const volume::Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i)
    s += std::abs(a.pixels[i] - b.pixels[i]);
  return s;
}

TEST(TwoVolumeTrial, DualAndVisibilityChangeBothEyesOfEveryFrame) {
  // The study viewer renders the protocol's dual and visibility techniques with the data set's
  // second volume in both eyes of every sampled motion frame.
  const auto plain = eyesOf(protocolWith(R"({"name": "plain"})"));
  ASSERT_GE(plain.size(), 2u);
  for (const std::string technique :
       {R"({"name": "dual", "r0": 0.6, "a0": 0.6})",
        R"({"name": "visibility", "window": [500, 2000], "visibility": 1})"}) {
    const auto eyes = eyesOf(protocolWith(technique));
    ASSERT_EQ(eyes.size(), plain.size()) << technique;
    for (std::size_t f = 0; f < eyes.size(); ++f) {
      EXPECT_GT(diffSum(eyes[f].left, plain[f].left), 0.5) << technique << " frame " << f;
      EXPECT_GT(diffSum(eyes[f].right, plain[f].right), 0.5) << technique << " frame " << f;
    }
  }
}

}  // namespace
}  // namespace dc::study
