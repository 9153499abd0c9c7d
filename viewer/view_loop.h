// The interactive loop of `depthcue view`: precomputes what the cue needs, cycles it at the
// display rate through a RenderContext, and maps keys, mouse and wheel to the output mode,
// the cue and the 3D cursor. One loop serves the volume scene and the X-ray scene; the same
// loop runs headless (offscreen) for tests.
#pragma once

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include "viewer/gl/render_context.h"
#include "viewer/volume_scene.h"
#include "viewer/xray_scene.h"

namespace dc::viewer {

class LoopScene;

// A scripted input event for headless runs (`depthcue view --input FILE`): delivered through
// the same handlers as the window's events, before frame `frame` is drawn.
struct ScriptedInput {
  int frame = 0;
  enum class Kind { kKey, kMouseMove, kClick, kScroll } kind = Kind::kKey;
  Key key = Key::kOther;
  bool shift = false;   // a key name written shift+NAME
  double x = 0, y = 0;  // window pixels (mouse), or dy (scroll, in x)
};

struct ViewLoopOptions {
  int quitAfterFrames = 0;         // > 0: stop after this many presented frames
  std::string screenshotPath;      // written from the last presented frame
  std::FILE* log = stderr;         // status lines (mode, cue, markers)
  std::FILE* markersOut = stdout;  // one JSON line per confirmed marker
  std::vector<ScriptedInput> script;
  std::vector<glm::dvec3> markers;  // world points shown as markers from the start
};

// Keys: M / N next / previous output mode, C next cue, Up/Down or PageUp/PageDown or the
// wheel move the cursor in depth, the mouse moves it in x/y, Enter/Space/left click confirm
// a marker, Backspace clears them, R pauses the motion, Left/Right turn the volume about the
// vertical axis by 5° (Shift: about the horizontal axis; the ray caster's frames are made
// again, the texture stack draws the turn live), Esc closes; with a region or probe,
// F and the placing keys of viewer/focus_keys.h (the window title lists them).
[[nodiscard]] Result<void> runViewLoop(RenderContext& ctx, VolumeScene& scene,
                                       const ViewLoopOptions& o);

// Any loop scene (the live texture stack's: viewer/stack_loop_scene.h) in the same loop, the
// cursor starting at `cursorStart` (world coordinates of the scene).
[[nodiscard]] Result<void> runViewLoop(RenderContext& ctx, LoopScene& scene,
                                       const glm::dvec3& cursorStart, const ViewLoopOptions& o);

// The X-ray scene in the same loop. The C key asks `remake` for the scene of the next cue
// (radiographs are synthesised per cue); without it, C does nothing. The cursor starts at
// `cursorStart` (world coordinates of the scene).
using XraySceneMaker = std::function<Result<std::unique_ptr<XrayScene>>(Cue)>;
[[nodiscard]] Result<void> runViewLoop(RenderContext& ctx, std::unique_ptr<XrayScene> scene,
                                       const glm::dvec3& cursorStart, const XraySceneMaker& remake,
                                       const ViewLoopOptions& o);

// Reads a scripted input file: one event a line, `FRAME key NAME`, `FRAME move X Y`,
// `FRAME click`, `FRAME scroll DY`; '#' starts a comment. Key names: up, down, pageup,
// pagedown, enter, space, backspace, m, n, c, r, escape, left, right (shift+left,
// shift+right), and the focus keys f, i, j, k, l, u, o, x, y, z (shift+x, shift+y,
// shift+z), minus, equal. Ranges: FRAME 0..1e8, not
// decreasing; X and Y -65536..65536; DY -1e4..1e4. Errors name the file and line.
[[nodiscard]] Result<std::vector<ScriptedInput>> loadScriptedInput(const std::string& path);

}  // namespace dc::viewer
