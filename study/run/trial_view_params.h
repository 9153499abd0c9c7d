// One trial of a protocol as the trial window's parameters, the target cue included.
#pragma once

#include "study/run/stimulus_presenter.h"
#include "viewer/trial_view.h"

namespace dc::study {

// The trial window's parameters for a trial: the protocol's display block, the system's
// settings, the cue condition, the title, and the target cue (setTargetCue).
[[nodiscard]] viewer::TrialViewParams trialViewParams(const TrialStimulus& stimulus);

// Sets p's instruction (the feature's, else its name), target cue and, for "highlight", the
// target's centre and radius (unit cube) that the window's scene draws distinct.
void setTargetCue(const TrialStimulus& stimulus, viewer::TrialViewParams& p);

}  // namespace dc::study
