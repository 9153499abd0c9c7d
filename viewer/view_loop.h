// The interactive loop of `depthcue view`: precomputes what the cue needs, cycles it at the
// display rate through a RenderContext, and maps keys, mouse and wheel to the output mode,
// the cue and the 3D cursor. The same loop runs headless (offscreen) for tests.
#pragma once

#include <cstdio>
#include <string>

#include "viewer/render_context.h"
#include "viewer/volume_scene.h"

namespace dc {

struct ViewLoopOptions {
  int quitAfterFrames = 0;         // > 0: stop after this many presented frames
  std::string screenshotPath;      // written from the last presented frame
  std::FILE* log = stderr;         // status lines (mode, cue, markers)
  std::FILE* markersOut = stdout;  // one JSON line per confirmed marker
};

// Keys: M / N next / previous output mode, C next cue, Up/Down or PageUp/PageDown or the
// wheel move the cursor in depth, the mouse moves it in x/y, Enter/Space/left click confirm
// a marker, Backspace clears them, R pauses the motion, Esc closes.
[[nodiscard]] Result<void> runViewLoop(RenderContext& ctx, VolumeScene& scene,
                                       const ViewLoopOptions& o);

}  // namespace dc
