#include "volume/gl/read_back.h"

#include <algorithm>

#include "volume/gl/gl.h"

namespace dc::volume::gl {
namespace {
template <class T>
void flipRows(std::vector<T>& px, int width, int height, int channels) {
  const auto row = static_cast<std::ptrdiff_t>(width) * channels;
  for (int y = 0; y < height / 2; ++y) {
    std::swap_ranges(px.begin() + y * row, px.begin() + (y + 1) * row,
                     px.begin() + (height - 1 - y) * row);
  }
}
}  // namespace

Image readColour(unsigned fbo, int width, int height) {
  Image img(width, height, 4);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  if (fbo != 0) glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, img.pixels.data());
  flipRows(img.pixels, width, height, 4);
  return img;
}

std::vector<float> readDepth(unsigned fbo, int width, int height) {
  std::vector<float> d(static_cast<std::size_t>(width) * height);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_DEPTH_COMPONENT, GL_FLOAT, d.data());
  flipRows(d, width, height, 1);
  return d;
}

}  // namespace dc::volume::gl
