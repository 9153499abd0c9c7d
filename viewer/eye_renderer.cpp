#include "viewer/eye_renderer.h"

#include <algorithm>
#include <chrono>
#include <limits>

namespace dc {

Camera cropCamera(const Camera& full, glm::ivec2 origin, glm::ivec2 size) {
  // The window's edges in normalised device coordinates, mapped to [−1, 1] in clip space.
  const double xl = 2.0 * origin.x / full.width - 1.0;
  const double xr = 2.0 * (origin.x + size.x) / full.width - 1.0;
  const double yt = 1.0 - 2.0 * origin.y / full.height;
  const double yb = 1.0 - 2.0 * (origin.y + size.y) / full.height;
  glm::dmat4 windowFromClip(1.0);
  windowFromClip[0][0] = 2.0 / (xr - xl);
  windowFromClip[3][0] = -(xr + xl) / (xr - xl);
  windowFromClip[1][1] = 2.0 / (yt - yb);
  windowFromClip[3][1] = -(yt + yb) / (yt - yb);
  Camera c = full;
  c.width = size.x;
  c.height = size.y;
  c.clipFromCamera = windowFromClip * full.clipFromCamera;
  return c;
}

EyeRenderer::EyeRenderer(const RayCaster& caster, const RenderSettings& settings)
    : caster_(caster), settings_(settings) {
  settings_.background.a = 1.0;  // the cursor composite assumes an opaque background
}

Result<Image> EyeRenderer::render(const Camera& camera) const {
  return caster_.render(camera, settings_);
}

Result<EyeImage> EyeRenderer::renderWithDepth(const Camera& camera) const {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = static_cast<std::size_t>(camera.width) * camera.height;
  // Each pixel's ray runs on one thread, so per-pixel slots need no locking.
  std::vector<float> depthSum(n, 0.0f), weight(n, 0.0f), lastAlpha(n, 0.0f);
  SampleHooks hooks;
  hooks.composited = [&](const SampleContext& s, const glm::vec4&, const glm::vec4& acc) {
    const std::size_t i = static_cast<std::size_t>(s.py) * camera.width + s.px;
    const float w = acc.a - lastAlpha[i];  // this sample's share of the pixel's opacity
    lastAlpha[i] = acc.a;
    depthSum[i] += w * s.depth;
    weight[i] += w;
  };
  auto image = caster_.render(camera, settings_, hooks);
  if (!image) return std::unexpected(image.error());
  EyeImage out{std::move(*image), std::vector<float>(n), 0};
  for (std::size_t i = 0; i < n; ++i) {
    out.depth[i] =
        weight[i] > 1e-4f ? depthSum[i] / weight[i] : std::numeric_limits<float>::infinity();
  }
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<FrontLayer> EyeRenderer::frontLayer(const Camera& camera, glm::ivec2 origin, glm::ivec2 size,
                                           double depthLimit) const {
  const glm::ivec2 lo = glm::clamp(origin, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  const glm::ivec2 hi =
      glm::clamp(origin + size, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  FrontLayer layer{lo, hi - lo, depthLimit, {}, 0};
  if (layer.size.x <= 0 || layer.size.y <= 0) return layer;
  layer.accum.assign(static_cast<std::size_t>(layer.size.x) * layer.size.y, glm::vec4(0.0f));
  RenderSettings s = settings_;
  s.threads = 1;  // a handful of rays: threads would cost more than they save
  const float limit = static_cast<float>(depthLimit);
  SampleHooks hooks;
  hooks.composited = [&](const SampleContext& c, const glm::vec4&, const glm::vec4& acc) {
    if (c.depth < limit) layer.accum[static_cast<std::size_t>(c.py) * layer.size.x + c.px] = acc;
  };
  RenderStats stats;
  auto image = caster_.render(cropCamera(camera, layer.origin, layer.size), s, hooks, &stats);
  if (!image) return std::unexpected(image.error());
  layer.rays = stats.rays;
  return layer;
}

}  // namespace dc
