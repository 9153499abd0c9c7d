#include "volume/gl/gl_loader.h"

#include "volume/base/format.h"
#include "volume/gl/gl.h"

namespace dc::volume::gl {

Result<void> loadGl(GetProcFn getProc) {
  if (getProc == nullptr) return makeError(ErrorCode::kGl, "no GetProcAddress function given");
  const int version = gladLoadGL(getProc);
  if (version == 0) {
    return makeError(ErrorCode::kGl, "cannot load GL functions (is a GL context current?)");
  }
  const int major = GLAD_VERSION_MAJOR(version), minor = GLAD_VERSION_MINOR(version);
  if (major < 4 || (major == 4 && minor < 5)) {
    return makeError(
        ErrorCode::kGl,
        strf("the GL context is version %d.%d; DepthCue needs 4.5 core", major, minor));
  }
  return {};
}

namespace {
const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    default:
      return "GL error";
  }
}
}  // namespace

std::string takeGlError() {
  const GLenum first = glGetError();
  if (first == GL_NO_ERROR) return {};
  // A lost context keeps reporting; bound the drain.
  for (int i = 0; i < 32 && glGetError() != GL_NO_ERROR; ++i) {
  }
  return glErrorName(first);
}

Result<void> checkGl(const char* what) {
  std::string e = takeGlError();
  if (e.empty()) return {};
  return makeError(ErrorCode::kGl, std::string(what) + ": " + e);
}

}  // namespace dc::volume::gl
