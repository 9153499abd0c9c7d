#include "viewer/stereo_compose.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "volume/base/format.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

using Mat3 = std::array<std::array<float, 3>, 3>;

// Dubois' least-squares red-cyan matrices (E. Dubois, ICASSP 2001), rows give output R, G, B.
constexpr Mat3 kDuboisLeft{
    {{0.437f, 0.449f, 0.164f}, {-0.062f, -0.062f, -0.024f}, {-0.048f, -0.050f, -0.017f}}};
constexpr Mat3 kDuboisRight{
    {{-0.011f, -0.032f, -0.007f}, {0.377f, 0.761f, 0.009f}, {-0.026f, -0.093f, 1.234f}}};

glm::vec3 rgbAt(const Image& im, int x, int y) {
  const float* p = &im.pixels[(static_cast<std::size_t>(y) * im.width + x) * im.channels];
  if (im.channels < 3) return glm::vec3(p[0]);
  return {p[0], p[1], p[2]};
}

float alphaAt(const Image& im, int x, int y) {
  return im.channels == 4 ? im.at(x, y, 3) : (im.channels == 2 ? im.at(x, y, 1) : 1.0f);
}

float lum(const glm::vec3& c) {
  return 0.299f * c.r + 0.587f * c.g + 0.114f * c.b;
}

glm::vec3 apply(const Mat3& m, const glm::vec3& c) {
  return {m[0][0] * c.r + m[0][1] * c.g + m[0][2] * c.b,
          m[1][0] * c.r + m[1][1] * c.g + m[1][2] * c.b,
          m[2][0] * c.r + m[2][1] * c.g + m[2][2] * c.b};
}

glm::vec3 anaglyph(OutputMode mode, const glm::vec3& l, const glm::vec3& r) {
  switch (mode) {
    case OutputMode::kAnaglyphGrey:
      return {lum(l), lum(r), lum(r)};
    case OutputMode::kAnaglyphHalfColour:
      return {lum(l), r.g, r.b};
    case OutputMode::kAnaglyphDubois:
      return glm::clamp(apply(kDuboisLeft, l) + apply(kDuboisRight, r), 0.0f, 1.0f);
    default:
      break;
  }
  return {lum(r), lum(l), lum(r)};  // green-magenta: green to the left eye
}

void copyPixel(const Image& src, int sx, int sy, Image& dst, int dx, int dy) {
  const std::size_t c = src.channels;
  const float* s = &src.pixels[(static_cast<std::size_t>(sy) * src.width + sx) * c];
  std::copy(s, s + c, &dst.pixels[(static_cast<std::size_t>(dy) * dst.width + dx) * c]);
}

// The squeezed columns whose filter taps reach eye columns [x0, x1).
int squeezedBegin(int x0) {
  return std::max(0, (x0 - 2) / 2);
}
int squeezedEnd(int x1, int half) {
  return std::min(half, (x1 + 2) / 2 + 1);
}

glm::ivec4 clampRect(const glm::ivec4& r, int w, int h) {
  return {std::max(0, r.x), std::max(0, r.y), std::min(w, r.z), std::min(h, r.w)};
}

// Eye rows [y0, y1), columns [x0, x1) copied to the output at offset (ox, oy).
void placeEye(const Image& src, Image& dst, int ox, int oy, const glm::ivec4& rect) {
  const std::size_t c = src.channels, n = static_cast<std::size_t>(rect.z - rect.x) * c;
  for (int y = rect.y; y < rect.w; ++y) {
    const float* s = &src.pixels[(static_cast<std::size_t>(y) * src.width + rect.x) * c];
    std::copy(s, s + n,
              &dst.pixels[((static_cast<std::size_t>(y) + oy) * dst.width + ox + rect.x) * c]);
  }
}

// Halves the width after the binomial low-pass [1 3 3 1]/8 centred between the two source
// pixels, so that detail finer than the new pixel pitch does not alias. Only the output
// columns whose taps reach into the rectangle's columns are written.
void squeezeEye(const Image& src, Image& dst, int ox, const glm::ivec4& rect) {
  const int half = src.width / 2, c = src.channels;
  constexpr float kTaps[4] = {0.125f, 0.375f, 0.375f, 0.125f};
  const int k0 = squeezedBegin(rect.x), k1 = squeezedEnd(rect.z, half);
  for (int y = rect.y; y < rect.w; ++y) {
    for (int x = k0; x < k1; ++x) {
      for (int k = 0; k < c; ++k) {
        float sum = 0;
        for (int j = 0; j < 4; ++j) {
          const int sx = std::clamp(2 * x - 1 + j, 0, src.width - 1);
          sum += kTaps[j] * src.at(sx, y, k);
        }
        dst.at(ox + x, y, k) = sum;
      }
    }
  }
}

