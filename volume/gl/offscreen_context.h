// A headless OpenGL 4.5 core context (OSMesa, software llvmpipe) with its own framebuffer.
#pragma once

#include <memory>
#include <string>

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::volume::gl {

// Owns an OSMesa context and the RGBA8 + 24-bit depth buffer it draws into. Creating it makes
// it current on this thread and loads the GL functions. Move-only; destroying it releases the
// context (and leaves none current if it was).
class OffscreenContext {
 public:
  [[nodiscard]] static Result<OffscreenContext> create(int width, int height);

  OffscreenContext(OffscreenContext&&) noexcept;
  OffscreenContext& operator=(OffscreenContext&&) noexcept;
  ~OffscreenContext();

  [[nodiscard]] Result<void> makeCurrent();
  // Reallocates the default framebuffer; its contents are undefined afterwards.
  [[nodiscard]] Result<void> resize(int width, int height);
  [[nodiscard]] int width() const;
  [[nodiscard]] int height() const;
  // The default framebuffer as RGBA floats in [0, 1], row 0 at the top (glFinish first).
  [[nodiscard]] Image readPixels() const;
  // GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), 4.5 (Core Profile) ...".
  [[nodiscard]] std::string description() const;

 private:
  struct State;
  explicit OffscreenContext(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

}  // namespace dc::volume::gl
