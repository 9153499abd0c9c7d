#include "volume/image_text.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

namespace dc::volume {
namespace {

// UTF-8 to code points; a malformed byte stands for itself (Latin-1), as a label would show.
std::vector<char32_t> codePoints(std::string_view s) {
  std::vector<char32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::size_t extra = b >= 0xf0 ? 3 : b >= 0xe0 ? 2 : b >= 0xc0 ? 1 : 0;
    bool ok = extra > 0 && i + extra < s.size();
    char32_t cp = b & (0x3fu >> extra);
    for (std::size_t k = 1; ok && k <= extra; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      ok = (c & 0xc0) == 0x80;
      cp = (cp << 6) | (c & 0x3fu);
    }
    out.push_back(ok ? cp : b);
    i += ok ? 1 + extra : 1;
  }
  return out;
}

// The library and face, released in reverse order however drawText returns.
struct FreeType {
  FT_Library library = nullptr;
  FT_Face face = nullptr;
  FreeType() = default;
  FreeType(const FreeType&) = delete;
  FreeType& operator=(const FreeType&) = delete;
  ~FreeType() {
    if (face) FT_Done_Face(face);
    if (library) FT_Done_FreeType(library);
  }
};

}  // namespace

std::string plotFontPath() {
  // fonts-dejavu-core's file: the same glyphs on every machine the package is on.
  const char* kPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  std::error_code ec;
  return std::filesystem::is_regular_file(kPath, ec) ? kPath : "";
}

Result<void> drawText(Image& image, int x, int baselineY, std::string_view text, int fontPx,
                      std::array<float, 3> rgb, TextAlign align, const std::string& fontPath) {
  if (image.channels != 3 && image.channels != 4)
    return badUsage("text is drawn into RGB or RGBA images only");
  if (fontPx < 1 || fontPx > 1000) return badUsage("a font size must be 1 to 1000 pixels");
  FreeType ft;
  if (FT_Init_FreeType(&ft.library) != 0) return ioError(fontPath, "cannot start FreeType");
  if (FT_New_Face(ft.library, fontPath.c_str(), 0, &ft.face) != 0)
    return badInput(fontPath, "is not a font file FreeType can read");
  if (FT_Set_Pixel_Sizes(ft.face, 0, static_cast<FT_UInt>(fontPx)) != 0)
    return badInput(fontPath, "has no glyphs at this size");
  const std::vector<char32_t> cps = codePoints(text);
  // Advances in 26.6 fixed point, so the whole line is placed before a glyph is drawn.
  long width = 0;
  for (char32_t cp : cps)
    if (FT_Load_Char(ft.face, cp, FT_LOAD_DEFAULT) == 0) width += ft.face->glyph->advance.x;
  double pen = x - (align == TextAlign::kLeft     ? 0.0
                    : align == TextAlign::kCenter ? width / 128.0
                                                  : width / 64.0);
  for (char32_t cp : cps) {
    if (FT_Load_Char(ft.face, cp, FT_LOAD_RENDER) != 0) continue;
    const FT_GlyphSlot g = ft.face->glyph;
    const FT_Bitmap& bm = g->bitmap;
    const int left = static_cast<int>(std::lround(pen)) + g->bitmap_left;
    const int top = baselineY - g->bitmap_top;
    for (unsigned row = 0; row < bm.rows; ++row)
      for (unsigned col = 0; col < bm.width; ++col) {
        const int px = left + static_cast<int>(col), py = top + static_cast<int>(row);
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        const float a = bm.buffer[static_cast<long>(row) * bm.pitch + col] / 255.0f;
        for (int c = 0; c < 3; ++c) {
          float& v = image.at(px, py, c);
          v = v * (1.0f - a) + rgb[static_cast<std::size_t>(c)] * a;
        }
      }
    pen += g->advance.x / 64.0;
  }
  return {};
}

}  // namespace dc::volume
