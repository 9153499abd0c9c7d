// The demo protocol's target cue: in every trial of a session the target bead is drawn in a
// colour no other bead has, in both eyes and every motion frame, through the trial window's
// own parameters and scene construction (rendered headless).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <optional>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "study/data/session_plan.h"
#include "study/run/dataset_features.h"
#include "study/run/trial_view_params.h"
#include "viewer/trial_stimulus.h"
#include "volume/base/format.h"
#include "volume/base/sanitized.h"

namespace dc::study {
namespace {

const std::string kSource = DEPTHCUE_SOURCE_DIR;

// How red a pixel is: red over the larger of green and blue (yellow beads ≈ 1.2, the target's
// red ≫ 2, grey 1).
double redness(const volume::Image& im, const glm::dvec2& px) {
  const int x = std::clamp(static_cast<int>(std::floor(px.x)), 0, im.width - 1);
  const int y = std::clamp(static_cast<int>(std::floor(px.y)), 0, im.height - 1);
  const float* p = &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * im.channels];
  return p[0] / std::max({p[1], p[2], 1e-3f});
}

// The trials to check: all of them, or under the sanitizers the first of each condition
// (system × cue), which runs every code path at a sixth of the demo's rendering.
std::vector<PlannedTrial> trialsToCheck(const SessionPlan& plan) {
  if (!kSanitizedBuild) return plan.trials;
  std::vector<PlannedTrial> out;
  std::set<std::pair<StudySystem, Cue>> seen;
  for (const PlannedTrial& t : plan.trials)
    if (seen.insert({t.system, t.cue}).second) out.push_back(t);
  return out;
}

// The trial as the window's presenter is given it: its system's settings and data set.
std::optional<TrialStimulus> stimulusOf(const Protocol& protocol, const PlannedTrial& trial,
                                        int number, int count) {
  const SystemSpec* sys = nullptr;
  for (const auto& s : protocol.systems)
    if (s.system == trial.system) sys = &s;
  const DatasetSpec* ds = protocol.dataset(trial.dataset);
  if (!sys || !ds) return std::nullopt;
  return TrialStimulus{protocol, *sys, *ds, trial, protocol.trials.cursorStart, number, count};
}

TEST(TargetCue, EveryDemoTrialShowsItsTargetBeadAloneInRed) {
  // In each trial of participant 1's demo session, every eye of every (sampled) frame shows
  // the target bead's centre red and every other bead's centre not red.
  auto protocol = loadProtocol(kSource + "/protocols/demo.json");
  ASSERT_TRUE(protocol);
  ASSERT_TRUE(resolvePhantomFeatures(*protocol));
  ASSERT_EQ(protocol->trials.targetCue, TargetCue::kHighlight);
  auto plan = makeSessionPlan(*protocol, 1);
  ASSERT_TRUE(plan) << plan.error().str();
  const char* shots = std::getenv("DEPTHCUE_TARGET_CUE_SHOTS");  // optional: the stimuli as PNG
  const int n = static_cast<int>(plan->trials.size());
  for (const PlannedTrial& trial : trialsToCheck(*plan)) {
    auto st = stimulusOf(*protocol, trial, trial.index + 1, n);
    ASSERT_TRUE(st);
    viewer::TrialViewParams p = trialViewParams(*st);
    ASSERT_TRUE(p.highlightUnit);
    EXPECT_EQ(p.instruction, "the red bead");
    // Under the sanitizers at half the edge (a quarter of the rays): the beads stay several
    // pixels wide, and the same code runs.
    if (kSanitizedBuild) p.imageSize /= 2;
    std::vector<std::array<double, 3>> beads;
    int target = -1;
    for (const FeaturePoint& f : st->dataset.features) {
      if (f.id == trial.feature) target = static_cast<int>(beads.size());
      beads.push_back(f.unit);
    }
    ASSERT_GE(target, 0);
    auto eyes = viewer::renderStimulusEyes(p, beads, 3);
    ASSERT_TRUE(eyes) << eyes.error().str();
    const std::string what =
        strf("trial %d (%s %s, %s)", trial.index, std::string(toString(trial.system)).c_str(),
             std::string(toString(trial.cue)).c_str(), trial.feature.c_str());
    for (std::size_t f = 0; f < eyes->size(); ++f) {
      const viewer::StimulusEyes& e = (*eyes)[f];
      for (int eye = 0; eye < 2; ++eye) {
        const volume::Image& im = eye == 0 ? e.left : e.right;
        if (im.pixels.empty()) continue;  // one-eye condition
        for (std::size_t b = 0; b < beads.size(); ++b) {
          const double r = redness(im, e.pointsPx[b][eye]);
          if (static_cast<int>(b) == target)
            EXPECT_GT(r, 2.0) << what << " frame " << f << " eye " << eye << ": target";
          else
            EXPECT_LT(r, 1.6) << what << " frame " << f << " eye " << eye << ": bead " << b + 1;
        }
        if (shots && f == 0) {
          std::filesystem::create_directories(shots);
          const std::string path =
              strf("%s/trial%02d-%s-%s-%s.png", shots, trial.index,
                   std::string(toString(trial.system)).c_str(),
                   std::string(toString(trial.cue)).c_str(), eye == 0 ? "left" : "right");
          EXPECT_TRUE(volume::writeImage(path, im));
        }
      }
    }
  }
}

// The centroid of pixels selected by `pick` (pixel i spans [i, i + 1)), weighted by it.
template <class Pick>
std::optional<glm::dvec2> centroid(const volume::Image& im, Pick pick) {
  glm::dvec2 sum(0);
  double w = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const double v = pick(x, y);
      sum += v * glm::dvec2(x + 0.5, y + 0.5);
      w += v;
    }
  }
  if (w <= 0) return std::nullopt;
  return sum / w;
}

