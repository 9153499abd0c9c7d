// The interactive RenderContext: a GLFW window with a GL 4.5 core context, optionally with
// quad-buffer stereo (GLFW_STEREO). Where the driver offers no stereo framebuffer, as with
// Mesa, creation fails with one line naming the other output modes; without a display it
// fails saying so. Never a crash.
#pragma once

#include <memory>
#include <string>

#include "viewer/render_context.h"

namespace dc::viewer {

struct WindowOptions {
  int width = 1024;
  int height = 512;
  std::string title = "DepthCue";
  bool quadBuffer = false;
  bool vsync = true;
  bool visible = true;
};

[[nodiscard]] Result<std::unique_ptr<RenderContext>> makeWindowContext(const WindowOptions& o);

// Whether windows can be opened at all (a display is there), without opening one: callers
// check before they record anything that a window will follow.
[[nodiscard]] Result<void> checkWindowSystem();

}  // namespace dc::viewer
