// Libraries loaded at run time (dlopen), so that a command pays for a heavy library only
// when it uses it: OpenImageIO through the image module, OSMesa for offscreen GL.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "volume/base/result.h"

namespace dc::volume {

// The first of candidates (names or paths as dlopen takes them) that loads, with every
// symbol bound now; never unloaded. The error names what and each candidate tried.
[[nodiscard]] Result<void*> loadLibrary(std::span<const std::string> candidates,
                                        std::string_view what);
// A symbol of a loaded library; the error names the library.
[[nodiscard]] Result<void*> librarySymbol(void* library, const char* name, std::string_view what);

// Where one of DepthCue's own modules may be: $DEPTHCUE_MODULE_DIR, the build's modules
// folder, then modules/ beside the running executable.
[[nodiscard]] std::vector<std::string> moduleCandidates(std::string_view file);

}  // namespace dc::volume