bool leftShows(OutputMode mode, int x, int y) {
  if (mode == OutputMode::kRowInterlaced) return y % 2 == 0;
  if (mode == OutputMode::kColumnInterlaced) return x % 2 == 0;
  return (x + y) % 2 == 0;  // checkerboard
}

bool isAnaglyph(OutputMode m) {
  return m == OutputMode::kAnaglyphGrey || m == OutputMode::kAnaglyphHalfColour ||
         m == OutputMode::kAnaglyphDubois || m == OutputMode::kAnaglyphGreenMagenta;
}

Result<void> checkInputs(const Image& l, const Image& r, OutputMode mode) {
  if (mode == OutputMode::kQuadBuffer) {
    return badUsage(
        "quad-buffer output is a GL stereo framebuffer, not an image layout; use "
        "one of " +
        outputModeList(false));
  }
  const Image& a = mode == OutputMode::kMonoRight ? r : l;
  if (a.width < 1 || a.height < 1 || a.channels < 1 || a.channels > 4) {
    return badInput("stereo compose", "eye images must be non-empty with 1-4 channels");
  }
  if (!showsBothEyes(mode)) return {};
  if (l.width != r.width || l.height != r.height || l.channels != r.channels) {
    return badInput("stereo compose", strf("eye images differ: %dx%dx%d and %dx%dx%d", l.width,
                                           l.height, l.channels, r.width, r.height, r.channels));
  }
  return {};
}

}  // namespace

glm::ivec2 composedSize(OutputMode mode, int w, int h) {
  switch (mode) {
    case OutputMode::kSideBySideFull:
      return {2 * w, h};
    case OutputMode::kSideBySideHalf:
      return {2 * (w / 2), h};
    case OutputMode::kTopBottom:
      return {w, 2 * h};
    default:
      break;
  }
  return {w, h};
}

Result<void> composeStereoInto(const Image& l, const Image& r, OutputMode mode, Image& out) {
  if (auto ok = checkInputs(l, r, mode); !ok) return ok;
  const Image& first = mode == OutputMode::kMonoRight ? r : l;
  const glm::ivec2 size = composedSize(mode, first.width, first.height);
  int channels = first.channels;
  if (isAnaglyph(mode)) channels = first.channels == 4 ? 4 : 3;
  if (out.width != size.x || out.height != size.y || out.channels != channels) {
    out = Image(size.x, size.y, channels);
  }
  return composeStereoRegion(l, r, mode, {0, 0, first.width, first.height}, out);
}

Result<void> composeStereoRegion(const Image& l, const Image& r, OutputMode mode,
                                 const glm::ivec4& eyeRect, Image& out) {
  const Image& first = mode == OutputMode::kMonoRight ? r : l;
  const glm::ivec2 size = composedSize(mode, first.width, first.height);
  if (out.width != size.x || out.height != size.y) {
    return badInput("stereo compose", "the output is not sized for these eyes and mode");
  }
  const glm::ivec4 rect = clampRect(eyeRect, first.width, first.height);
  if (rect.x >= rect.z || rect.y >= rect.w) return {};
  const int channels = out.channels;
  switch (mode) {
    case OutputMode::kMonoLeft:
    case OutputMode::kMonoRight:
      placeEye(first, out, 0, 0, rect);
      return {};
    case OutputMode::kSideBySideFull:
      placeEye(l, out, 0, 0, rect);
      placeEye(r, out, l.width, 0, rect);
      return {};
    case OutputMode::kTopBottom:
      placeEye(l, out, 0, 0, rect);
      placeEye(r, out, 0, l.height, rect);
      return {};
    case OutputMode::kSideBySideHalf:
      squeezeEye(l, out, 0, rect);
      squeezeEye(r, out, l.width / 2, rect);
      return {};
    default:
      break;
  }
  for (int y = rect.y; y < rect.w; ++y) {
    for (int x = rect.x; x < rect.z; ++x) {
      if (!isAnaglyph(mode)) {
        copyPixel(leftShows(mode, x, y) ? l : r, x, y, out, x, y);
        continue;
      }
      const glm::vec3 c = anaglyph(mode, rgbAt(l, x, y), rgbAt(r, x, y));
      out.at(x, y, 0) = c.r;
      out.at(x, y, 1) = c.g;
      out.at(x, y, 2) = c.b;
      if (channels == 4) out.at(x, y, 3) = std::max(alphaAt(l, x, y), alphaAt(r, x, y));
    }
  }
  return {};
}

