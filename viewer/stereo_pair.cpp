#include "viewer/stereo_pair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "viewer/stereo_compose.h"

namespace dc::viewer {
using namespace dc::volume;

std::string_view toString(PairStrategy s) {
  return toName(kPairStrategyNames, s);
}

std::optional<PairStrategy> parsePairStrategy(std::string_view s) {
  return parseName(kPairStrategyNames, s);
}

namespace {

// Columns [x0, x0 + width) of an image.
Image cropColumns(const Image& image, int x0, int width) {
  Image out(width, image.height, image.channels);
  const std::size_t c = image.channels;
  for (int y = 0; y < image.height; ++y) {
    const float* s = &image.pixels[(static_cast<std::size_t>(y) * image.width + x0) * c];
    std::copy(s, s + width * c, &out.pixels[static_cast<std::size_t>(y) * width * c]);
  }
  return out;
}

}  // namespace

Result<Image> renderEye(const EyeRenderer& renderer, const StereoRig& rig, Eye eye) {
  const Camera cam = rig.renderCamera(eye);
  auto image = renderer.render(cam);
  if (!image) return image;
  const int width = rig.params().viewport.widthPx;
  // On-axis: the pan of seed 004 eq. 17 cuts the eye's image out of the widened render.
  if (cam.width != width) return cropColumns(*image, rig.renderMarginPixels(eye), width);
  return image;
}

Image warpLeftToRight(const EyeImage& left, const StereoRig& rig, std::int64_t* patched) {
  const Image& src = left.rgba;
  const int w = src.width, h = src.height, c = src.channels;
  const double d = rig.params().viewingDistanceMm, t = rig.eyeSeparationMm();
  const double ppm = rig.params().viewport.pixelsPerMm();
  const bool onAxis = rig.params().model == CameraModel::kOnAxis;
  // Camera-image disparity (right − left, pixels) of a point at camera depth D: off-axis
  // eq. 15, t·(D − d)/D; on-axis cameras before their pans, −t·d/D.
  auto disparity = [&](double depth) {
    return (onAxis ? -t * d / depth : t * (depth - d) / depth) * ppm;
  };
  const float bg[4] = {src.pixels[0], src.pixels[1 % c], src.pixels[2 % c], 1.0f};
  Image out(w, h, c);
  std::vector<float> zbuf(w);
  std::int64_t holes = 0;
  std::vector<double> shift(w);
  for (int y = 0; y < h; ++y) {
    std::fill(zbuf.begin(), zbuf.end(), std::numeric_limits<float>::quiet_NaN());
    const float* depth = &left.depth[static_cast<std::size_t>(y) * w];
    for (int x = 0; x < w; ++x) shift[x] = std::isinf(depth[x]) ? 0.0 : disparity(depth[x]);
    // Visible pixels first: each source pixel [x, x + 1) maps to [x + s(x), x + 1 + s(x + 1)]
    // where its right neighbour continues the same surface, so stretched rows have no cracks.
    for (int x = 0; x < w; ++x) {
      const float z = depth[x];
      if (std::isinf(z)) continue;
      const double e0 = x + shift[x];
      double e1 = x + 1 + shift[x];
      if (x + 1 < w && !std::isinf(depth[x + 1]) && std::abs(shift[x + 1] - shift[x]) < 2.0) {
        e1 = std::max(e1, x + 1 + shift[x + 1]);
      }
      const int t0 = std::max(0, static_cast<int>(std::ceil(e0 - 0.5)));
      const int t1 = std::min(w - 1, static_cast<int>(std::ceil(e1 - 0.5)) - 1);
      for (int tx = t0; tx <= t1; ++tx) {
        if (!std::isnan(zbuf[tx]) && zbuf[tx] <= z) continue;
        zbuf[tx] = z;
        for (int k = 0; k < c; ++k) out.at(tx, y, k) = src.at(x, y, k);
      }
    }
    // Empty rays (the background at zero disparity) only where nothing visible landed.
    const double bgShift = disparity(d);
    for (int x = 0; x < w; ++x) {
      if (!std::isinf(depth[x])) continue;
      const int tx = static_cast<int>(std::floor(x + 0.5 + bgShift));
      if (tx < 0 || tx >= w || !std::isnan(zbuf[tx])) continue;
      zbuf[tx] = std::numeric_limits<float>::infinity();
      for (int k = 0; k < c; ++k) out.at(tx, y, k) = src.at(x, y, k);
    }
    // Patch: a hole takes the farther of its nearest filled neighbours (disocclusions show
    // what lies behind), the background where the row has none.
    for (int x = 0; x < w; ++x) {
      if (!std::isnan(zbuf[x])) continue;
      ++holes;
      int l = x - 1, r = x + 1;
      while (l >= 0 && std::isnan(zbuf[l])) --l;
      while (r < w && std::isnan(zbuf[r])) ++r;
      int from = -1;
      if (l >= 0 && r < w)
        from = zbuf[l] >= zbuf[r] ? l : r;
      else if (l >= 0)
        from = l;
      else if (r < w)
        from = r;
      for (int k = 0; k < c; ++k) out.at(x, y, k) = from >= 0 ? out.at(from, y, k) : bg[k];
    }
  }
  if (patched) *patched = holes;
  return out;
}

Result<StereoPair> renderStereoPair(const EyeRenderer& renderer, const StereoRig& rig,
                                    PairStrategy strategy, int depthScale) {
  const auto start = std::chrono::steady_clock::now();
  StereoPair pair;
  // The warp works on off-axis images (on-axis ones would need the widened render too).
  if (strategy == PairStrategy::kExact || rig.params().model != CameraModel::kOffAxis) {
    auto l = renderEye(renderer, rig, Eye::kLeft);
    if (!l) return std::unexpected(l.error());
    auto r = renderEye(renderer, rig, Eye::kRight);
    if (!r) return std::unexpected(r.error());
    pair.left = std::move(*l);
    pair.right = std::move(*r);
  } else {
    auto l = renderer.renderWithDepth(rig.eyeCamera(Eye::kLeft), depthScale);
    if (!l) return std::unexpected(l.error());
    Image right = warpLeftToRight(*l, rig, &pair.patchedPixels);
    pair.left = std::move(l->rgba);
    pair.right = std::move(right);
  }
  pair.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return pair;
}

}  // namespace dc::viewer
