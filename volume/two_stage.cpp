#include "volume/two_stage.h"

#include <algorithm>
#include <atomic>
#include <chrono>

#include "volume/base/format.h"
#include "volume/base/parallel_for.h"

namespace dc::volume {
namespace {

// Premultiplied RGBA over the background, as the ray caster writes its pixels.
void writeOver(const glm::vec4& acc, const glm::dvec4& bg, float* out) {
  const double a = acc.a + (1.0 - acc.a) * bg.a;
  const glm::dvec3 p = glm::dvec3(acc) + (1.0 - acc.a) * bg.a * glm::dvec3(bg);
  const glm::dvec3 rgb = a > 0.0 ? p / a : glm::dvec3(0.0);
  out[0] = static_cast<float>(rgb.r);
  out[1] = static_cast<float>(rgb.g);
  out[2] = static_cast<float>(rgb.b);
  out[3] = static_cast<float>(a);
}

RenderSettings wholeRays(RenderSettings s) {
  s.terminationOpacity = 1.0;
  s.mode = CompositeMode::kDvr;
  return s;
}

}  // namespace

std::int64_t storedPositions(std::int64_t count, int n) {
  return count > 0 ? (count + n - 1) / n + 1 : 0;
}

std::size_t BaseComponents::bytes() const {
  return (leading.size() + trailing.size()) * sizeof(glm::vec4) +
         count.size() * sizeof(std::int32_t) + offset.size() * sizeof(std::int64_t);
}

std::pair<int, int> widenToStored(int roiFirst, int roiLast, int count, int n) {
  if (roiFirst >= roiLast) return {0, 0};
  const int first = roiFirst / n * n;
  const std::int64_t up = (static_cast<std::int64_t>(roiLast) + n - 1) / n * n;
  return {first, static_cast<int>(std::min<std::int64_t>(up, count))};
}

TwoStageRenderer::TwoStageRenderer(const RayCaster& caster, const FocusContext& technique,
                                   const RenderSettings& settings)
    : caster_(caster), technique_(technique), settings_(wholeRays(settings)) {}

Result<std::vector<std::int32_t>> TwoStageRenderer::sampleCounts(const Camera& camera) const {
  if (camera.width <= 0 || camera.height <= 0)
    return badUsage(strf("image size %dx%d is out of range", camera.width, camera.height));
  std::vector<std::int32_t> count(static_cast<std::size_t>(camera.width) * camera.height, 0);
  SampleHooks h;
  h.mayRaiseOpacity = true;
  h.samples = [&](const RaySamples& r) {
    count[static_cast<std::size_t>(r.py) * camera.width + r.px] = r.count;
    return std::pair<int, int>(0, 0);
  };
  auto im = caster_.render(camera, settings_, h);
  if (!im) return std::unexpected(im.error());
  return count;
}

Result<BaseComponents> TwoStageRenderer::base(const Camera& camera, int n, float low,
                                              RenderStats* stats) const {
  if (!(low >= 0.0f && low <= 1.0f)) return badUsage(strf("--l %g: must lie in [0, 1]", low));
  if (n < 1) return badUsage(strf("--partial-storage %d: must be at least 1", n));
  auto counts = sampleCounts(camera);
  if (!counts) return std::unexpected(counts.error());
  BaseComponents b;
  b.width = camera.width;
  b.height = camera.height;
  b.n = n;
  b.low = low;
  b.clipFromWorld = camera.clipFromWorld();
  b.count = std::move(*counts);
  b.offset.resize(b.count.size() + 1, 0);
  int longest = 0;
  for (std::size_t p = 0; p < b.count.size(); ++p) {
    b.offset[p + 1] = b.offset[p] + storedPositions(b.count[p], n);
    longest = std::max(longest, static_cast<int>(b.count[p]));
  }
  b.leading.assign(static_cast<std::size_t>(b.offset.back()), glm::vec4(0.0f));
  b.trailing.assign(b.leading.size(), glm::vec4(0.0f));

  // Each worker keeps the samples of its current ray; stored values are made at its end.
  std::vector<std::vector<glm::vec4>> rays(
      static_cast<std::size_t>(resolveThreads(settings_.threads)), std::vector<glm::vec4>(longest));
  // Without the region ω = 0 everywhere, so ω' = l (eq. 6).
  SampleHooks h = technique_.hooks(DoubleConeRoi({}, {0, 0, 1}, 0, 0, low, low), false, settings_);
  h.wholeRay = true;
  h.samples = [&](const RaySamples& r) {
    std::fill_n(rays[r.thread].begin(), r.count, glm::vec4(0.0f));
    return std::pair<int, int>(0, r.count);
  };
  h.composited = [&](const SampleContext& c, const glm::vec4& sample, const glm::vec4&) {
    rays[c.thread][c.index] = sample;
  };
  h.endRay = [&](int px, int py, int thread, const glm::vec4&) {
    const std::size_t p = static_cast<std::size_t>(py) * b.width + px;
    const int c = b.count[p];
    if (c == 0) return;
    const glm::vec4* s = rays[thread].data();
    glm::vec4* lead = &b.leading[b.offset[p]];
    glm::vec4* trail = &b.trailing[b.offset[p]];
    const std::int64_t last = b.offset[p + 1] - b.offset[p] - 1;
    glm::vec4 acc(0.0f);
    for (int k = 0; k < c; ++k) {
      if (k % n == 0) lead[k / n] = acc;
      acc += (1.0f - acc.a) * s[k];  // the march's compositing, sample for sample
    }
    lead[last] = acc;
    glm::vec4 behind(0.0f);
    trail[last] = behind;
    for (int k = c - 1; k >= 0; --k) {
      behind = s[k] + (1.0f - s[k].a) * behind;
      if (k % n == 0) trail[k / n] = behind;
    }
  };
  auto im = caster_.render(camera, settings_, h, stats);
  if (!im) return std::unexpected(im.error());
  return b;
}

Image TwoStageRenderer::baseImage(const BaseComponents& base) const {
  Image out(base.width, base.height, 4);
  const glm::dvec4 bg = settings_.background;
  for (int py = 0; py < base.height; ++py)
    for (int px = 0; px < base.width; ++px) {
      const std::size_t p = static_cast<std::size_t>(py) * base.width + px;
      const glm::vec4 c = base.count[p] > 0 ? base.leading[base.offset[p + 1] - 1] : glm::vec4(0);
      writeOver(c, bg, &out.at(px, py, 0));
    }
  return out;
}

Result<Image> TwoStageRenderer::supplemental(const BaseComponents& base, const Camera& camera,
                                             const DoubleConeRoi& roi,
                                             SupplementalStats* stats) const {
  if (base.width != camera.width || base.height != camera.height)
    return badUsage(strf("the base component is %dx%d, the camera %dx%d", base.width, base.height,
                         camera.width, camera.height));
  Image out = baseImage(base);
  auto rect = supplementalInto(base, camera, roi, out, stats);
  if (!rect) return std::unexpected(rect.error());
  return out;
}

Result<PixelRect> TwoStageRenderer::supplementalInto(const BaseComponents& base,
                                                     const Camera& camera, const DoubleConeRoi& roi,
                                                     Image& out, SupplementalStats* stats) const {
  const auto started = std::chrono::steady_clock::now();
  if (base.width != camera.width || base.height != camera.height)
    return badUsage(strf("the base component is %dx%d, the camera %dx%d", base.width, base.height,
                         camera.width, camera.height));
  if (base.clipFromWorld != camera.clipFromWorld())
    return badUsage("the base component was made for another camera");
  if (base.low != roi.low())
    return badUsage(
        strf("the base component was made for l = %g, the region has l = %g", base.low, roi.low()));
  if (out.width != base.width || out.height != base.height || out.channels != 4)
    return badUsage(strf("the supplemental pass writes a %dx%d RGBA image, not %dx%dx%d",
                         base.width, base.height, out.width, out.height, out.channels));
  const PixelRect rect = roi.inert() ? PixelRect{} : roi.footprint(camera);
  SupplementalStats st;
  if (!rect.empty()) {
    auto same = march(base, camera, roi, rect, true, out, st);
    if (!same) return std::unexpected(same.error());
    // The cropped camera's rays are the full camera's to rounding, which can move a ray's last
    // sample: then the window is cast through the full camera, whose rays made the base.
    if (!*same) {
      st = {};
      same = march(base, camera, roi, rect, false, out, st);
      if (!same) return std::unexpected(same.error());
      if (!*same) return badUsage("the base component was made for another camera or volume");
    }
  }
  if (stats) {
    *stats = st;
    for (const std::int32_t c : base.count) stats->totalSamples += c;
    stats->milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
            .count();
  }
  return rect;
}

Result<bool> TwoStageRenderer::march(const BaseComponents& base, const Camera& camera,
                                     const DoubleConeRoi& roi, const PixelRect& rect, bool cropped,
                                     Image& out, SupplementalStats& stats) const {
  // Pixel (x, y) of the camera cast is pixel (x + dx, y + dy) of the base.
  const int dx = cropped ? rect.x0 : 0, dy = cropped ? rect.y0 : 0;
  const int castW = cropped ? rect.width() : camera.width;
  const int castH = cropped ? rect.height() : camera.height;
  const std::size_t cast = static_cast<std::size_t>(castW) * castH;
  std::vector<std::int32_t> first(cast, -1), last(cast, 0), roiLen(cast, 0);
  std::atomic<bool> mismatch{false};
  const int n = base.n;
  SampleHooks h = technique_.hooks(roi, true, settings_);
  h.wholeRay = true;
  const auto at = [&](int px, int py) {
    return static_cast<std::size_t>(py + dy) * base.width + (px + dx);
  };
  h.samples = [&](const RaySamples& r) {
    const std::size_t p = at(r.px, r.py), q = static_cast<std::size_t>(r.py) * castW + r.px;
    if (!rect.contains(r.px + dx, r.py + dy)) return std::pair<int, int>(0, 0);
    if (r.count != base.count[p]) {
      mismatch = true;
      return std::pair<int, int>(0, 0);
    }
    const auto [a, z] = roi.span(r);
    if (a >= z) return std::pair<int, int>(0, 0);
    const auto [f, l] = widenToStored(a, z, r.count, n);
    first[q] = f;
    last[q] = l;
    roiLen[q] = z - a;
    return std::pair<int, int>(f, l);
  };
  const glm::dvec4 bg = settings_.background;
  h.endRay = [&](int px, int py, int, const glm::vec4& segment) {
    if (!rect.contains(px + dx, py + dy)) return;
    const std::size_t p = at(px, py), q = static_cast<std::size_t>(py) * castW + px;
    const int c = base.count[p];
    glm::vec4 colour(0.0f);
    if (c > 0) {
      const std::int64_t o = base.offset[p], end = base.offset[p + 1] - 1;
      if (first[q] < 0) {
        colour = base.leading[end];
      } else {
        const glm::vec4& lead = base.leading[o + first[q] / n];
        const glm::vec4& trail = base.trailing[last[q] == c ? end : o + last[q] / n];
        colour = lead + (1.0f - lead.a) * (segment + (1.0f - segment.a) * trail);  // eq. 7
      }
    }
    writeOver(colour, bg, &out.at(px + dx, py + dy, 0));
  };
  RenderStats rs;
  const Camera castCamera =
      cropped ? cropCamera(camera, {rect.x0, rect.y0}, {castW, castH}) : camera;
  auto im = caster_.render(castCamera, settings_, h, &rs);
  if (!im) return std::unexpected(im.error());
  if (mismatch) return false;
  stats.samples = rs.samples;
  for (std::size_t q = 0; q < cast; ++q) {
    stats.roiSamples += roiLen[q];
    stats.rays += first[q] >= 0 ? 1 : 0;
  }
  return true;
}

Result<SupplementalStats> TwoStageRenderer::countSupplemental(const Camera& camera,
                                                              const DoubleConeRoi& roi,
                                                              int n) const {
  if (n < 1) return badUsage(strf("--partial-storage %d: must be at least 1", n));
  const std::size_t pixels = static_cast<std::size_t>(camera.width) * camera.height;
  std::vector<std::int64_t> widened(pixels, 0), inside(pixels, 0), total(pixels, 0);
  SampleHooks h;
  h.mayRaiseOpacity = true;
  h.samples = [&](const RaySamples& r) {
    const std::size_t p = static_cast<std::size_t>(r.py) * camera.width + r.px;
    total[p] = r.count;
    if (roi.inert()) return std::pair<int, int>(0, 0);
    const auto [a, z] = roi.span(r);
    const auto [f, l] = widenToStored(a, z, r.count, n);
    widened[p] = l - f;
    inside[p] = z - a;
    return std::pair<int, int>(0, 0);
  };
  auto im = caster_.render(camera, settings_, h);
  if (!im) return std::unexpected(im.error());
  SupplementalStats s;
  for (std::size_t p = 0; p < pixels; ++p) {
    s.samples += widened[p];
    s.roiSamples += inside[p];
    s.totalSamples += total[p];
    s.rays += widened[p] > 0 ? 1 : 0;
  }
  return s;
}

Result<Image> TwoStageRenderer::singlePass(const Camera& camera, const DoubleConeRoi& roi,
                                           RenderStats* stats) const {
  SampleHooks h = technique_.hooks(roi, true, settings_);
  h.wholeRay = true;
  return caster_.render(camera, settings_, h, stats);
}

}  // namespace dc::volume
