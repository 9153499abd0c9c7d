// A protocol's settings for one trial as the viewer's (viewer/trial_view.h): the one place where
// study settings meet viewer types, one exhaustive switch per protocol enum, so a setting added
// to the protocol reader is mapped here and nowhere else.
#pragma once

#include "study/run/stimulus_presenter.h"
#include "viewer/trial_view.h"

namespace dc::study {

[[nodiscard]] viewer::TrialViewParams trialViewParams(const TrialStimulus& stimulus);

// The transfer function a volume trial shows: the phantom's beads for a phantom data set, else
// the protocol's setting as a preset name (TransferFunction::presetNames) or a JSON file.
[[nodiscard]] std::string transferFunctionName(const DatasetSpec& dataset,
                                               const TransferFunctionSetting& setting);

// Sets p's instruction (the feature's, else its name) and the target's centre and radius (unit
// cube): for target_cue "highlight" the ones the window's scene draws distinct, for "reference"
// the ones its reference view rings.
void setTargetCue(const TrialStimulus& stimulus, viewer::TrialViewParams& p);

}  // namespace dc::study
