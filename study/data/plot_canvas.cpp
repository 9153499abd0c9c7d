#include "study/data/plot_canvas.h"

#include <algorithm>
#include <cmath>

#include "volume/base/bitmap_font.h"
#include "volume/base/format.h"

namespace dc::study {
namespace {

int fontScale(double fontPx) {
  return std::max(1, static_cast<int>(std::lround(fontPx / 8.0)));
}

std::string hex(Rgb c) {
  return strf("#%02x%02x%02x", c.r, c.g, c.b);
}

std::string xmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

std::string classAttr(const Shape& s) {
  return s.cssClass.empty() ? "" : " class=\"" + xmlEscape(s.cssClass) + "\"";
}

class Raster {
 public:
  Raster(int w, int h, Rgb bg) : w_(w), h_(h), px_(static_cast<std::size_t>(w) * h * 3) {
    for (std::size_t i = 0; i < px_.size(); i += 3)
      px_[i] = bg.r, px_[i + 1] = bg.g, px_[i + 2] = bg.b;
  }
  void set(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= w_ || y >= h_) return;
    const std::size_t i = (static_cast<std::size_t>(y) * w_ + x) * 3;
    px_[i] = c.r, px_[i + 1] = c.g, px_[i + 2] = c.b;
  }
  void fillBox(double x0, double y0, double x1, double y1, Rgb c) {
    const int xa = static_cast<int>(std::lround(std::min(x0, x1)));
    const int xb = static_cast<int>(std::lround(std::max(x0, x1)));
    const int ya = static_cast<int>(std::lround(std::min(y0, y1)));
    const int yb = static_cast<int>(std::lround(std::max(y0, y1)));
    for (int y = std::max(ya, 0); y <= std::min(yb, h_ - 1); ++y)
      for (int x = std::max(xa, 0); x <= std::min(xb, w_ - 1); ++x) set(x, y, c);
  }
  void line(const Shape& s) {
    const double len = std::max(std::fabs(s.x1 - s.x0), std::fabs(s.y1 - s.y0));
    const int steps = static_cast<int>(std::ceil(len * 2.0)) + 1;
    const double half = std::max(0.0, (std::round(s.strokeWidth) - 1.0) / 2.0);
    for (int i = 0; i <= steps; ++i) {
      const double t = steps == 0 ? 0.0 : static_cast<double>(i) / steps;
      const double x = s.x0 + t * (s.x1 - s.x0), y = s.y0 + t * (s.y1 - s.y0);
      fillBox(x - half, y - half, x + half, y + half, s.stroke);
    }
  }
  void circle(const Shape& s) {
    const double r = s.x1;
    for (int y = static_cast<int>(s.y0 - r - 1); y <= static_cast<int>(s.y0 + r + 1); ++y)
      for (int x = static_cast<int>(s.x0 - r - 1); x <= static_cast<int>(s.x0 + r + 1); ++x) {
        const double d = std::hypot(x - s.x0, y - s.y0);
        if (s.filled && d <= r) set(x, y, s.fill);
        if (std::fabs(d - r) <= 0.6) set(x, y, s.stroke);
      }
  }
  void text(const Shape& s) {
    const int k = fontScale(s.fontPx);
    double x = s.x0;
    const double wdt = textWidth(s.text, s.fontPx);
    if (s.anchor == TextAnchor::kMiddle) x -= wdt / 2.0;
    if (s.anchor == TextAnchor::kEnd) x -= wdt;
    const int top = static_cast<int>(std::lround(s.y0)) - 7 * k;
    int cx = static_cast<int>(std::lround(x));
    for (char ch : s.text) {
      const auto g = glyph(ch);
      for (int col = 0; col < 5; ++col)
        for (int row = 0; row < 7; ++row)
          if (g[static_cast<std::size_t>(col)] & (1u << row))
            for (int dy = 0; dy < k; ++dy)
              for (int dx = 0; dx < k; ++dx) set(cx + col * k + dx, top + row * k + dy, s.stroke);
      cx += 6 * k;
    }
  }
  std::vector<std::uint8_t> take() { return std::move(px_); }

 private:
  int w_, h_;
  std::vector<std::uint8_t> px_;
};

}  // namespace

double textWidth(const std::string& s, double fontPx) {
  const int k = fontScale(fontPx);
  return s.empty() ? 0.0 : static_cast<double>(s.size() * 6 * k - k);
}

