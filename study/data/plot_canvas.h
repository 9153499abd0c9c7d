// A tiny 2D display list for the study's plots with two back ends: an SVG string and an
// in-memory RGB raster (no rendering library; the data half stays free of OpenImageIO).
// Coordinates are pixels, y down, origin at the top left.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace dc::study {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

enum class TextAnchor { kStart, kMiddle, kEnd };

struct Shape {
  enum class Kind { kLine, kRect, kCircle, kText };
  Kind kind = Kind::kLine;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // line: ends; rect: corners; circle: centre, (r, -)
  Rgb stroke;
  bool filled = false;
  Rgb fill;
  double strokeWidth = 1.0;
  std::string text;  // kText: drawn with its baseline at y0
  TextAnchor anchor = TextAnchor::kStart;
  double fontPx = 14.0;
  std::string cssClass;  // SVG class attribute (lets tests and stylesheets find elements)
};

class Canvas {
 public:
  Canvas(int width, int height, Rgb background = {255, 255, 255})
      : width_(width), height_(height), background_(background) {}
  void line(double x0, double y0, double x1, double y1, Rgb c, double w = 1.0,
            std::string cls = {});
  void rect(double x0, double y0, double x1, double y1, Rgb stroke, bool filled, Rgb fill,
            std::string cls = {});
  void circle(double cx, double cy, double r, Rgb stroke, bool filled, Rgb fill,
              std::string cls = {});
  void text(double x, double y, std::string s, double fontPx, TextAnchor a, Rgb c,
            std::string cls = {});

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const std::vector<Shape>& shapes() const { return shapes_; }

  [[nodiscard]] std::string svg() const;
  // RGB, 3 bytes per pixel, row 0 at the top. Text uses a built-in 5×7 bitmap font, or is
  // left out (withText false) for a TrueType renderer of a layer above to draw.
  [[nodiscard]] std::vector<std::uint8_t> raster(bool withText = true) const;

 private:
  int width_, height_;
  Rgb background_;
  std::vector<Shape> shapes_;
};

// Width in pixels of text drawn by the raster back end (SVG uses the same estimate).
[[nodiscard]] double textWidth(const std::string& s, double fontPx);

}  // namespace dc::study
