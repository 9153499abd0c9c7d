#include "viewer/eye_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

namespace dc::viewer {
using namespace dc::volume;

EyeRenderer::EyeRenderer(const RayCaster& caster, const RenderSettings& settings)
    : caster_(caster), settings_(settings) {
  settings_.background.a = 1.0;  // the cursor composite assumes an opaque background
}

SampleHooks EyeRenderer::hooksFor(const Camera& camera) const {
  SampleHooks h;
  if (technique_) technique_(camera, h);
  return h;
}

Result<Image> EyeRenderer::render(const Camera& camera) const {
  auto image = caster_.render(camera, settings_, hooksFor(camera));
  if (!image || !imageTechnique_) return image;
  return imageTechnique_(camera, *image);
}

namespace {

// Opacity-weighted mean depth per pixel of a render with hooks.
Result<std::vector<float>> depthPass(const RayCaster& caster, const RenderSettings& settings,
                                     const Camera& camera, Image* colour, SampleHooks hooks) {
  const std::size_t n = static_cast<std::size_t>(camera.width) * camera.height;
  // Each pixel's ray runs on one thread, so per-pixel slots need no locking.
  std::vector<float> depthSum(n, 0.0f), weight(n, 0.0f), lastAlpha(n, 0.0f);
  hooks.composited = [&](const SampleContext& s, const glm::vec4&, const glm::vec4& acc) {
    const std::size_t i = static_cast<std::size_t>(s.py) * camera.width + s.px;
    const float w = acc.a - lastAlpha[i];  // this sample's share of the pixel's opacity
    lastAlpha[i] = acc.a;
    depthSum[i] += w * s.depth;
    weight[i] += w;
  };
  auto image = caster.render(camera, settings, hooks);
  if (!image) return std::unexpected(image.error());
  if (colour) *colour = std::move(*image);
  std::vector<float> depth(n);
  for (std::size_t i = 0; i < n; ++i) {
    depth[i] = weight[i] > 1e-4f ? depthSum[i] / weight[i] : std::numeric_limits<float>::infinity();
  }
  return depth;
}

// Bilinear upsampling over the finite samples of the 2 × 2 neighbourhood; +inf where none.
std::vector<float> upsampleDepth(const std::vector<float>& coarse, int cw, int ch, int w, int h) {
  std::vector<float> out(static_cast<std::size_t>(w) * h);
  const double sx = static_cast<double>(cw) / w, sy = static_cast<double>(ch) / h;
  for (int y = 0; y < h; ++y) {
    const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, ch - 1.0);
    const int y0 = static_cast<int>(fy), y1 = std::min(y0 + 1, ch - 1);
    const double ty = fy - y0;
    for (int x = 0; x < w; ++x) {
      const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, cw - 1.0);
      const int x0 = static_cast<int>(fx), x1 = std::min(x0 + 1, cw - 1);
      const double tx = fx - x0;
      const float z[4] = {coarse[y0 * cw + x0], coarse[y0 * cw + x1], coarse[y1 * cw + x0],
                          coarse[y1 * cw + x1]};
      const double wt[4] = {(1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty};
      double sum = 0, wsum = 0;
      for (int k = 0; k < 4; ++k) {
        if (std::isinf(z[k])) continue;
        sum += wt[k] * z[k];
        wsum += wt[k];
      }
      out[static_cast<std::size_t>(y) * w + x] =
          wsum > 1e-9 ? static_cast<float>(sum / wsum) : std::numeric_limits<float>::infinity();
    }
  }
  return out;
}

}  // namespace

Result<EyeImage> EyeRenderer::renderWithDepth(const Camera& camera, int depthScale) const {
  const auto start = std::chrono::steady_clock::now();
  EyeImage out;
  if (depthScale <= 1) {
    auto depth = depthPass(caster_, settings_, camera, &out.rgba, hooksFor(camera));
    if (!depth) return std::unexpected(depth.error());
    out.depth = std::move(*depth);
    if (imageTechnique_) {
      auto image = imageTechnique_(camera, out.rgba);
      if (!image) return std::unexpected(image.error());
      out.rgba = std::move(*image);
    }
  } else {
    auto image = render(camera);
    if (!image) return std::unexpected(image.error());
    out.rgba = std::move(*image);
    Camera coarse = camera;
    coarse.width = std::max(1, (camera.width + depthScale - 1) / depthScale);
    coarse.height = std::max(1, (camera.height + depthScale - 1) / depthScale);
    auto depth = depthPass(caster_, settings_, coarse, nullptr, hooksFor(coarse));
    if (!depth) return std::unexpected(depth.error());
    out.depth = upsampleDepth(*depth, coarse.width, coarse.height, camera.width, camera.height);
  }
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

Result<FrontLayer> castFrontLayer(const RayCaster& caster, const RenderSettings& settings,
                                  SampleHooks hooks, const Camera& camera, glm::ivec2 origin,
                                  glm::ivec2 size, double depthLimit) {
  const glm::ivec2 lo = glm::clamp(origin, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  const glm::ivec2 hi =
      glm::clamp(origin + size, glm::ivec2(0), glm::ivec2(camera.width, camera.height));
  FrontLayer layer{lo, hi - lo, depthLimit, {}, 0};
  if (layer.size.x <= 0 || layer.size.y <= 0) return layer;
  layer.accum.assign(static_cast<std::size_t>(layer.size.x) * layer.size.y, glm::vec4(0.0f));
  RenderSettings s = settings;
  // A handful of rays: threads would cost more than they save; a large cursor has enough.
  if (layer.size.x * layer.size.y < 512) s.threads = 1;
  const float limit = static_cast<float>(depthLimit);
  hooks.composited = [&](const SampleContext& c, const glm::vec4&, const glm::vec4& acc) {
    if (c.depth < limit) layer.accum[static_cast<std::size_t>(c.py) * layer.size.x + c.px] = acc;
  };
  // Rays end at the limit: nothing behind the cursor is marched.
  const glm::dmat4& proj = camera.clipFromCamera;
  const double nearDist = camera.isOrthographic() ? 0.0 : proj[3][2] / (proj[2][2] - 1.0);
  if (!camera.isOrthographic() && depthLimit <= nearDist) return layer;
  RenderStats stats;
  auto image =
      caster.render(cropCamera(camera, layer.origin, layer.size, depthLimit), s, hooks, &stats);
  if (!image) return std::unexpected(image.error());
  layer.rays = stats.rays;
  return layer;
}

Result<FrontLayer> EyeRenderer::frontLayer(const Camera& camera, glm::ivec2 origin, glm::ivec2 size,
                                           double depthLimit) const {
  return castFrontLayer(caster_, settings_, hooksFor(camera), camera, origin, size, depthLimit);
}

}  // namespace dc::viewer
