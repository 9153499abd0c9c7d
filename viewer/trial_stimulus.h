// A trial's stimulus rendered headless, through the same scene construction as the trial
// window (viewer/trial_view.h): what each eye of each frame shows, and where given points of
// the data set land in it. Tests and screenshots check the target cue with it.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "viewer/trial_view.h"
#include "volume/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::viewer {

struct StimulusEyes {
  volume::Image left, right;  // RGB eyes as drawn (no cursor); right empty for one-eye cues
  // Each requested point's pixel position (pixel i spans [i, i + 1)) in the left and right eye.
  std::vector<std::array<glm::dvec2, 2>> pointsPx;
};

// Up to maxFrames frames (≥ 1) spread evenly over the condition's frames, first and last kept.
[[nodiscard]] Result<std::vector<StimulusEyes>> renderStimulusEyes(
    const TrialViewParams& p, std::span<const std::array<double, 3>> pointsUnit, int maxFrames);

// The reference view of a trial's target (issue 12's "reference" cue): one mono image, a
// radiograph at the pair's mid angle for X-ray or a centre-eye rendering for the volume, with
// a ring drawn round the target. The image shows where the target is, not its depth.
struct ReferenceView {
  volume::Image image;     // RGB, ring drawn
  volume::Image plain;     // the same without the ring
  glm::dvec2 targetPx{0};  // the ring's centre: the target's projection
  double ringRadiusPx = 0;
};
// The reference view's plain image and projection for one trial's settings, made once and
// ringed per target: a session's trials over one system and data set share it.
class ReferenceRenderer {
 public:
  ~ReferenceRenderer();
  // The volume must outlive the renderer.
  [[nodiscard]] static Result<std::unique_ptr<ReferenceRenderer>> create(
      const volume::Volume& volume, const TrialViewParams& p);
  // The settings the reference depends on: two trials with equal keys share a renderer.
  [[nodiscard]] static TrialViewParams key(const TrialViewParams& p);
  [[nodiscard]] Result<ReferenceView> view(const std::array<double, 3>& targetUnit,
                                           double targetRadiusUnit) const;
  [[nodiscard]] const volume::Image& plain() const;

 private:
  ReferenceRenderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

[[nodiscard]] Result<ReferenceView> renderReferenceView(const TrialViewParams& p,
                                                        const std::array<double, 3>& targetUnit,
                                                        double targetRadiusUnit);

// An antialiased ring of width 2 px (pixel i spans [i, i + 1)) into an RGB image.
void drawRing(volume::Image& image, const glm::dvec2& centre, double radiusPx,
              const glm::vec3& colour);

}  // namespace dc::viewer
