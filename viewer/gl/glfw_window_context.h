// The interactive RenderContext: a GLFW window with a GL 4.5 core context, optionally with
// quad-buffer stereo (GLFW_STEREO). Where the driver offers no stereo framebuffer, as with
// Mesa, creation fails with one line naming the other output modes; without a display it
// fails saying so. Never a crash.
#pragma once

#include <memory>
#include <string>

#include "viewer/gl/render_context.h"

namespace dc::viewer {

struct WindowOptions {
  int width = 1024;
  int height = 512;
  std::string title = "DepthCue";
  bool quadBuffer = false;
  bool vsync = true;
  bool visible = true;
  // Named in the error when the driver refuses quad-buffer stereo (the caller's output modes).
  std::string otherModes;
  int monitor = 0;          // the monitor a full-screen window covers (glfwGetMonitors order)
  bool fullscreen = false;  // at that monitor's current video mode
};

// A monitor as GLFW reports it; the physical size is 0 where the system does not know it.
struct MonitorInfo {
  int widthPx = 0, heightPx = 0;
  int widthMm = 0, heightMm = 0;
  std::string name;
};
// The monitor at `index` (needs GLFW initialised: call with a window open); fails naming how
// many monitors there are.
[[nodiscard]] Result<MonitorInfo> monitorInfo(int index);

[[nodiscard]] Result<std::unique_ptr<RenderContext>> makeWindowContext(const WindowOptions& o);

// Whether windows can be opened at all (a display is there), without opening one: callers
// check before they record anything that a window will follow. GLFW is initialised once per
// process, on the first success here or in makeWindowContext, and terminated at exit.
[[nodiscard]] Result<void> checkWindowSystem();
// Whether this display offers quad-buffer stereo (GL_STEREO): a hidden window asks for it and
// is closed again. The error names `otherModes` as the choices left.
[[nodiscard]] Result<void> checkQuadBufferStereo(const std::string& otherModes);

// GLFW's key and mouse-button codes as the interface's (Key::kOther, MouseButton::kOther for
// those the viewer does not use).
[[nodiscard]] Key keyFromGlfw(int glfwKey);
[[nodiscard]] MouseButton mouseButtonFromGlfw(int glfwButton);

}  // namespace dc::viewer
