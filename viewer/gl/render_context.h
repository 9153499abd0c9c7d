// One small interface over the two places the viewer draws: a GLFW window (interactive) and
// the OSMesa offscreen framebuffer (headless: tests, image export, benchmarks). The scene and
// presenter code issue the same GL calls into either.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::viewer {

// The keys the viewer and the study act on; a window context translates its own codes into
// these (any other key is kOther).
enum class Key {
  kOther,
  kEnter,
  kSpace,
  kBackspace,
  kEscape,
  kUp,
  kDown,
  kPageUp,
  kPageDown,
  kC,
  kM,
  kN,
  kR,
  // Placing the region or probe (viewer/focus_keys.h).
  kF,
  kI,
  kJ,
  kK,
  kL,
  kU,
  kO,
  kX,
  kY,
  kZ,
  kMinus,
  kEqual,
  // Turning the scene (view): about the vertical axis, with Shift the horizontal one.
  kLeft,
  kRight,
};

struct KeyMods {
  bool shift = false;
};

enum class MouseButton { kLeft, kRight, kMiddle, kOther };

// Input events of a window, in window pixels (top-left origin).
struct InputHandlers {
  std::function<void(Key key, KeyMods mods)> key;  // on press and repeat
  std::function<void(double x, double y)> mouseMove;
  std::function<void(MouseButton button, double x, double y)> mouseDown;  // on press
  std::function<void(double dy)> scroll;
  std::function<void(unsigned codepoint)> text;  // typed characters (Unicode), for text boxes
};

class RenderContext {
 public:
  virtual ~RenderContext() = default;

  [[nodiscard]] virtual Result<void> makeCurrent() = 0;
  // Framebuffer size in pixels.
  [[nodiscard]] virtual int width() const = 0;
  [[nodiscard]] virtual int height() const = 0;
  // Whether GL_BACK_LEFT / GL_BACK_RIGHT exist (quad-buffer stereo).
  [[nodiscard]] virtual bool hasQuadBuffer() const = 0;
  // Shows the frame drawn so far (a window swaps; offscreen waits for GL to finish).
  [[nodiscard]] virtual Result<void> present() = 0;
  // The drawn frame as RGBA floats, row 0 at the top (call before present() for a window).
  [[nodiscard]] virtual volume::Image readPixels() = 0;
  // Windows: handle pending events; false once the user asked to close. Offscreen: true.
  virtual bool pollEvents() { return true; }
  virtual void setInputHandlers(InputHandlers) {}
  virtual void setTitle(const std::string&) {}
  // Windows: asks for a new framebuffer size and waits briefly for it; false if not given.
  [[nodiscard]] virtual bool resize(int width, int height) {
    return width == this->width() && height == this->height();
  }
  [[nodiscard]] virtual std::string description() const = 0;
};

// The headless context over volume/gl's OSMesa framebuffer.
[[nodiscard]] Result<std::unique_ptr<RenderContext>> makeOffscreenContext(int width, int height);

}  // namespace dc::viewer
