// Draws composed images into whatever RenderContext is current (window or offscreen): one
// texture and one full-screen triangle, letterboxed to keep the image's aspect. Quad-buffer
// stereo draws each eye into its own back buffer.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "viewer/gl/image_patch.h"
#include "volume/base/result.h"
#include "volume/gl/gl_objects.h"
#include "volume/image.h"

namespace dc::viewer {

class GlPresenter {
 public:
  // Needs a current GL 4.5 core context; compiles its shader.
  [[nodiscard]] static Result<GlPresenter> create();

  // Clears the framebuffer of fbWidth × fbHeight and draws `image` centred, scaled to fit.
  [[nodiscard]] Result<void> draw(const volume::Image& image, int fbWidth, int fbHeight);
  // Quad-buffer: left into GL_BACK_LEFT, right into GL_BACK_RIGHT.
  [[nodiscard]] Result<void> drawQuadBuffer(const volume::Image& left, const volume::Image& right,
                                            int fbWidth, int fbHeight);
  // Uploads frames once (the precomputed sequence, composed); drawCached then shows one with
  // patches (the cursor's window) on top, uploading only the patches.
  [[nodiscard]] Result<void> cacheFrames(const std::vector<const volume::Image*>& frames);
  [[nodiscard]] int cachedFrames() const { return static_cast<int>(cached_.size()); }
  [[nodiscard]] Result<void> drawCached(int index, const std::vector<ImagePatch>& patches,
                                        int fbWidth, int fbHeight);

  // The framebuffer rectangle (x, y from the top-left, width, height) the last image covers:
  // window mouse positions map to image pixels through it.
  [[nodiscard]] glm::dvec4 imageRect() const { return rect_; }
  [[nodiscard]] glm::dvec2 imageFromWindow(const glm::dvec2& window,
                                           const glm::ivec2& imageSize) const;

  // Screen pixels per image pixel for the images drawn from here on, kept when the image fits
  // the framebuffer at it (a physical size on screen); 0 (the default) scales to fit.
  void setFixedScale(double scale) { fixedScale_ = scale; }
  // Draws `image` one pixel per framebuffer pixel, top-left at (x, y), over what is there
  // (labels beside the stimulus); imageRect() is left as it was.
  [[nodiscard]] Result<void> drawOverlay(const volume::Image& image, int x, int y, int fbHeight);

 private:
  GlPresenter() = default;
  void upload(const volume::Image& image);
  void toStaging(const volume::Image& image);
  void drawTexture(unsigned texture, int imageW, int imageH, int fbWidth, int fbHeight, bool clear);
  void releaseCache();
  volume::gl::Program program_;
  volume::gl::VertexArray vao_;
  volume::gl::Texture texture_;
  int texW_ = 0, texH_ = 0;
  std::vector<std::uint8_t> staging_;
  std::vector<volume::gl::Texture> cached_;
  volume::gl::Texture patchTexture_;
  int cachedW_ = 0, cachedH_ = 0;
  glm::dvec4 rect_{0};
  double fixedScale_ = 0;
};

}  // namespace dc::viewer
