#include "volume/gl/offscreen_context.h"

#include <cstdint>
#include <vector>

// glad first: it defines the GL types osmesa.h needs and keeps <GL/gl.h> out.
#include "volume/base/format.h"
#include "volume/gl/gl.h"
#include "volume/gl/gl_loader.h"
#include "volume/gl/read_back.h"

#ifndef GLAPI
#define GLAPI extern
#endif
#ifndef GLAPIENTRY
#define GLAPIENTRY
#endif
#include <GL/osmesa.h>

namespace dc::volume::gl {

struct OffscreenContext::State {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
  int width = 0;
  int height = 0;
  ~State() {
    if (context != nullptr) {
      if (OSMesaGetCurrentContext() == context) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      OSMesaDestroyContext(context);
    }
  }
};

namespace {
// Mesa's own limit for OSMesa buffers (SWRAST_MAX_WIDTH/HEIGHT).
constexpr int kMaxSide = 16384;

Result<void> checkSize(int width, int height) {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide) {
    return badUsage(
        strf("offscreen framebuffer %d x %d is outside 1 .. %d per side", width, height, kMaxSide));
  }
  return {};
}
}  // namespace

OffscreenContext::OffscreenContext(std::unique_ptr<State> s) : s_(std::move(s)) {}
OffscreenContext::OffscreenContext(OffscreenContext&&) noexcept = default;
OffscreenContext& OffscreenContext::operator=(OffscreenContext&&) noexcept = default;
OffscreenContext::~OffscreenContext() = default;

Result<OffscreenContext> OffscreenContext::create(int width, int height) {
  if (auto ok = checkSize(width, height); !ok) return std::unexpected(ok.error());
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         8,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         4,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         5,
                         0};
  auto s = std::make_unique<State>();
  s->context = OSMesaCreateContextAttribs(attribs, nullptr);
  if (s->context == nullptr) {
    return makeError(ErrorCode::kGl, "OSMesa cannot create a GL 4.5 core context");
  }
  OffscreenContext ctx(std::move(s));
  if (auto ok = ctx.resize(width, height); !ok) return std::unexpected(ok.error());
  if (auto ok = loadGl(reinterpret_cast<GetProcFn>(OSMesaGetProcAddress)); !ok) {
    return std::unexpected(ok.error());
  }
  return ctx;
}

Result<void> OffscreenContext::makeCurrent() {
  if (!OSMesaMakeCurrent(s_->context, s_->buffer.data(), GL_UNSIGNED_BYTE, s_->width, s_->height)) {
    return makeError(ErrorCode::kGl, "OSMesaMakeCurrent failed");
  }
  // Row 0 of our buffer is the bottom row, as glReadPixels returns it.
  OSMesaPixelStore(OSMESA_Y_UP, 1);
  return {};
}

Result<void> OffscreenContext::resize(int width, int height) {
  if (auto ok = checkSize(width, height); !ok) return ok;
  s_->buffer.assign(static_cast<std::size_t>(width) * height * 4, 0);
  s_->width = width;
  s_->height = height;
  return makeCurrent();
}

int OffscreenContext::width() const {
  return s_->width;
}
int OffscreenContext::height() const {
  return s_->height;
}

Image OffscreenContext::readPixels() const {
  return readColour(0, s_->width, s_->height);
}

std::string OffscreenContext::description() const {
  auto str = [](GLenum name) {
    const GLubyte* s = glGetString(name);
    return s != nullptr ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + ", " + str(GL_VERSION);
}

}  // namespace dc::volume::gl
