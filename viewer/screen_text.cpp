#include "viewer/screen_text.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "volume/base/bitmap_font.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

const glm::vec3 kBackground(0.12f);
const glm::vec3 kText(0.95f);
const glm::vec3 kAccent(0.35f, 0.75f, 1.0f);

void fillRect(Image& image, int x0, int y0, int w, int h, const glm::vec3& c) {
  const int xa = std::max(0, x0), ya = std::max(0, y0);
  const int xb = std::min(image.width, x0 + w), yb = std::min(image.height, y0 + h);
  for (int y = ya; y < yb; ++y)
    for (int x = xa; x < xb; ++x)
      for (int k = 0; k < std::min(image.channels, 3); ++k) image.at(x, y, k) = c[k];
}

Image blank(int width, int height) {
  Image out(width, height, 4, 1.0f);
  fillRect(out, 0, 0, width, height, kBackground);
  return out;
}

}  // namespace

int textWidthPx(std::string_view text, int scale) {
  return static_cast<int>(text.size()) * 6 * scale;
}

void drawText(Image& image, int x, int y, std::string_view text, int scale,
              const glm::vec3& colour) {
  int cx = x;
  for (char ch : text) {
    const auto g = glyph(ch);
    for (int col = 0; col < 5; ++col)
      for (int row = 0; row < 7; ++row)
        if (g[static_cast<std::size_t>(col)] & (1u << row))
          fillRect(image, cx + col * scale, y + row * scale, scale, scale, colour);
    cx += 6 * scale;
  }
}

std::vector<std::string> wrapText(std::string_view text, int maxChars) {
  maxChars = std::max(1, maxChars);
  std::vector<std::string> out;
  std::string line;
  std::size_t at = 0;
  while (at <= text.size()) {
    std::size_t end = text.find(' ', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view word = text.substr(at, end - at);
    while (static_cast<int>(word.size()) > maxChars) {  // a word longer than a line
      if (!line.empty()) out.push_back(std::exchange(line, {}));
      out.emplace_back(word.substr(0, static_cast<std::size_t>(maxChars)));
      word.remove_prefix(static_cast<std::size_t>(maxChars));
    }
    if (!line.empty() && static_cast<int>(line.size() + 1 + word.size()) > maxChars)
      out.push_back(std::exchange(line, {}));
    if (!word.empty()) {
      if (!line.empty()) line += ' ';
      line.append(word);
    }
    at = end + 1;
  }
  if (!line.empty() || out.empty()) out.push_back(line);
  return out;
}

int pictureScale(int w, int h, int maxW, int maxH) {
  if (w < 1 || h < 1 || maxW < 1 || maxH < 1) return 1;
  const int up = std::min(maxW / w, maxH / h);
  if (up >= 1) return up;
  int k = 2;
  while (w / k > maxW || h / k > maxH) ++k;
  return -k;
}

namespace {

// The picture drawn with its top-left at (x0, y0), each output pixel the nearest source pixel.
void drawPicture(Image& out, const Image& pic, int x0, int y0, int scale) {
  const int w = scale > 0 ? pic.width * scale : pic.width / -scale;
  const int h = scale > 0 ? pic.height * scale : pic.height / -scale;
  for (int y = 0; y < h; ++y) {
    const int oy = y0 + y;
    if (oy < 0 || oy >= out.height) continue;
    const int sy = scale > 0 ? y / scale : y * -scale;
    for (int x = 0; x < w; ++x) {
      const int ox = x0 + x;
      if (ox < 0 || ox >= out.width) continue;
      const int sx = scale > 0 ? x / scale : x * -scale;
      for (int c = 0; c < 3; ++c) {
        const int sc = pic.channels >= 3 ? c : 0;
        out.at(ox, oy, c) = std::clamp(pic.at(sx, sy, sc), 0.0f, 1.0f);
      }
    }
  }
}

}  // namespace

Image composeScreen(const ScreenText& s, int width, int height) {
  Image out = blank(std::max(1, width), std::max(1, height));
  const int scale = std::clamp(height / 240, 2, 6);
  const int lineH = 10 * scale;
  const int maxChars = std::max(8, (width * 8 / 10) / (6 * scale));
  std::vector<std::pair<std::string, bool>> rows;  // text, heading
  if (!s.heading.empty())
    for (auto& l : wrapText(s.heading, maxChars)) rows.emplace_back(l, true);
  for (const std::string& p : s.lines) {
    if (!rows.empty()) rows.emplace_back("", false);
    for (auto& l : wrapText(p, maxChars)) rows.emplace_back(l, false);
  }
  std::vector<std::string> entry;
  if (s.entry) entry = wrapText(*s.entry + "_", maxChars - 2);
  const int barH = s.progress ? 3 * lineH : 0;
  const int boxH = s.entry ? (static_cast<int>(entry.size()) + 1) * lineH : 0;
  int picScale = 1, picW = 0, picH = 0;
  if (s.picture && s.picture->width > 0 && s.picture->height > 0) {
    picScale = pictureScale(s.picture->width, s.picture->height, width * 8 / 10, height * 6 / 10);
    picW = picScale > 0 ? s.picture->width * picScale : s.picture->width / -picScale;
    picH = picScale > 0 ? s.picture->height * picScale : s.picture->height / -picScale;
  }
  const int picSpace = picH > 0 ? picH + lineH : 0;
  int y = (height - static_cast<int>(rows.size()) * lineH - barH - boxH - picSpace) / 2;
  bool pictureDrawn = picH == 0;
  for (const auto& [text, heading] : rows) {
    if (!pictureDrawn && !heading) {
      drawPicture(out, *s.picture, (width - picW) / 2, y, picScale);
      y += picSpace;
      pictureDrawn = true;
    }
    drawText(out, (width - textWidthPx(text, scale)) / 2, y, text, scale,
             heading ? kAccent : kText);
    y += lineH;
  }
  if (!pictureDrawn) {
    drawPicture(out, *s.picture, (width - picW) / 2, y, picScale);
    y += picSpace;
  }
  const int left = width / 10, span = width - 2 * left;
  if (s.progress) {
    y += lineH;
    const double f = std::clamp(*s.progress, 0.0, 1.0);
    fillRect(out, left, y, span, lineH, glm::vec3(0.3f));
    fillRect(out, left, y, static_cast<int>(std::lround(span * f)), lineH, kAccent);
    y += 2 * lineH;
  }
  if (s.entry) {
    y += lineH / 2;
    fillRect(out, left, y, span, static_cast<int>(entry.size()) * lineH + lineH / 2,
             glm::vec3(0.25f));
    for (const std::string& l : entry) {
      drawText(out, left + 6 * scale, y + lineH / 4 + scale, l, scale, kText);
      y += lineH;
    }
  }
  return out;
}

Image textLabel(std::string_view text, int scale) {
  Image out = blank(textWidthPx(text, scale) + 4 * scale, 11 * scale);
  drawText(out, 2 * scale, 2 * scale, text, scale, kText);
  return out;
}

}  // namespace dc::viewer
