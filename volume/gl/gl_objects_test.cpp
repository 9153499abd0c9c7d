// The GL name owners: a name lives exactly as long as its one owner, moves hand it over, and a
// program that fails to compile or link leaves no shader or program behind.
#include "volume/gl/gl_objects.h"

#include <utility>

#include <gtest/gtest.h>

#include "volume/gl/gl.h"
#include "volume/gl/test_support.h"

namespace dc::volume::gl {
namespace {

constexpr const char* kVertex = R"(#version 450 core
void main() { gl_Position = vec4(0.0, 0.0, 0.0, 1.0); })";

// Shader and program names share one namespace: counts those alive among the first `n`.
int liveShadersAndPrograms(unsigned n = 256) {
  int live = 0;
  for (unsigned id = 1; id <= n; ++id) live += (glIsShader(id) || glIsProgram(id)) ? 1 : 0;
  return live;
}

// A texture is deleted when its owner goes, and not before.
TEST(GlObjects, TextureLivesAsLongAsItsOwner) {
  DC_REQUIRE_GL();
  unsigned id = 0;
  {
    Texture t = makeTexture(GL_TEXTURE_2D);
    id = t.id();
    ASSERT_NE(id, 0u);
    EXPECT_TRUE(glIsTexture(id));
  }
  EXPECT_FALSE(glIsTexture(id));
}

// Moving hands the name over (the source owns nothing); move-assigning deletes the target's
// old name; resetting deletes at once.
TEST(GlObjects, MovesHandOverAndAssignmentDeletesTheOldName) {
  DC_REQUIRE_GL();
  Framebuffer a = makeFramebuffer();
  const unsigned first = a.id();
  Framebuffer b(std::move(a));
  EXPECT_EQ(b.id(), first);
  EXPECT_FALSE(a);
  EXPECT_TRUE(glIsFramebuffer(first));

  Framebuffer c = makeFramebuffer();
  const unsigned second = c.id();
  b = std::move(c);
  EXPECT_FALSE(glIsFramebuffer(first));
  EXPECT_EQ(b.id(), second);
  EXPECT_FALSE(c);

  VertexArray v = makeVertexArray();
  Buffer buf = makeBuffer();
  const unsigned vid = v.id(), bid = buf.id();
  EXPECT_TRUE(glIsVertexArray(vid));
  EXPECT_TRUE(glIsBuffer(bid));
  v.reset();
  buf.reset();
  EXPECT_FALSE(glIsVertexArray(vid));
  EXPECT_FALSE(glIsBuffer(bid));
  EXPECT_FALSE(v);
}

// A linked program keeps no shader alive beside it; deleting it leaves nothing.
TEST(GlObjects, LinkedProgramOwnsNoShaders) {
  DC_REQUIRE_GL();
  const int before = liveShadersAndPrograms();
  {
    auto p = makeProgram(kVertex, R"(#version 450 core
out vec4 c;
void main() { c = vec4(1.0); })");
    ASSERT_TRUE(p) << p.error().str();
    EXPECT_EQ(liveShadersAndPrograms(), before + 1);
  }
  EXPECT_EQ(liveShadersAndPrograms(), before);
}

// A fragment shader that does not compile, or a pair that does not link, leaves no shader or
// program behind, and the error carries the driver's reason.
TEST(GlObjects, FailedCompileOrLinkLeaksNothing) {
  DC_REQUIRE_GL();
  const int before = liveShadersAndPrograms();
  auto bad = makeProgram(kVertex, "#version 450 core\nvoid main() { undeclared = 1.0; }");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("fragment shader does not compile"), std::string::npos)
      << bad.error().message;
  EXPECT_EQ(liveShadersAndPrograms(), before);

  // The fragment stage reads an input the vertex stage never writes: compiles, does not link.
  auto unlinked = makeProgram(kVertex, R"(#version 450 core
in vec3 vMissing;
out vec4 c;
void main() { c = vec4(vMissing, 1.0); })");
  ASSERT_FALSE(unlinked);
  EXPECT_NE(unlinked.error().message.find("does not link"), std::string::npos)
      << unlinked.error().message;
  EXPECT_EQ(liveShadersAndPrograms(), before);
}

}  // namespace
}  // namespace dc::volume::gl
