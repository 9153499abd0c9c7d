#include "viewer/gl/gl_renderer_info.h"

#include <algorithm>
#include <array>
#include <cctype>

#include "volume/gl/gl.h"

namespace dc::viewer {

bool isSoftwareGl(std::string_view renderer, std::string_view vendor) {
  std::string text(renderer);
  text += ' ';
  text += vendor;
  std::ranges::transform(text, text.begin(),
                         [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  static constexpr std::array<std::string_view, 5> kSoftware = {
      "llvmpipe", "softpipe", "swrast", "software rasterizer", "swiftshader"};
  return std::ranges::any_of(kSoftware,
                             [&](std::string_view s) { return text.find(s) != std::string::npos; });
}

GlRendererInfo currentGlRenderer() {
  auto text = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s != nullptr ? s : "");
  };
  GlRendererInfo info{text(GL_RENDERER), text(GL_VENDOR), false};
  info.software = info.renderer.empty() || isSoftwareGl(info.renderer, info.vendor);
  return info;
}

}  // namespace dc::viewer
