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
  int y = (height - static_cast<int>(rows.size()) * lineH - barH - boxH) / 2;
  for (const auto& [text, heading] : rows) {
    drawText(out, (width - textWidthPx(text, scale)) / 2, y, text, scale,
             heading ? kAccent : kText);
    y += lineH;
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
