// Draws composed images into whatever RenderContext is current (window or offscreen): one
// texture and one full-screen triangle, letterboxed to keep the image's aspect. Quad-buffer
// stereo draws each eye into its own back buffer.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/error.h"
#include "volume/image.h"

namespace dc {

class GlPresenter {
 public:
  // Needs a current GL 4.5 core context; compiles its shader.
  [[nodiscard]] static Result<GlPresenter> create();
  GlPresenter(GlPresenter&&) noexcept;
  GlPresenter& operator=(GlPresenter&&) noexcept;
  ~GlPresenter();

  // Clears the framebuffer of fbWidth × fbHeight and draws `image` centred, scaled to fit.
  [[nodiscard]] Result<void> draw(const Image& image, int fbWidth, int fbHeight);
  // Quad-buffer: left into GL_BACK_LEFT, right into GL_BACK_RIGHT.
  [[nodiscard]] Result<void> drawQuadBuffer(const Image& left, const Image& right, int fbWidth,
                                            int fbHeight);
  // The framebuffer rectangle (x, y from the top-left, width, height) the last image covers:
  // window mouse positions map to image pixels through it.
  [[nodiscard]] glm::dvec4 imageRect() const { return rect_; }
  [[nodiscard]] glm::dvec2 imageFromWindow(const glm::dvec2& window,
                                           const glm::ivec2& imageSize) const;

 private:
  GlPresenter() = default;
  void upload(const Image& image);
  unsigned program_ = 0, vao_ = 0, texture_ = 0;
  int texW_ = 0, texH_ = 0;
  std::vector<std::uint8_t> staging_;
  glm::dvec4 rect_{0};
};

}  // namespace dc
