#include "volume/gl/gl_objects.h"

#include <string>

#include "volume/gl/gl.h"

namespace dc::volume::gl {

void Object::release() {
  if (id_ == 0) return;
  switch (kind_) {
    case ObjectKind::kTexture:
      glDeleteTextures(1, &id_);
      break;
    case ObjectKind::kFramebuffer:
      glDeleteFramebuffers(1, &id_);
      break;
    case ObjectKind::kVertexArray:
      glDeleteVertexArrays(1, &id_);
      break;
    case ObjectKind::kProgram:
      glDeleteProgram(id_);
      break;
  }
  id_ = 0;
}

Object makeTexture(unsigned target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return {ObjectKind::kTexture, id};
}

Object makeFramebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return {ObjectKind::kFramebuffer, id};
}

Object makeVertexArray() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return {ObjectKind::kVertexArray, id};
}

namespace {
Result<GLuint> compile(GLenum type, std::string_view source) {
  GLuint s = glCreateShader(type);
  const char* text = source.data();
  const auto len = static_cast<GLint>(source.size());
  glShaderSource(s, 1, &text, &len);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return s;
  std::string log(4096, '\0');
  GLsizei n = 0;
  glGetShaderInfoLog(s, static_cast<GLsizei>(log.size()), &n, log.data());
  log.resize(n);
  glDeleteShader(s);
  return makeError(ErrorCode::kGl, std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                       " shader does not compile: " + log);
}
}  // namespace

Result<Object> makeProgram(std::string_view vertexSource, std::string_view fragmentSource) {
  auto vs = compile(GL_VERTEX_SHADER, vertexSource);
  if (!vs) return std::unexpected(vs.error());
  auto fs = compile(GL_FRAGMENT_SHADER, fragmentSource);
  if (!fs) {
    glDeleteShader(*vs);
    return std::unexpected(fs.error());
  }
  Object program(ObjectKind::kProgram, glCreateProgram());
  glAttachShader(program.id(), *vs);
  glAttachShader(program.id(), *fs);
  glLinkProgram(program.id());
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::string log(4096, '\0');
    GLsizei n = 0;
    glGetProgramInfoLog(program.id(), static_cast<GLsizei>(log.size()), &n, log.data());
    log.resize(n);
    return makeError(ErrorCode::kGl, "shader program does not link: " + log);
  }
  return program;
}

}  // namespace dc::volume::gl
