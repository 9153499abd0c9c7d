// Move-only owners of GL object names, and shader program building. Destroy them while their
// context is current.
#pragma once

#include <string_view>
#include <utility>

#include "volume/base/result.h"

namespace dc::volume::gl {

// Owns one GL name and deletes it with `Delete` (name 0: nothing owned). Every kind of GL
// object below is this one template, so ownership and moves are written once.
template <void (*Delete)(unsigned)>
class Handle {
 public:
  Handle() = default;
  explicit Handle(unsigned id) : id_(id) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() { reset(); }

  [[nodiscard]] unsigned id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  // Deletes the name now (while the context is current).
  void reset() {
    if (id_ != 0) Delete(std::exchange(id_, 0));
  }

 private:
  unsigned id_ = 0;
};

namespace detail {
void deleteTexture(unsigned id);
void deleteBuffer(unsigned id);
void deleteFramebuffer(unsigned id);
void deleteVertexArray(unsigned id);
void deleteShader(unsigned id);
void deleteProgram(unsigned id);
}  // namespace detail

using Texture = Handle<detail::deleteTexture>;
using Buffer = Handle<detail::deleteBuffer>;
using Framebuffer = Handle<detail::deleteFramebuffer>;
using VertexArray = Handle<detail::deleteVertexArray>;
using Shader = Handle<detail::deleteShader>;
using Program = Handle<detail::deleteProgram>;

[[nodiscard]] Texture makeTexture(unsigned target);  // glCreateTextures
[[nodiscard]] Buffer makeBuffer();
[[nodiscard]] Framebuffer makeFramebuffer();
[[nodiscard]] VertexArray makeVertexArray();
// Compiles one stage (GL_VERTEX_SHADER, GL_FRAGMENT_SHADER); the error carries the driver's log.
[[nodiscard]] Result<Shader> compileShader(unsigned type, std::string_view source);
// Compiles and links a vertex + fragment program; the error carries the driver's log. The
// shaders are deleted on every path, the program too when it does not link.
[[nodiscard]] Result<Program> makeProgram(std::string_view vertexSource,
                                          std::string_view fragmentSource);

}  // namespace dc::volume::gl
