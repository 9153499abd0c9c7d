#include "viewer/gl/glfw_window_context.h"

// glad before GLFW so that GLFW does not pull in <GL/gl.h>.
#include "volume/gl/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "volume/gl/gl_loader.h"
#include "volume/gl/read_back.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

std::string& lastGlfwError() {
  static std::string error;
  return error;
}

void onGlfwError(int, const char* description) {
  lastGlfwError() = description;
}

// GLFW for the whole process: initialised on the first success, terminated once at exit (after
// main returns), so that windows can be closed and opened again without tearing GLFW down.
class GlfwLibrary {
 public:
  static Result<void> acquire() {
    static GlfwLibrary library;
    if (library.initialised_) return {};
    glfwSetErrorCallback(onGlfwError);
    lastGlfwError().clear();
    // A missing display is the user's set-up, not a fault: exit status 2, one line. A later
    // call tries again.
    if (glfwInit() != GLFW_TRUE) {
      return badUsage("cannot open a window (" + lastGlfwError() +
                      "); without a display use `depthcue render --stereo` or --headless");
    }
    library.initialised_ = true;
    return {};
  }
  GlfwLibrary(const GlfwLibrary&) = delete;
  GlfwLibrary& operator=(const GlfwLibrary&) = delete;

 private:
  GlfwLibrary() = default;
  ~GlfwLibrary() {
    if (initialised_) glfwTerminate();
  }
  bool initialised_ = false;
};

class GlfwWindowContext final : public RenderContext {
 public:
  explicit GlfwWindowContext(GLFWwindow* w) : window_(w) {
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* win, int key, int, int action, int mods) {
      auto* self = static_cast<GlfwWindowContext*>(glfwGetWindowUserPointer(win));
      if (action != GLFW_RELEASE && self->input_.key)
        self->input_.key(keyFromGlfw(key), KeyMods{(mods & GLFW_MOD_SHIFT) != 0});
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* win, double x, double y) {
      auto* self = static_cast<GlfwWindowContext*>(glfwGetWindowUserPointer(win));
      if (self->input_.mouseMove) self->input_.mouseMove(x, y);
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* win, int button, int action, int) {
      auto* self = static_cast<GlfwWindowContext*>(glfwGetWindowUserPointer(win));
      double x = 0, y = 0;
      glfwGetCursorPos(win, &x, &y);
      if (action == GLFW_PRESS && self->input_.mouseDown)
        self->input_.mouseDown(mouseButtonFromGlfw(button), x, y);
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* win, double, double dy) {
      auto* self = static_cast<GlfwWindowContext*>(glfwGetWindowUserPointer(win));
      if (self->input_.scroll) self->input_.scroll(dy);
    });
    glfwSetCharCallback(window_, [](GLFWwindow* win, unsigned codepoint) {
      auto* self = static_cast<GlfwWindowContext*>(glfwGetWindowUserPointer(win));
      if (self->input_.text) self->input_.text(codepoint);
    });
  }
  ~GlfwWindowContext() override { glfwDestroyWindow(window_); }

  Result<void> makeCurrent() override {
    glfwMakeContextCurrent(window_);
    return {};
  }
  int width() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return w;
  }
  int height() const override {
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return h;
  }
  bool hasQuadBuffer() const override {
    GLboolean stereo = GL_FALSE;
    glGetBooleanv(GL_STEREO, &stereo);
    return stereo == GL_TRUE;
  }
  Result<void> present() override {
    glfwSwapBuffers(window_);
    return {};
  }
  Image readPixels() override {
    glReadBuffer(GL_BACK);
    return gl::readColour(0, width(), height());
  }
  bool pollEvents() override {
    glfwPollEvents();
    return !glfwWindowShouldClose(window_);
  }
  void setInputHandlers(InputHandlers h) override { input_ = std::move(h); }
  void setTitle(const std::string& title) override { glfwSetWindowTitle(window_, title.c_str()); }
  bool resize(int w, int h) override {
    if (w == width() && h == height()) return true;
    glfwSetWindowSize(window_, w, h);
    for (int i = 0; i < 50 && (w != width() || h != height()); ++i) glfwWaitEventsTimeout(0.01);
    return w == width() && h == height();
  }
  std::string description() const override {
    const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    return std::string("GLFW window: ") + (r ? r : "?");
  }

 private:
  GLFWwindow* window_;
  InputHandlers input_;
};

}  // namespace