void Canvas::line(double x0, double y0, double x1, double y1, Rgb c, double w, std::string cls) {
  Shape s;
  s.kind = Shape::Kind::kLine;
  s.x0 = x0, s.y0 = y0, s.x1 = x1, s.y1 = y1, s.stroke = c, s.strokeWidth = w;
  s.cssClass = std::move(cls);
  shapes_.push_back(std::move(s));
}

void Canvas::rect(double x0, double y0, double x1, double y1, Rgb stroke, bool filled, Rgb fill,
                  std::string cls) {
  Shape s;
  s.kind = Shape::Kind::kRect;
  s.x0 = std::min(x0, x1), s.y0 = std::min(y0, y1), s.x1 = std::max(x0, x1),
  s.y1 = std::max(y0, y1);
  s.stroke = stroke, s.filled = filled, s.fill = fill, s.cssClass = std::move(cls);
  shapes_.push_back(std::move(s));
}

void Canvas::circle(double cx, double cy, double r, Rgb stroke, bool filled, Rgb fill,
                    std::string cls) {
  Shape s;
  s.kind = Shape::Kind::kCircle;
  s.x0 = cx, s.y0 = cy, s.x1 = r, s.stroke = stroke, s.filled = filled, s.fill = fill;
  s.cssClass = std::move(cls);
  shapes_.push_back(std::move(s));
}

void Canvas::text(double x, double y, std::string str, double fontPx, TextAnchor a, Rgb c,
                  std::string cls) {
  Shape s;
  s.kind = Shape::Kind::kText;
  s.x0 = x, s.y0 = y, s.text = std::move(str), s.fontPx = fontPx, s.anchor = a, s.stroke = c;
  s.cssClass = std::move(cls);
  shapes_.push_back(std::move(s));
}

std::string Canvas::svg() const {
  std::string out = strf(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d "
      "%d\">\n<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n",
      width_, height_, width_, height_, width_, height_, hex(background_).c_str());
  for (const Shape& s : shapes_) {
    switch (s.kind) {
      case Shape::Kind::kLine:
        out += strf(
            "<line%s x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
            "stroke-width=\"%.2f\"/>\n",
            classAttr(s).c_str(), s.x0, s.y0, s.x1, s.y1, hex(s.stroke).c_str(), s.strokeWidth);
        break;
      case Shape::Kind::kRect:
        out += strf(
            "<rect%s x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" stroke=\"%s\" "
            "fill=\"%s\"/>\n",
            classAttr(s).c_str(), s.x0, s.y0, s.x1 - s.x0, s.y1 - s.y0, hex(s.stroke).c_str(),
            s.filled ? hex(s.fill).c_str() : "none");
        break;
      case Shape::Kind::kCircle:
        out += strf("<circle%s cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" stroke=\"%s\" fill=\"%s\"/>\n",
                    classAttr(s).c_str(), s.x0, s.y0, s.x1, hex(s.stroke).c_str(),
                    s.filled ? hex(s.fill).c_str() : "none");
        break;
      case Shape::Kind::kText: {
        const char* anchor = s.anchor == TextAnchor::kStart    ? "start"
                             : s.anchor == TextAnchor::kMiddle ? "middle"
                                                               : "end";
        out += strf(
            "<text%s x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" "
            "font-size=\"%.1f\" text-anchor=\"%s\" fill=\"%s\">%s</text>\n",
            classAttr(s).c_str(), s.x0, s.y0, s.fontPx, anchor, hex(s.stroke).c_str(),
            xmlEscape(s.text).c_str());
        break;
      }
    }
  }
  return out + "</svg>\n";
}

std::vector<std::uint8_t> Canvas::raster(bool withText) const {
  Raster r(width_, height_, background_);
  for (const Shape& s : shapes_) {
    switch (s.kind) {
      case Shape::Kind::kLine:
        r.line(s);
        break;
      case Shape::Kind::kRect: {
        if (s.filled) r.fillBox(s.x0, s.y0, s.x1, s.y1, s.fill);
        Shape edge = s;
        edge.kind = Shape::Kind::kLine;
        const double xs[] = {s.x0, s.x1, s.x1, s.x0, s.x0}, ys[] = {s.y0, s.y0, s.y1, s.y1, s.y0};
        for (int i = 0; i < 4; ++i) {
          edge.x0 = xs[i], edge.y0 = ys[i], edge.x1 = xs[i + 1], edge.y1 = ys[i + 1];
          r.line(edge);
        }
        break;
      }
      case Shape::Kind::kCircle:
        r.circle(s);
        break;
      case Shape::Kind::kText:
        if (withText) r.text(s);
        break;
    }
  }
  return r.take();
}

}  // namespace dc::study
