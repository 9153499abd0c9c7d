#include "volume/gl/gl_objects.h"

#include <string>

#include "volume/gl/gl.h"

namespace dc::volume::gl {

namespace detail {
void deleteTexture(unsigned id) {
  glDeleteTextures(1, &id);
}
void deleteBuffer(unsigned id) {
  glDeleteBuffers(1, &id);
}
void deleteFramebuffer(unsigned id) {
  glDeleteFramebuffers(1, &id);
}
void deleteVertexArray(unsigned id) {
  glDeleteVertexArrays(1, &id);
}
void deleteShader(unsigned id) {
  glDeleteShader(id);
}
void deleteProgram(unsigned id) {
  glDeleteProgram(id);
}
}  // namespace detail

Texture makeTexture(unsigned target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return Texture(id);
}

Buffer makeBuffer() {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  return Buffer(id);
}

Framebuffer makeFramebuffer() {
  GLuint id = 0;
  glCreateFramebuffers(1, &id);
  return Framebuffer(id);
}

VertexArray makeVertexArray() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return VertexArray(id);
}

Result<Shader> compileShader(unsigned type, std::string_view source) {
  Shader s(glCreateShader(type));
  const char* text = source.data();
  const auto len = static_cast<GLint>(source.size());
  glShaderSource(s.id(), 1, &text, &len);
  glCompileShader(s.id());
  GLint ok = 0;
  glGetShaderiv(s.id(), GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return s;
  std::string log(4096, '\0');
  GLsizei n = 0;
  glGetShaderInfoLog(s.id(), static_cast<GLsizei>(log.size()), &n, log.data());
  log.resize(n);
  return makeError(ErrorCode::kGl, std::string(type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                                       " shader does not compile: " + log);
}

Result<Program> makeProgram(std::string_view vertexSource, std::string_view fragmentSource) {
  auto vs = compileShader(GL_VERTEX_SHADER, vertexSource);
  if (!vs) return std::unexpected(vs.error());
  auto fs = compileShader(GL_FRAGMENT_SHADER, fragmentSource);
  if (!fs) return std::unexpected(fs.error());
  Program program(glCreateProgram());
  glAttachShader(program.id(), vs->id());
  glAttachShader(program.id(), fs->id());
  glLinkProgram(program.id());
  // Detached, the shaders go with their handles below; the program keeps what it linked.
  glDetachShader(program.id(), vs->id());
  glDetachShader(program.id(), fs->id());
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
