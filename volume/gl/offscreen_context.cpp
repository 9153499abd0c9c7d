#include "volume/gl/offscreen_context.h"

#include <array>
#include <cstdint>
#include <mutex>
#include <type_traits>
#include <vector>

// glad first: it defines the GL types osmesa.h needs and keeps <GL/gl.h> out.
#include "volume/base/format.h"
#include "volume/dynamic_library.h"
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
namespace {

// OSMesa (and the LLVM it brings, ~50 MB) is loaded on the first offscreen context, not at
// start-up: most commands never make one.
struct OsMesa {
  decltype(&OSMesaCreateContextAttribs) createContextAttribs = nullptr;
  decltype(&OSMesaDestroyContext) destroyContext = nullptr;
  decltype(&OSMesaGetCurrentContext) getCurrentContext = nullptr;
  decltype(&OSMesaMakeCurrent) makeCurrent = nullptr;
  decltype(&OSMesaPixelStore) pixelStore = nullptr;
  decltype(&OSMesaGetProcAddress) getProcAddress = nullptr;
};

Result<OsMesa> loadOsMesa() {
  constexpr std::string_view kWhat = "OSMesa (install Debian's libosmesa6)";
  const std::array<std::string, 3> names = {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
  const auto library = loadLibrary(names, kWhat);
  if (!library) return makeError(ErrorCode::kGl, library.error().message);
  OsMesa api;
  auto bind = [&](auto& fn, const char* name) -> Result<void> {
    const auto symbol = librarySymbol(*library, name, kWhat);
    if (!symbol) return std::unexpected(symbol.error());
    fn = reinterpret_cast<std::remove_reference_t<decltype(fn)>>(*symbol);
    return {};
  };
  for (const auto& ok :
       {bind(api.createContextAttribs, "OSMesaCreateContextAttribs"),
        bind(api.destroyContext, "OSMesaDestroyContext"),
        bind(api.getCurrentContext, "OSMesaGetCurrentContext"),
        bind(api.makeCurrent, "OSMesaMakeCurrent"), bind(api.pixelStore, "OSMesaPixelStore"),
        bind(api.getProcAddress, "OSMesaGetProcAddress")}) {
    if (!ok) return std::unexpected(ok.error());
  }
  return api;
}

Result<const OsMesa*> osMesa() {
  static std::once_flag once;
  static Result<OsMesa> api = makeError(ErrorCode::kInternal, "not loaded");
  std::call_once(once, [] { api = loadOsMesa(); });
  if (!api) return std::unexpected(api.error());
  return &*api;
}

}  // namespace

struct OffscreenContext::State {
  const OsMesa* api = nullptr;
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> buffer;
  int width = 0;
  int height = 0;
  ~State() {
    if (context != nullptr) {
      if (api->getCurrentContext() == context) api->makeCurrent(nullptr, nullptr, 0, 0, 0);
      api->destroyContext(context);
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
  const auto api = osMesa();
  if (!api) return std::unexpected(api.error());
  auto s = std::make_unique<State>();
  s->api = *api;
  s->context = s->api->createContextAttribs(attribs, nullptr);
  if (s->context == nullptr) {
    return makeError(ErrorCode::kGl, "OSMesa cannot create a GL 4.5 core context");
  }
  OffscreenContext ctx(std::move(s));
  if (auto ok = ctx.resize(width, height); !ok) return std::unexpected(ok.error());
  if (auto ok = loadGl(reinterpret_cast<GetProcFn>((*api)->getProcAddress)); !ok) {
    return std::unexpected(ok.error());
  }
  return ctx;
}

Result<void> OffscreenContext::makeCurrent() {
  if (!s_->api->makeCurrent(s_->context, s_->buffer.data(), GL_UNSIGNED_BYTE, s_->width,
                            s_->height)) {
    return makeError(ErrorCode::kGl, "OSMesaMakeCurrent failed");
  }
  // Row 0 of our buffer is the bottom row, as glReadPixels returns it.
  s_->api->pixelStore(OSMESA_Y_UP, 1);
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