TEST(TargetCue, ReferenceRingIsCentredOnTheTargetWithinOnePixel) {
  // For each trial of the demo the reference view's ring (what it adds to the plain image) is
  // centred within 1 px on the target bead as the same mono view shows it red when highlighted.
  auto protocol = loadProtocol(kSource + "/protocols/demo.json");
  ASSERT_TRUE(protocol);
  ASSERT_TRUE(resolvePhantomFeatures(*protocol));
  auto plan = makeSessionPlan(*protocol, 1);
  ASSERT_TRUE(plan) << plan.error().str();
  const char* shots = std::getenv("DEPTHCUE_TARGET_CUE_SHOTS");
  for (const PlannedTrial& trial : trialsToCheck(*plan)) {
    auto st = stimulusOf(*protocol, trial, 1, 1);
    ASSERT_TRUE(st);
    viewer::TrialViewParams p = trialViewParams(*st);
    ASSERT_TRUE(p.highlightUnit);
    auto ref = viewer::renderReferenceView(p, trial.targetUnit, p.highlightRadiusUnit);
    ASSERT_TRUE(ref) << ref.error().str();
    const volume::Image& a = ref->image;
    const volume::Image& b = ref->plain;
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    auto ring = centroid(a, [&](int x, int y) {
      double d = 0;
      for (int c = 0; c < 3; ++c) d += std::abs(a.at(x, y, c) - b.at(x, y, c));
      // Every changed pixel counts alike: the ring's shape, not the contrast beneath it.
      return d > 1e-4 ? 1.0 : 0.0;
    });
    ASSERT_TRUE(ring);
    p.cue = Cue::kMotion;  // the reference's one view, now with the target drawn red
    p.xray.motionFrames = 1;
    const std::array<double, 3> target[] = {trial.targetUnit};
    auto mono = viewer::renderStimulusEyes(p, target, 1);
    ASSERT_TRUE(mono) << mono.error().str();
    const volume::Image& h = mono->front().left;
    ASSERT_EQ(h.width, a.width);
    auto red = centroid(h, [&](int x, int y) {
      return redness(h, {x + 0.5, y + 0.5}) > 2.0 &&
                     glm::length(glm::dvec2(x + 0.5, y + 0.5) - ref->targetPx) < ref->ringRadiusPx
                 ? 1.0
                 : 0.0;
    });
    ASSERT_TRUE(red) << "trial " << trial.index;
    EXPECT_LT(glm::length(*ring - *red), 1.0)
        << "trial " << trial.index << " ring (" << ring->x << ", " << ring->y << ") target ("
        << red->x << ", " << red->y << ")";
    if (shots) {
      std::filesystem::create_directories(shots);
      EXPECT_TRUE(volume::writeImage(strf("%s/reference-trial%02d-%s.png", shots, trial.index,
                                          std::string(toString(trial.system)).c_str()),
                                     a));
    }
  }
}

