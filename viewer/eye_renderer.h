// Renders one eye of a volume scene with the CPU ray caster, optionally with what the stereo
// viewer needs besides colour: a representative depth per pixel (for sharing work between
// the eyes) and the accumulation in front of a given depth over a small window (so the 3D
// cursor is composited into the volume without re-rendering it).
#pragma once

#include <functional>

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/image.h"
#include "volume/pixel_window.h"  // cropCamera
#include "volume/raycaster.h"
#include "volume/render_settings.h"

namespace dc::viewer {

struct EyeImage {
  volume::Image rgba;  // straight RGBA over an opaque background
  // Opacity-weighted mean camera depth per pixel (row-major); +inf where nothing is visible.
  std::vector<float> depth;
  double milliseconds = 0;
};

// What lies in front of a depth for every pixel of a window of an eye image: premultiplied
// colour and opacity accumulated by the ray caster's own samples up to that depth.
struct FrontLayer {
  glm::ivec2 origin{0};
  glm::ivec2 size{0};
  double depthLimit = 0;
  std::vector<glm::vec4> accum;  // row-major, size.x · size.y
  std::int64_t rays = 0;         // rays the ray caster cast for it
};

// The accumulation in front of camera depth `depthLimit` over a window (clamped to the
// image) with `hooks` on every sample: only the window's rays are cast, each ends at the limit.
[[nodiscard]] Result<FrontLayer> castFrontLayer(const volume::RayCaster& caster,
                                                const volume::RenderSettings& settings,
                                                volume::SampleHooks hooks,
                                                const volume::Camera& camera, glm::ivec2 origin,
                                                glm::ivec2 size, double depthLimit);

class EyeRenderer {
 public:
  // The caster (and the volume behind it) must outlive the renderer.
  EyeRenderer(const volume::RayCaster& caster, const volume::RenderSettings& settings);

  [[nodiscard]] Result<volume::Image> render(const volume::Camera& camera) const;
  // depthScale > 1: colour at full resolution on the fast path, depth from a pass at
  // 1/depthScale resolution (its rays through the same frustum), upsampled bilinearly over
  // the finite neighbours; 1: depth from every pixel's own samples (slower: per-sample hooks).
  [[nodiscard]] Result<EyeImage> renderWithDepth(const volume::Camera& camera,
                                                 int depthScale = 1) const;
  // The accumulation in front of camera depth `depthLimit` over a window (clamped to the
  // image); cheap: only the window's rays are cast (FrontLayer::rays counts them).
  [[nodiscard]] Result<FrontLayer> frontLayer(const volume::Camera& camera, glm::ivec2 origin,
                                              glm::ivec2 size, double depthLimit) const;
  [[nodiscard]] const volume::RenderSettings& settings() const { return settings_; }
  // A focus+context technique (seed 000): sets classification hooks for each camera it renders
  // (every eye, depth pass and front layer), so the region's axis follows that camera's eye.
  using TechniqueHooks = std::function<void(const volume::Camera&, volume::SampleHooks&)>;
  void setTechnique(TechniqueHooks technique) { technique_ = std::move(technique); }
  // A technique that remakes a camera's whole colour image from its plain render (seed 003's
  // visibility guidance): applied to every eye image render and renderWithDepth make.
  using ImageTechnique =
      std::function<Result<volume::Image>(const volume::Camera&, const volume::Image& plain)>;
  void setImageTechnique(ImageTechnique technique) { imageTechnique_ = std::move(technique); }

 private:
  [[nodiscard]] volume::SampleHooks hooksFor(const volume::Camera& camera) const;

  const volume::RayCaster& caster_;
  volume::RenderSettings settings_;
  TechniqueHooks technique_;
  ImageTechnique imageTechnique_;
};

}  // namespace dc::viewer
