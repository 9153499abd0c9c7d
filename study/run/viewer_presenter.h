// The interactive presenter: a person in front of the viewer's window, on viewer/ (scenes,
// stereo output, motion cue, 3D cursor). Fails (kGl) when no window can be opened.
#pragma once

#include <memory>

#include "study/data/protocol.h"
#include "study/run/stimulus_presenter.h"

namespace dc {

[[nodiscard]] Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(
    const Protocol& protocol);

}  // namespace dc