Key keyFromGlfw(int glfwKey) {
  switch (glfwKey) {
    case GLFW_KEY_ENTER:
    case GLFW_KEY_KP_ENTER:
      return Key::kEnter;
    case GLFW_KEY_SPACE:
      return Key::kSpace;
    case GLFW_KEY_BACKSPACE:
      return Key::kBackspace;
    case GLFW_KEY_ESCAPE:
      return Key::kEscape;
    case GLFW_KEY_UP:
      return Key::kUp;
    case GLFW_KEY_LEFT:
      return Key::kLeft;
    case GLFW_KEY_RIGHT:
      return Key::kRight;
    case GLFW_KEY_DOWN:
      return Key::kDown;
    case GLFW_KEY_PAGE_UP:
      return Key::kPageUp;
    case GLFW_KEY_PAGE_DOWN:
      return Key::kPageDown;
    case GLFW_KEY_C:
      return Key::kC;
    case GLFW_KEY_M:
      return Key::kM;
    case GLFW_KEY_N:
      return Key::kN;
    case GLFW_KEY_R:
      return Key::kR;
    case GLFW_KEY_F:
      return Key::kF;
    case GLFW_KEY_I:
      return Key::kI;
    case GLFW_KEY_J:
      return Key::kJ;
    case GLFW_KEY_K:
      return Key::kK;
    case GLFW_KEY_L:
      return Key::kL;
    case GLFW_KEY_U:
      return Key::kU;
    case GLFW_KEY_O:
      return Key::kO;
    case GLFW_KEY_X:
      return Key::kX;
    case GLFW_KEY_Y:
      return Key::kY;
    case GLFW_KEY_Z:
      return Key::kZ;
    case GLFW_KEY_MINUS:
    case GLFW_KEY_KP_SUBTRACT:
      return Key::kMinus;
    case GLFW_KEY_EQUAL:
    case GLFW_KEY_KP_ADD:
      return Key::kEqual;
    default:
      return Key::kOther;
  }
}

MouseButton mouseButtonFromGlfw(int glfwButton) {
  switch (glfwButton) {
    case GLFW_MOUSE_BUTTON_LEFT:
      return MouseButton::kLeft;
    case GLFW_MOUSE_BUTTON_RIGHT:
      return MouseButton::kRight;
    case GLFW_MOUSE_BUTTON_MIDDLE:
      return MouseButton::kMiddle;
    default:
      return MouseButton::kOther;
  }
}

Result<void> checkWindowSystem() {
  return GlfwLibrary::acquire();
}

Result<void> checkQuadBufferStereo(const std::string& otherModes) {
  WindowOptions o;
  o.width = o.height = 16;
  o.title = "DepthCue stereo check";
  o.quadBuffer = true;
  o.vsync = false;
  o.visible = false;
  o.otherModes = otherModes;
  auto ctx = makeWindowContext(o);
  if (!ctx) return std::unexpected(ctx.error());
  return {};
}

Result<MonitorInfo> monitorInfo(int index) {
  int count = 0;
  GLFWmonitor** monitors = glfwGetMonitors(&count);
  if (index < 0 || index >= count || monitors == nullptr)
    return badUsage("no monitor " + std::to_string(index) + ": this display has " +
                    std::to_string(count) + " (numbered from 0)");
  MonitorInfo m;
  if (const GLFWvidmode* mode = glfwGetVideoMode(monitors[index])) {
    m.widthPx = mode->width;
    m.heightPx = mode->height;
  }
  glfwGetMonitorPhysicalSize(monitors[index], &m.widthMm, &m.heightMm);
  if (const char* name = glfwGetMonitorName(monitors[index])) m.name = name;
  return m;
}

Result<std::unique_ptr<RenderContext>> makeWindowContext(const WindowOptions& o) {
  if (auto ok = GlfwLibrary::acquire(); !ok) return std::unexpected(ok.error());
  GLFWmonitor* monitor = nullptr;
  int width = o.width, height = o.height;
  if (o.fullscreen) {
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    if (o.monitor < 0 || o.monitor >= count || monitors == nullptr) {
      return badUsage("no monitor " + std::to_string(o.monitor) + ": this display has " +
                      std::to_string(count) + " (numbered from 0)");
    }
    monitor = monitors[o.monitor];
    if (const GLFWvidmode* mode = glfwGetVideoMode(monitor)) {
      width = mode->width;
      height = mode->height;
    }
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_STEREO, o.quadBuffer ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_VISIBLE, o.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  lastGlfwError().clear();
  GLFWwindow* w = glfwCreateWindow(width, height, o.title.c_str(), monitor, nullptr);
  if (w == nullptr) {
    const std::string why = lastGlfwError();
    if (o.quadBuffer) {
      return badUsage("quad-buffer stereo (GL_STEREO) is not offered by this driver (" + why +
                      "); choose another output mode: " + o.otherModes);
    }
    return makeError(ErrorCode::kGl, "cannot create a GL 4.5 core window: " + why);
  }
  glfwMakeContextCurrent(w);
  auto ctx = std::make_unique<GlfwWindowContext>(w);
  if (auto ok = gl::loadGl(reinterpret_cast<gl::GetProcFn>(glfwGetProcAddress)); !ok) {
    return std::unexpected(ok.error());
  }
  glfwSwapInterval(o.vsync ? 1 : 0);
  if (o.quadBuffer && !ctx->hasQuadBuffer()) {
    return badUsage(
        "quad-buffer stereo (GL_STEREO) is not offered by this driver; choose "
        "another output mode: " +
        o.otherModes);
  }
  return ctx;
}

}  // namespace dc::viewer