Result<Image> composeStereo(const Image& left, const Image& right, OutputMode mode) {
  Image out;
  if (auto ok = composeStereoInto(left, right, mode, out); !ok) return std::unexpected(ok.error());
  return out;
}

std::vector<glm::ivec4> composedRects(OutputMode mode, int w, int h, const glm::ivec4& eyeRect) {
  const glm::ivec4 r = clampRect(eyeRect, w, h);
  if (r.x >= r.z || r.y >= r.w) return {};
  switch (mode) {
    case OutputMode::kSideBySideFull:
      return {r, r + glm::ivec4(w, 0, w, 0)};
    case OutputMode::kTopBottom:
      return {r, r + glm::ivec4(0, h, 0, h)};
    case OutputMode::kSideBySideHalf: {
      const int half = w / 2, k0 = squeezedBegin(r.x), k1 = squeezedEnd(r.z, half);
      return {{k0, r.y, k1, r.w}, {half + k0, r.y, half + k1, r.w}};
    }
    default:
      break;
  }
  return {r};
}

std::optional<EyePixel> eyePixelFromComposed(OutputMode mode, int w, int h, const glm::dvec2& p) {
  const glm::ivec2 size = composedSize(mode, w, h);
  if (!(p.x >= 0 && p.y >= 0 && p.x < size.x && p.y < size.y)) return std::nullopt;
  switch (mode) {
    case OutputMode::kSideBySideFull:
      return p.x < w ? EyePixel{Eye::kLeft, false, p}
                     : EyePixel{Eye::kRight, false, {p.x - w, p.y}};
    case OutputMode::kSideBySideHalf: {
      const int half = w / 2;
      const double sx = static_cast<double>(w) / half;  // eye pixels per composed pixel
      if (p.x < half) return EyePixel{Eye::kLeft, false, {p.x * sx, p.y}};
      return EyePixel{Eye::kRight, false, {(p.x - half) * sx, p.y}};
    }
    case OutputMode::kTopBottom:
      return p.y < h ? EyePixel{Eye::kLeft, false, p}
                     : EyePixel{Eye::kRight, false, {p.x, p.y - h}};
    case OutputMode::kMonoLeft:
      return EyePixel{Eye::kLeft, false, p};
    case OutputMode::kMonoRight:
      return EyePixel{Eye::kRight, false, p};
    case OutputMode::kRowInterlaced:
    case OutputMode::kColumnInterlaced:
    case OutputMode::kCheckerboard: {
      const bool left = leftShows(mode, static_cast<int>(p.x), static_cast<int>(p.y));
      return EyePixel{left ? Eye::kLeft : Eye::kRight, true, p};
    }
    default:
      break;
  }
  return EyePixel{Eye::kLeft, true, p};  // anaglyph, quad-buffer: both eyes overlap
}

Image shiftImage(const Image& image, int dx) {
  Image out(image.width, image.height, image.channels);
  const int c = image.channels;
  for (int y = 0; y < image.height; ++y) {
    const int x0 = std::max(0, dx), x1 = std::min(image.width, image.width + dx);
    if (x0 >= x1) continue;
    const float* s = &image.pixels[(static_cast<std::size_t>(y) * image.width + (x0 - dx)) * c];
    std::copy(s, s + static_cast<std::size_t>(x1 - x0) * c,
              &out.pixels[(static_cast<std::size_t>(y) * image.width + x0) * c]);
  }
  return out;
}

float luminance(const Image& image, int x, int y) {
  return lum(rgbAt(image, x, y));
}

}  // namespace dc::viewer
