// The interactive presenter: a person in front of the viewer's window. The viewer engineer
// implements makeViewerPresenter on top of viewer/ (scenes, stereo output, motion cue, 3D
// cursor); until then it reports that this build has no interactive presenter.
#pragma once

#include <memory>

#include "study/data/protocol.h"
#include "study/run/stimulus_presenter.h"

namespace dc {

[[nodiscard]] Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(
    const Protocol& protocol);

}  // namespace dc