// One X-ray trial of a small protocol over the phantom, with the given X-ray settings.
viewer::TrialViewParams xrayTrial(const std::string& settings, const Protocol*& out,
                                  std::optional<Protocol>& keep) {
  auto p = parseProtocol(R"({"format": "depthcue-protocol", "version": 1, "name": "x",
    "datasets": [{"id": "d", "source": "phantom:head:32", "features": "phantom"}],
    "systems": [{"system": "xray", "dataset": "d", "settings": )" +
                             settings + R"(}],
    "cues": ["stereo"], "trials": {"per_condition": 1, "practice_per_condition": 0}})",
                         "x.json", ".");
  EXPECT_TRUE(p);
  keep = std::move(*p);
  EXPECT_TRUE(resolvePhantomFeatures(*keep));
  out = &*keep;
  auto plan = makeSessionPlan(*keep, 1);
  EXPECT_TRUE(plan);
  TrialStimulus st{
      *keep, keep->systems[0], keep->datasets[0], plan->trials[0], keep->trials.cursorStart, 1, 1};
  return trialViewParams(st);
}

TEST(TargetCue, ProtocolXraySettingsReachTheStimulus) {
  // The protocol's radiograph display window and "stereo_angle_deg": "auto" change what the
  // trial window shows: a narrower window brightens the radiograph, and the planned pair's
  // bead parallax stays within the display's 1.5° budget (in screen pixels) but is not 0.
  const Protocol* pr = nullptr;
  std::optional<Protocol> keep;
  const auto plain = xrayTrial(R"({"window": [0.0, 1.0]})", pr, keep);
  const auto narrow = xrayTrial(R"({"window": [0.0, 0.5]})", pr, keep);
  ASSERT_TRUE(narrow.xray.window);
  EXPECT_EQ((*narrow.xray.window)[1], 0.5);
  const std::array<double, 3> centre[] = {{0.5, 0.5, 0.5}};
  auto a = viewer::renderStimulusEyes(plain, centre, 1);
  auto b = viewer::renderStimulusEyes(narrow, centre, 1);
  ASSERT_TRUE(a && b);
  double sumA = 0, sumB = 0;
  for (float v : a->front().left.pixels) sumA += v;
  for (float v : b->front().left.pixels) sumB += v;
  EXPECT_GT(sumB, 1.2 * sumA) << "the window did not reach the radiographs";

  const auto autoPair = xrayTrial(R"({"stereo_angle_deg": "auto"})", pr, keep);
  ASSERT_TRUE(autoPair.xray.stereoAngleAuto);
  std::vector<std::array<double, 3>> beads;
  for (const FeaturePoint& f : pr->datasets[0].features) beads.push_back(f.unit);
  auto eyes = viewer::renderStimulusEyes(autoPair, beads, 1);
  ASSERT_TRUE(eyes) << eyes.error().str();
  const viewer::DisplayProfile& d = autoPair.display;
  const double budgetPx = 2.0 * d.viewingDistanceMm *
                          std::tan(0.5 * autoPair.budgetDeg * std::numbers::pi / 180.0) /
                          d.mmPerPixelX();
  double largest = 0;
  for (const auto& pts : eyes->front().pointsPx)
    largest = std::max(largest, std::abs(pts[1].x - pts[0].x));
  EXPECT_GT(largest, 0.5);
  EXPECT_LE(largest, budgetPx + 0.5);
}

TEST(TargetCue, ReferenceCueRingsTheTargetWithoutChangingTheStimulus) {
  // target_cue "reference" (the default) gives the trial a reference target and no highlight,
  // so the stimulus scene is the one without a cue; "text" gives neither.
  for (const char* cue : {"reference", "text"}) {
    auto p = parseProtocol(std::string(R"({"format": "depthcue-protocol", "version": 1,
      "name": "r", "datasets": [{"id": "d", "source": "phantom:head:16", "features": "phantom"}],
      "systems": [{"system": "volume", "dataset": "d"}], "cues": ["stereo"],
      "trials": {"per_condition": 1, "target_cue": ")") +
                               cue + R"("}})",
                           "r.json", ".");
    ASSERT_TRUE(p);
    ASSERT_TRUE(resolvePhantomFeatures(*p));
    auto plan = makeSessionPlan(*p, 1);
    ASSERT_TRUE(plan);
    TrialStimulus st{*p, p->systems[0], p->datasets[0], plan->trials[0], p->trials.cursorStart, 1,
                     1};
    const viewer::TrialViewParams v = trialViewParams(st);
    EXPECT_FALSE(v.highlightUnit) << cue;
    EXPECT_EQ(v.referenceUnit.has_value(), std::string(cue) == "reference") << cue;
    if (v.referenceUnit) {
      EXPECT_EQ(*v.referenceUnit, plan->trials[0].targetUnit);
      EXPECT_GT(v.referenceRadiusUnit, 0.0);
      EXPECT_EQ(v.instruction, "the ringed bead");
    }
  }
}

}  // namespace
}  // namespace dc::study
