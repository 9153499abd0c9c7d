// Loading GL functions through the current context's own GetProcAddress.
#pragma once

#include <string>

#include "volume/base/result.h"

namespace dc::volume::gl {

using ProcFn = void (*)();
using GetProcFn = ProcFn (*)(const char* name);

// Resolves the GL 4.5 core functions of the context current on this thread: pass
// OSMesaGetProcAddress for the offscreen context, glfwGetProcAddress for a window. The pointers
// are process-wide, so every context loaded this way must come from the same implementation.
// Fails (kGl) when nothing is current or the context is older than 4.5.
[[nodiscard]] Result<void> loadGl(GetProcFn getProc);

// "GL_INVALID_ENUM" etc. for the first pending glGetError; empty when there is none. Drains
// the error queue so that later checks see only their own errors.
[[nodiscard]] std::string takeGlError();
// kGl error "<what>: GL_..." when GL has a pending error.
[[nodiscard]] Result<void> checkGl(const char* what);

}  // namespace dc::volume::gl
