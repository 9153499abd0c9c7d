// Move-only owners of GL object names, and shader program building. Destroy them while their
// context is current.
#pragma once

#include <string_view>
#include <utility>

#include "volume/base/result.h"

namespace dc::volume::gl {

enum class ObjectKind { kTexture, kFramebuffer, kVertexArray, kProgram };

class Object {
 public:
  Object() = default;
  Object(ObjectKind kind, unsigned id) : kind_(kind), id_(id) {}
  Object(Object&& o) noexcept : kind_(o.kind_), id_(std::exchange(o.id_, 0)) {}
  Object& operator=(Object&& o) noexcept {
    if (this != &o) {
      release();
      kind_ = o.kind_;
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  ~Object() { release(); }

  [[nodiscard]] unsigned id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }

 private:
  void release();
  ObjectKind kind_ = ObjectKind::kTexture;
  unsigned id_ = 0;
};

[[nodiscard]] Object makeTexture(unsigned target);  // glCreateTextures
[[nodiscard]] Object makeFramebuffer();
[[nodiscard]] Object makeVertexArray();
// Compiles and links a vertex + fragment program; the error carries the driver's log.
[[nodiscard]] Result<Object> makeProgram(std::string_view vertexSource,
                                         std::string_view fragmentSource);

}  // namespace dc::volume::gl
