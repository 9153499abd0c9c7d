#include "viewer/gl/gl_presenter.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "volume/gl/gl.h"
#include "volume/gl/gl_loader.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

constexpr const char* kVertex = R"(#version 450 core
out vec2 uv;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  uv = vec2(p.x, 1.0 - p.y);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

constexpr const char* kFragment = R"(#version 450 core
in vec2 uv;
out vec4 colour;
uniform sampler2D image;
void main() { colour = texture(image, uv); }
)";

// A texture the presenter shows pixel for pixel (nearest filtering).
gl::Texture makeImageTexture() {
  gl::Texture t = gl::makeTexture(GL_TEXTURE_2D);
  glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  return t;
}

}  // namespace

Result<GlPresenter> GlPresenter::create() {
  GlPresenter p;
  auto program = gl::makeProgram(kVertex, kFragment);
  if (!program) {
    return makeError(ErrorCode::kGl, "presenter shader: " + program.error().message);
  }
  p.program_ = std::move(*program);
  p.vao_ = gl::makeVertexArray();
  p.texture_ = makeImageTexture();
  glTextureParameteri(p.texture_.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(p.texture_.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  if (auto ok = gl::checkGl("presenter setup"); !ok) return std::unexpected(ok.error());
  return p;
}

void GlPresenter::toStaging(const Image& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  staging_.resize(n * 4);
  const int c = image.channels;
  const float* src = image.pixels.data();
  std::uint8_t* dst = staging_.data();
  auto u8 = [](float v) {
    return static_cast<std::uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
  };
  if (c == 4) {
    for (std::size_t i = 0; i < n * 4; ++i) dst[i] = u8(src[i]);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const float* p = src + i * c;
      dst[i * 4 + 0] = u8(p[0]);
      dst[i * 4 + 1] = u8(p[c >= 3 ? 1 : 0]);
      dst[i * 4 + 2] = u8(p[c >= 3 ? 2 : 0]);
      dst[i * 4 + 3] = 255;
    }
  }
}

void GlPresenter::upload(const Image& image) {
  toStaging(image);
  if (image.width != texW_ || image.height != texH_) {
    // Immutable storage: a new size needs a new texture.
    if (texW_ != 0) texture_ = makeImageTexture();
    glTextureStorage2D(texture_.id(), 1, GL_RGBA8, image.width, image.height);
    texW_ = image.width;
    texH_ = image.height;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture_.id(), 0, 0, 0, image.width, image.height, GL_RGBA, GL_UNSIGNED_BYTE,
                      staging_.data());
}

void GlPresenter::drawTexture(unsigned texture, int imageW, int imageH, int fbWidth, int fbHeight,
                              bool clear) {
  const double fit =
      std::min(static_cast<double>(fbWidth) / imageW, static_cast<double>(fbHeight) / imageH);
  const double scale = fixedScale_ > 0 && fixedScale_ <= fit ? fixedScale_ : fit;
  const int w = static_cast<int>(std::lround(imageW * scale));
  const int h = static_cast<int>(std::lround(imageH * scale));
  const int x = (fbWidth - w) / 2, y = (fbHeight - h) / 2;
  rect_ = glm::dvec4(x, y, w, h);
  if (clear) {
    glViewport(0, 0, fbWidth, fbHeight);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glViewport(x, fbHeight - y - h, w, h);
  glUseProgram(program_.id());
  glBindTextureUnit(0, texture);
  glBindVertexArray(vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
}

Result<void> GlPresenter::draw(const Image& image, int fbWidth, int fbHeight) {
  if (image.width < 1 || image.height < 1) return badInput("presenter", "empty image");
  upload(image);
  drawTexture(texture_.id(), image.width, image.height, fbWidth, fbHeight, true);
  return gl::checkGl("presenter draw");
}

Result<void> GlPresenter::drawOverlay(const Image& image, int x, int y, int fbHeight) {
  if (image.width < 1 || image.height < 1) return badInput("presenter", "empty overlay");
  upload(image);
  glViewport(x, fbHeight - y - image.height, image.width, image.height);
  glUseProgram(program_.id());
  glBindTextureUnit(0, texture_.id());
  glBindVertexArray(vao_.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  return gl::checkGl("presenter overlay");
}

void GlPresenter::releaseCache() {
  cached_.clear();
  patchTexture_.reset();
}

Result<void> GlPresenter::cacheFrames(const std::vector<const Image*>& frames) {
  releaseCache();
  if (frames.empty()) return {};
  cachedW_ = frames[0]->width;
  cachedH_ = frames[0]->height;
  auto make = [&] {
    gl::Texture t = makeImageTexture();
    glTextureStorage2D(t.id(), 1, GL_RGBA8, cachedW_, cachedH_);
    return t;
  };
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (const Image* f : frames) {
    if (f->width != cachedW_ || f->height != cachedH_) {
      releaseCache();
      return badInput("presenter", "cached frames differ in size");
    }
    toStaging(*f);
    cached_.push_back(make());
    glTextureSubImage2D(cached_.back().id(), 0, 0, 0, cachedW_, cachedH_, GL_RGBA, GL_UNSIGNED_BYTE,
                        staging_.data());
  }
  patchTexture_ = make();
  return gl::checkGl("presenter cache");
}

Result<void> GlPresenter::drawCached(int index, const std::vector<ImagePatch>& patches, int fbWidth,
                                     int fbHeight) {
  if (index < 0 || index >= cachedFrames()) return badInput("presenter", "no such cached frame");
  drawTexture(cached_[index].id(), cachedW_, cachedH_, fbWidth, fbHeight, true);
  // Each patch: its pixels into the patch texture at their place, drawn scissored to them.
  glEnable(GL_SCISSOR_TEST);
  for (const auto& p : patches) {
    toStaging(p.image);
    glTextureSubImage2D(patchTexture_.id(), 0, p.origin.x, p.origin.y, p.image.width,
                        p.image.height, GL_RGBA, GL_UNSIGNED_BYTE, staging_.data());
    const double sx = rect_.z / cachedW_, sy = rect_.w / cachedH_;
    const int x0 = static_cast<int>(std::ceil(rect_.x + p.origin.x * sx));
    const int x1 = static_cast<int>(std::floor(rect_.x + (p.origin.x + p.image.width) * sx));
    const int y0 = static_cast<int>(std::ceil(rect_.y + p.origin.y * sy));
    const int y1 = static_cast<int>(std::floor(rect_.y + (p.origin.y + p.image.height) * sy));
    if (x1 <= x0 || y1 <= y0) continue;
    glScissor(x0, fbHeight - y1, x1 - x0, y1 - y0);
    drawTexture(patchTexture_.id(), cachedW_, cachedH_, fbWidth, fbHeight, false);
  }
  glDisable(GL_SCISSOR_TEST);
  return gl::checkGl("presenter draw cached");
}

Result<void> GlPresenter::drawQuadBuffer(const Image& left, const Image& right, int fbWidth,
                                         int fbHeight) {
  glDrawBuffer(GL_BACK_LEFT);
  if (auto ok = draw(left, fbWidth, fbHeight); !ok) return ok;
  glDrawBuffer(GL_BACK_RIGHT);
  auto ok = draw(right, fbWidth, fbHeight);
  glDrawBuffer(GL_BACK);
  return ok;
}

glm::dvec2 GlPresenter::imageFromWindow(const glm::dvec2& window, const glm::ivec2& size) const {
  if (rect_.z <= 0 || rect_.w <= 0) return window;
  return {(window.x - rect_.x) * size.x / rect_.z, (window.y - rect_.y) * size.y / rect_.w};
}

}  // namespace dc::viewer
