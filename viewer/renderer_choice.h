// `--renderer auto|raycast|stack` (and the protocol's volume-system "renderer"): which volume
// renderer a scene is drawn with. The texture stack (seed 004 §5.2.3) draws each eye live every
// display frame on hardware GL; the CPU ray caster precomputes the motion cue's frames. auto
// takes the stack on hardware GL and the ray caster on software GL (llvmpipe, softpipe,
// swrast, OSMesa), and the ray caster for what the stack cannot draw.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "viewer/gl/gl_renderer_info.h"
#include "volume/base/enum_names.h"
#include "volume/base/result.h"
#include "volume/focus_context.h"

namespace dc::viewer {

enum class VolumeRenderer { kAuto, kRaycast, kStack };
inline constexpr EnumNames<VolumeRenderer, 3> kVolumeRendererNames{{
    {VolumeRenderer::kAuto, "auto"},
    {VolumeRenderer::kRaycast, "raycast"},
    {VolumeRenderer::kStack, "stack"},
}};
[[nodiscard]] std::string_view toString(VolumeRenderer r);
[[nodiscard]] std::optional<VolumeRenderer> parseVolumeRenderer(std::string_view s);

// What the renderer decision sees: the GL implementation (none: no window or context), whether
// it is an OSMesa offscreen context, and the scene's technique.
struct RendererSituation {
  std::optional<GlRendererInfo> gl;
  bool offscreen = false;
  volume::Technique technique = volume::Technique::kPlain;
};

struct RendererChoice {
  VolumeRenderer renderer = VolumeRenderer::kRaycast;  // kRaycast or kStack
  std::string why;                                     // one line for the log
};

// A forced stack with a technique it cannot draw or without a GL context is refused (bad
// usage, naming `option`); auto falls back to the ray caster and says why.
[[nodiscard]] Result<RendererChoice> chooseRenderer(VolumeRenderer asked,
                                                    const RendererSituation& where,
                                                    std::string_view option = "--renderer");

}  // namespace dc::viewer
