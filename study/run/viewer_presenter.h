// The interactive presenter: a person in front of the viewer's window, on viewer/ (scenes,
// stereo output, motion cue, 3D cursor). Fails (exit status 2) when no window can be opened,
// before anything is recorded.
#pragma once

#include <memory>
#include <string>

#include "study/data/protocol.h"
#include "study/run/stimulus_presenter.h"

namespace dc::study {

// Whether the protocol's display.stereo_output can be shown on this display (quad-buffer stereo
// needs a driver that offers it); an error names the protocol file and the modes left. Needs a
// display (checkWindowSystem).
[[nodiscard]] Result<void> checkStereoOutput(const Protocol& protocol);

// screenshotDir: where the window saves the first frame of each kind of screen (empty: none).
[[nodiscard]] Result<std::unique_ptr<StimulusPresenter>> makeViewerPresenter(
    const Protocol& protocol, const std::string& screenshotDir = "");

}  // namespace dc::study
