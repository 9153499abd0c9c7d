// RenderContext over volume/gl's OSMesa offscreen context.
#include "viewer/gl/render_context.h"
#include "volume/gl/gl.h"
#include "volume/gl/offscreen_context.h"

namespace dc::viewer {
using namespace dc::volume;
namespace {

class OffscreenRenderContext final : public RenderContext {
 public:
  explicit OffscreenRenderContext(gl::OffscreenContext ctx) : ctx_(std::move(ctx)) {}
  Result<void> makeCurrent() override { return ctx_.makeCurrent(); }
  int width() const override { return ctx_.width(); }
  int height() const override { return ctx_.height(); }
  bool hasQuadBuffer() const override { return false; }
  Result<void> present() override {
    glFinish();
    return {};
  }
  Image readPixels() override { return ctx_.readPixels(); }
  std::string description() const override { return "offscreen OSMesa: " + ctx_.description(); }

 private:
  gl::OffscreenContext ctx_;
};

}  // namespace

Result<std::unique_ptr<RenderContext>> makeOffscreenContext(int width, int height) {
  auto ctx = gl::OffscreenContext::create(width, height);
  if (!ctx) return std::unexpected(ctx.error());
  return std::make_unique<OffscreenRenderContext>(std::move(*ctx));
}

}  // namespace dc::viewer
