#include "viewer/renderer_choice.h"

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;

std::string_view toString(VolumeRenderer r) {
  return toName(kVolumeRendererNames, r);
}

std::optional<VolumeRenderer> parseVolumeRenderer(std::string_view s) {
  return parseName(kVolumeRendererNames, s);
}

Result<RendererChoice> chooseRenderer(VolumeRenderer asked, const RendererSituation& where,
                                      std::string_view option) {
  if (asked == VolumeRenderer::kRaycast)
    return RendererChoice{VolumeRenderer::kRaycast, "CPU ray caster, as asked"};
  const std::string opt(option);
  if (where.technique != Technique::kPlain) {
    const std::string name(toString(where.technique));
    if (asked == VolumeRenderer::kStack)
      return badUsage(opt + " stack cannot draw the " + name +
                      " technique (the texture stack draws plain DVR, MIP, MinIP and "
                      "additive); use " +
                      opt + " raycast or auto");
    return RendererChoice{
        VolumeRenderer::kRaycast,
        "CPU ray caster: the texture stack does not draw the " + name + " technique"};
  }
  if (!where.gl) {
    if (asked == VolumeRenderer::kStack)
      return badUsage(opt + " stack needs a window or GL context to draw in");
    return RendererChoice{VolumeRenderer::kRaycast, "CPU ray caster: no GL context"};
  }
  const GlRendererInfo& gl = *where.gl;
  const std::string name = gl.renderer.empty() ? std::string("unknown") : gl.renderer;
  const bool software = where.offscreen || gl.software;
  const std::string kind = where.offscreen ? "OSMesa offscreen GL (" + name + ")"
                           : software      ? "software GL (" + name + ")"
                                           : "hardware GL (" + name + ")";
  if (asked == VolumeRenderer::kStack) {
    return RendererChoice{VolumeRenderer::kStack,
                          software ? "texture stack, forced on " + kind +
                                         ": live but slow (every eye drawn on the CPU)"
                                   : "texture stack, as asked, on " + kind};
  }
  if (software)
    return RendererChoice{VolumeRenderer::kRaycast,
                          "CPU ray caster with precomputed frames: " + kind +
                              " would draw the stack slower than the ray caster"};
  return RendererChoice{VolumeRenderer::kStack, "texture stack, live: " + kind};
}

}  // namespace dc::viewer
