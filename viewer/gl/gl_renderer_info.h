// Which OpenGL implementation the current context runs on: what `--renderer auto` decides from.
#pragma once

#include <string>
#include <string_view>

namespace dc::viewer {

struct GlRendererInfo {
  std::string renderer;  // GL_RENDERER
  std::string vendor;    // GL_VENDOR
  bool software = false;
};

// Mesa's CPU rasterisers (llvmpipe, softpipe, swrast) and other software GL by their names.
[[nodiscard]] bool isSoftwareGl(std::string_view renderer, std::string_view vendor);
// The current context's GL_RENDERER and GL_VENDOR (empty strings: no context current).
[[nodiscard]] GlRendererInfo currentGlRenderer();

}  // namespace dc::viewer
