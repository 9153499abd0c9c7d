#include "volume/gl/texture_stack_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "volume/base/format.h"
#include "volume/gl/gl.h"
#include "volume/gl/gl_loader.h"
#include "volume/gl/gl_objects.h"
#include "volume/gl/read_back.h"
#include "volume/gl/slice_stack.h"
#include "volume/gl/stack_shaders.h"

namespace dc::volume::gl {
namespace {

constexpr int kTfSize = 4096;
enum class Content { kScalar = 0, kClassified = 1, kGradient = 2 };

struct Brick {
  BrickBox box;
  Texture texture;
};

// One stack: bricks indexed [layer span][v span][u span].
struct Stack {
  std::vector<Span> u, v, layers;
  std::vector<Brick> bricks;
  std::size_t bytes = 0;
  [[nodiscard]] const Brick& at(int l, int vi, int ui) const {
    return bricks[(static_cast<std::size_t>(l) * v.size() + vi) * u.size() + ui];
  }
};

struct Target {
  Framebuffer fbo;
  Texture colour, depth;
  int width = 0, height = 0;
};

// Everything a frame needs about the view, computed once per frame on the CPU.
struct View {
  int axis = 2;
  SlicePlanes planes;
  std::vector<double> positions;
  std::vector<int> order;
  double sliceSpacing = 1.0;
  glm::dvec3 forward;
  double additiveDepth = 1.0;
  double cueNear = 0.0, cueFar = 1.0;
};

std::array<glm::dvec3, 8> cellBoxCorners(const Volume& vol) {
  std::array<glm::dvec3, 8> c;
  const Dims& d = vol.dims();
  for (int i = 0; i < 8; ++i) {
    glm::dvec4 p((i & 1) ? d[0] - 0.5 : -0.5, (i & 2) ? d[1] - 0.5 : -0.5,
                 (i & 4) ? d[2] - 0.5 : -0.5, 1.0);
    c[i] = glm::dvec3(vol.worldFromVoxel() * p);
  }
  return c;
}

}  // namespace

struct TextureStackRenderer::State {
  const Volume* volume = nullptr;
  TransferFunction tf;
  double lo = 0.0, hi = 1.0;
  int brickLimit = 2;
  std::vector<glm::vec4> table;  // straight rgb, reference α over [lo, hi]
  Texture tfTexture;
  Program resolveProgram;
  VertexArray vao;
  std::map<int, Program> slicePrograms;  // by variant, compiled when first needed
  std::array<std::array<std::optional<Stack>, 3>, 3> stacks;  // [content][axis]
  Target accum, out;
  int lastAxis = -1;
  int lastSlices = 0;

  Result<void> uploadTf();
  Result<const Stack*> stack(Content content, int axis);
  Result<void> ensureTarget(Target& t, int w, int h, bool depth);
  View view(const Camera& camera, const RenderSettings& s) const;
  Result<GLuint> program(const RenderSettings& s, bool pre);
  void setFrameUniforms(GLuint p, const Camera& camera, const RenderSettings& s, const View& v);
  void drawSlices(GLuint p, const View& v, const Stack& data, const Stack* grad);
  void setBlending(CompositeMode mode);
};

namespace {

Texture makeArrayTexture(const BrickBox& b, Content content, const Volume& vol, double lo,
                         double hi, const std::vector<glm::vec4>& table, std::size_t& bytes) {
  Texture tex = makeTexture(GL_TEXTURE_2D_ARRAY);
  const GLuint id = tex.id();
  const int w = b.u.size(), h = b.v.size(), n = b.layers.size();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (content == Content::kScalar) {
    // The shader reads validity from green: a second channel only where some voxel is not
    // finite, otherwise green is swizzled to 1.
    const bool validity = vol.nonFiniteCount() > 0;
    glTextureStorage3D(id, 1, validity ? GL_RG16 : GL_R16, w, h, n);
    auto t = scalarTexels(vol, b, lo, hi, validity);
    glTextureSubImage3D(id, 0, 0, 0, 0, w, h, n, validity ? GL_RG : GL_RED, GL_UNSIGNED_SHORT,
                        t.data());
    if (!validity) glTextureParameteri(id, GL_TEXTURE_SWIZZLE_G, GL_ONE);
    bytes += t.size() * 2;
  } else if (content == Content::kClassified) {
    glTextureStorage3D(id, 1, GL_RGBA16, w, h, n);
    auto t = classifiedTexels(vol, b, lo, hi, table);
    glTextureSubImage3D(id, 0, 0, 0, 0, w, h, n, GL_RGBA, GL_UNSIGNED_SHORT, t.data());
    bytes += t.size() * 2;
  } else {
    glTextureStorage3D(id, 1, GL_RGB16_SNORM, w, h, n);
    auto t = gradientTexels(vol, b, lo, hi);
    glTextureSubImage3D(id, 0, 0, 0, 0, w, h, n, GL_RGB, GL_SHORT, t.data());
    bytes += t.size() * 2;
  }
  glTextureParameteri(id, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(id, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(id, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(id, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

}  // namespace

Result<const Stack*> TextureStackRenderer::State::stack(Content content, int axis) {
  auto& slot = stacks[static_cast<int>(content)][axis];
  if (slot) return &*slot;
  const Dims& d = volume->dims();
  const auto [ua, va] = planeAxes(axis);
  Stack s;
  s.u = splitAxis(static_cast<int>(d[ua]), brickLimit);
  s.v = splitAxis(static_cast<int>(d[va]), brickLimit);
  s.layers = splitAxis(static_cast<int>(d[axis]), brickLimit);
  for (const Span& l : s.layers) {
    for (const Span& v : s.v) {
      for (const Span& u : s.u) {
        BrickBox b{axis, u, v, l};
        s.bricks.push_back({b, makeArrayTexture(b, content, *volume, lo, hi, table, s.bytes)});
      }
    }
  }
  if (auto ok = checkGl("building a texture stack"); !ok) return std::unexpected(ok.error());
  slot = std::move(s);
  return &*slot;
}

Result<GLuint> TextureStackRenderer::State::program(const RenderSettings& s, bool pre) {
  const int mode = s.mode == CompositeMode::kDvr     ? kShaderDvr
                   : s.mode == CompositeMode::kMip   ? kShaderMip
                   : s.mode == CompositeMode::kMinip ? kShaderMinip
                                                     : kShaderAdditive;
  const int cue = s.depthCue.cue == DepthCue::kChromo  ? 1
                  : s.depthCue.cue == DepthCue::kAtmos ? 2
                                                       : 0;
  const int key = ((mode * 2 + (pre ? 1 : 0)) * 2 + (s.shading ? 1 : 0)) * 3 + cue;
  if (auto it = slicePrograms.find(key); it != slicePrograms.end()) return it->second.id();
  auto p = makeProgram(kSliceVertexShader, sliceFragmentSource(mode, pre, s.shading, cue));
  if (!p) return std::unexpected(p.error());
  return slicePrograms.emplace(key, std::move(*p)).first->second.id();
}

Result<void> TextureStackRenderer::State::uploadTf() {
  table = tf.bake(lo, hi, kTfSize, tf.referenceSpacing());
  tfTexture = makeTexture(GL_TEXTURE_1D);
  glTextureStorage1D(tfTexture.id(), 1, GL_RGBA32F, kTfSize);
  glTextureSubImage1D(tfTexture.id(), 0, 0, kTfSize, GL_RGBA, GL_FLOAT, table.data());
  glTextureParameteri(tfTexture.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(tfTexture.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTextureParameteri(tfTexture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  for (auto& s : stacks[static_cast<int>(Content::kClassified)]) s.reset();
  return checkGl("uploading the transfer function");
}

Result<void> TextureStackRenderer::State::ensureTarget(Target& t, int w, int h, bool depth) {
  if (t.fbo && t.width == w && t.height == h) return {};
  t = Target{};
  t.fbo = makeFramebuffer();
  t.colour = makeTexture(GL_TEXTURE_2D);
  glTextureStorage2D(t.colour.id(), 1, GL_RGBA32F, w, h);
  glNamedFramebufferTexture(t.fbo.id(), GL_COLOR_ATTACHMENT0, t.colour.id(), 0);
  if (depth) {
    t.depth = makeTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.depth.id(), 1, GL_DEPTH_COMPONENT32F, w, h);
    glNamedFramebufferTexture(t.fbo.id(), GL_DEPTH_ATTACHMENT, t.depth.id(), 0);
  }
  if (glCheckNamedFramebufferStatus(t.fbo.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    t = Target{};
    return makeError(ErrorCode::kGl, strf("cannot make a %d x %d float framebuffer", w, h));
  }
  t.width = w;
  t.height = h;
  return checkGl("making a framebuffer");
}

View TextureStackRenderer::State::view(const Camera& camera, const RenderSettings& s) const {
  View v;
  const glm::dmat4 worldFromCamera = glm::inverse(camera.cameraFromWorld);
  v.forward = glm::normalize(glm::dvec3(worldFromCamera * glm::dvec4(0, 0, -1, 0)));
  const glm::dmat4& wfv = volume->worldFromVoxel();
  v.axis = dominantAxis(v.forward, wfv);
  v.planes = slicePlanes(wfv, v.axis);
  const glm::dvec3 sp = volume->spacing();
  const double minSpacing = std::min({sp.x, sp.y, sp.z});
  const double step = std::max(s.sampleStep, 1e-3) * minSpacing;
  const int k = std::clamp(static_cast<int>(std::lround(v.planes.voxelDistance / step)), 1, 64);
  const int n = static_cast<int>(volume->dims()[v.axis]);
  const bool extreme = s.mode == CompositeMode::kMip || s.mode == CompositeMode::kMinip;
  v.positions = slicePositions(n, k, !extreme);
  v.sliceSpacing = v.planes.voxelDistance / k;
  const double eyeAlong = glm::dvec3(glm::inverse(wfv) * glm::dvec4(camera.eyeWorld(), 1))[v.axis];
  v.order = backToFront(v.positions, camera.isOrthographic(), glm::dot(v.forward, v.planes.normal),
                        eyeAlong);
  double fMin = 1e300, fMax = -1e300, dMin = 1e300, dMax = -1e300;
  for (const glm::dvec3& c : cellBoxCorners(*volume)) {
    const double f = glm::dot(c, v.forward);
    const double depth = -(camera.cameraFromWorld * glm::dvec4(c, 1)).z;
    fMin = std::min(fMin, f), fMax = std::max(fMax, f);
    dMin = std::min(dMin, depth), dMax = std::max(dMax, depth);
  }
  v.additiveDepth = s.additiveDepth > 0 ? s.additiveDepth : (fMax > fMin ? fMax - fMin : 1.0);
  // As dc::depthCueRange: the box's depth range, not behind the eye, overridable.
  v.cueNear = s.depthCue.nearDepth.value_or(std::max(dMin, 0.0));
  v.cueFar = s.depthCue.farDepth.value_or(dMax);
  return v;
}

void TextureStackRenderer::State::setFrameUniforms(GLuint p, const Camera& camera,
                                                   const RenderSettings& s, const View& v) {
  auto loc = [p](const char* name) { return glGetUniformLocation(p, name); };
  const glm::mat4 clipFromVoxel(camera.clipFromWorld() * volume->worldFromVoxel());
  const glm::mat4 worldFromVoxel(volume->worldFromVoxel());
  const glm::mat4 cameraFromWorld(camera.cameraFromWorld);
  const glm::mat3 normalFromVoxel(glm::transpose(glm::inverse(glm::dmat3(worldFromVoxel))));
  glProgramUniformMatrix4fv(p, loc("uClipFromVoxel"), 1, GL_FALSE, &clipFromVoxel[0][0]);
  glProgramUniformMatrix4fv(p, loc("uWorldFromVoxel"), 1, GL_FALSE, &worldFromVoxel[0][0]);
  glProgramUniformMatrix4fv(p, loc("uCameraFromWorld"), 1, GL_FALSE, &cameraFromWorld[0][0]);
  glProgramUniformMatrix3fv(p, loc("uNormalFromVoxel"), 1, GL_FALSE, &normalFromVoxel[0][0]);
  glProgramUniform1i(p, loc("uAxis"), v.axis);
  glProgramUniform1f(p, loc("uTfSize"), static_cast<float>(kTfSize));
  glProgramUniform1i(p, loc("uOrtho"), camera.isOrthographic() ? 1 : 0);
  const glm::vec3 eye(camera.eyeWorld()), fwd(v.forward), normal(v.planes.normal);
  glProgramUniform3fv(p, loc("uEye"), 1, &eye[0]);
  glProgramUniform3fv(p, loc("uViewDir"), 1, &fwd[0]);
  glProgramUniform3fv(p, loc("uSliceNormal"), 1, &normal[0]);
  glProgramUniform1f(p, loc("uSliceSpacing"), static_cast<float>(v.sliceSpacing));
  glProgramUniform1f(p, loc("uRefSpacing"), static_cast<float>(tf.referenceSpacing()));
  glProgramUniform1f(p, loc("uAdditiveScale"), static_cast<float>(1.0 / v.additiveDepth));
  const glm::vec4 phong(s.phong.ambient, s.phong.diffuse, s.phong.specular, s.phong.shininess);
  glProgramUniform4fv(p, loc("uPhong"), 1, &phong[0]);
  glProgramUniform1f(p, loc("uGradEps"), static_cast<float>(s.phong.gradientEpsilon));
  glProgramUniform1f(p, loc("uCueStrength"),
                     static_cast<float>(std::clamp(s.depthCue.strength, 0.0, 1.0)));
  glProgramUniform1f(p, loc("uCueNear"), static_cast<float>(v.cueNear));
  glProgramUniform1f(p, loc("uCueFar"), static_cast<float>(v.cueFar));
}

void TextureStackRenderer::State::setBlending(CompositeMode mode) {
  glEnable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_FALSE);
  switch (mode) {
    case CompositeMode::kDvr:  // back-to-front "over" on premultiplied colour
      glBlendEquation(GL_FUNC_ADD);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
      break;
    case CompositeMode::kAdditive:  // seed 004 Listing 4, the 1/n weight moved into the shader
      glBlendEquation(GL_FUNC_ADD);
      glBlendFunc(GL_ONE, GL_ONE);
      break;
    case CompositeMode::kMip:
    case CompositeMode::kMinip:  // the extreme value wins the depth test; of equal values the
      glDisable(GL_BLEND);       // nearest, as on a ray marched front to back
      glDepthFunc(GL_LEQUAL);
      glDepthMask(GL_TRUE);
      break;
  }
}

void TextureStackRenderer::State::drawSlices(GLuint p, const View& v, const Stack& data,
                                             const Stack* grad) {
  const GLint locSlice = glGetUniformLocation(p, "uSlice");
  const GLint locQuad = glGetUniformLocation(p, "uQuad");
  const GLint locTex = glGetUniformLocation(p, "uTexMap");
  const GLint locL0 = glGetUniformLocation(p, "uLayer0");
  const GLint locL1 = glGetUniformLocation(p, "uLayer1");
  const GLint locFrac = glGetUniformLocation(p, "uLayerFrac");
  const auto [ua, va] = planeAxes(v.axis);
  const auto nu = static_cast<int>(volume->dims()[ua]), nv = static_cast<int>(volume->dims()[va]);
  const int n = static_cast<int>(volume->dims()[v.axis]);
  auto lowEdge = [](const Span& s) { return s.first == 0 ? -0.5f : static_cast<float>(s.first); };
  auto highEdge = [](const Span& s, int count) {
    return s.last == count - 1 ? count - 0.5f : static_cast<float>(s.last);
  };
  glBindTextureUnit(2, tfTexture.id());
  for (int j : v.order) {
    const LayerPair lp = layersAt(v.positions[j], n);
    const int l = spanHolding(data.layers, lp.layer0, lp.layer1);
    const int first = data.layers[l].first;
    glProgramUniform1f(p, locSlice, static_cast<float>(v.positions[j]));
    glProgramUniform1f(p, locL0, static_cast<float>(lp.layer0 - first));
    glProgramUniform1f(p, locL1, static_cast<float>(lp.layer1 - first));
    glProgramUniform1f(p, locFrac, lp.frac);
    for (int vi = 0; vi < static_cast<int>(data.v.size()); ++vi) {
      for (int ui = 0; ui < static_cast<int>(data.u.size()); ++ui) {
        const Brick& b = data.at(l, vi, ui);
        glBindTextureUnit(0, b.texture.id());
        if (grad != nullptr) glBindTextureUnit(1, grad->at(l, vi, ui).texture.id());
        glProgramUniform4f(p, locQuad, lowEdge(b.box.u), highEdge(b.box.u, nu), lowEdge(b.box.v),
                           highEdge(b.box.v, nv));
        glProgramUniform4f(p, locTex, static_cast<float>(b.box.u.first),
                           static_cast<float>(b.box.v.first), 1.0f / b.box.u.size(),
                           1.0f / b.box.v.size());
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      }
    }
  }
}

TextureStackRenderer::TextureStackRenderer(std::unique_ptr<State> s) : s_(std::move(s)) {}
TextureStackRenderer::TextureStackRenderer(TextureStackRenderer&&) noexcept = default;
TextureStackRenderer& TextureStackRenderer::operator=(TextureStackRenderer&&) noexcept = default;
TextureStackRenderer::~TextureStackRenderer() = default;

Result<TextureStackRenderer> TextureStackRenderer::create(const Volume& volume,
                                                          const TransferFunction& tf,
                                                          const StackOptions& options) {
  if (volume.empty()) return badUsage("cannot render an empty volume");
  if (options.brickLimit != 0 && options.brickLimit < 2) {
    return badUsage(strf("brick limit %d is below 2", options.brickLimit));
  }
  auto s = std::make_unique<State>();
  s->volume = &volume;
  s->tf = tf;
  const auto range = volume.valueRange();
  s->lo = range[0];
  s->hi = range[1] > range[0] ? range[1] : range[0] + 1.0;
  GLint maxSize = 0, maxLayers = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSize);
  glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
  s->brickLimit = std::max(2, std::min(maxSize, maxLayers));
  if (options.brickLimit != 0) s->brickLimit = std::min(s->brickLimit, options.brickLimit);
  // Compile the default variant now so that a broken driver fails here, not mid-frame.
  if (auto p = s->program(RenderSettings{}, false); !p) return std::unexpected(p.error());
  auto resolve = makeProgram(kResolveVertexShader, kResolveFragmentShader);
  if (!resolve) return std::unexpected(resolve.error());
  s->resolveProgram = std::move(*resolve);
  s->vao = makeVertexArray();
  if (auto ok = s->uploadTf(); !ok) return std::unexpected(ok.error());
  return TextureStackRenderer(std::move(s));
}

Result<void> TextureStackRenderer::setTransferFunction(const TransferFunction& tf) {
  s_->tf = tf;
  return s_->uploadTf();
}

Result<void> TextureStackRenderer::draw(const Camera& camera, const RenderSettings& settings,
                                        const DrawTarget& target, const OpaqueGeometry& opaque) {
  if (camera.width < 1 || camera.height < 1) {
    return badUsage(strf("image size %d x %d is not positive", camera.width, camera.height));
  }
  if (!(settings.sampleStep > 0.0) || !std::isfinite(settings.sampleStep)) {
    return badUsage(strf("sample step %g is not a positive number", settings.sampleStep));
  }
  State& s = *s_;
  if (auto ok = s.ensureTarget(s.accum, camera.width, camera.height, true); !ok) return ok;
  const bool extreme =
      settings.mode == CompositeMode::kMip || settings.mode == CompositeMode::kMinip;
  const bool pre = settings.classification == Classification::kPre && !extreme;
  const View v = s.view(camera, settings);
  s.lastAxis = v.axis;
  s.lastSlices = static_cast<int>(v.positions.size());
  auto data = s.stack(pre ? Content::kClassified : Content::kScalar, v.axis);
  if (!data) return std::unexpected(data.error());
  const Stack* grad = nullptr;
  if (settings.shading) {
    auto g = s.stack(Content::kGradient, v.axis);
    if (!g) return std::unexpected(g.error());
    grad = *g;
  }
  glBindFramebuffer(GL_FRAMEBUFFER, s.accum.fbo.id());
  glViewport(0, 0, camera.width, camera.height);
  glDepthMask(GL_TRUE);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1.0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glBindVertexArray(s.vao.id());  // core profile: draws need a vertex array, also the hook's
  if (opaque) {
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    opaque(camera.clipFromWorld());
  }
  auto program = s.program(settings, pre);
  if (!program) return std::unexpected(program.error());
  s.setFrameUniforms(*program, camera, settings, v);
  s.setBlending(settings.mode);
  glUseProgram(*program);
  glBindVertexArray(s.vao.id());  // the hook may have bound its own
  s.drawSlices(*program, v, **data, grad);
  glDisable(GL_BLEND);
  glDisable(GL_DEPTH_TEST);
  glDepthMask(GL_TRUE);
  // Resolve: the accumulated premultiplied colour over the background, as straight RGBA.
  glBindFramebuffer(GL_FRAMEBUFFER, target.fbo);
  glViewport(target.x, target.y, camera.width, camera.height);
  glUseProgram(s.resolveProgram.id());
  const GLuint rp = s.resolveProgram.id();
  glProgramUniform2i(rp, glGetUniformLocation(rp, "uOrigin"), target.x, target.y);
  glProgramUniform1i(rp, glGetUniformLocation(rp, "uClampAccum"),
                     settings.mode == CompositeMode::kAdditive ? 1 : 0);
  const glm::vec4 bg(settings.background);
  glProgramUniform4fv(rp, glGetUniformLocation(rp, "uBackground"), 1, &bg[0]);
  glBindTextureUnit(0, s.accum.colour.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glBindVertexArray(0);
  glUseProgram(0);
  return checkGl("drawing the texture stack");
}

Result<Image> TextureStackRenderer::render(const Camera& camera, const RenderSettings& settings,
                                           const OpaqueGeometry& opaque) {
  if (camera.width < 1 || camera.height < 1) {
    return badUsage(strf("image size %d x %d is not positive", camera.width, camera.height));
  }
  if (auto ok = s_->ensureTarget(s_->out, camera.width, camera.height, false); !ok) {
    return std::unexpected(ok.error());
  }
  if (auto ok = draw(camera, settings, {s_->out.fbo.id(), 0, 0}, opaque); !ok) {
    return std::unexpected(ok.error());
  }
  Image img = readColour(s_->out.fbo.id(), camera.width, camera.height);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  return img;
}

std::size_t TextureStackRenderer::textureBytes() const {
  std::size_t bytes = kTfSize * sizeof(glm::vec4);
  for (const auto& byContent : s_->stacks) {
    for (const auto& st : byContent) {
      if (st) bytes += st->bytes;
    }
  }
  return bytes;
}

int TextureStackRenderer::stacksBuilt() const {
  int n = 0;
  for (const auto& byContent : s_->stacks) {
    for (const auto& st : byContent) n += st ? 1 : 0;
  }
  return n;
}

int TextureStackRenderer::brickLimit() const {
  return s_->brickLimit;
}
int TextureStackRenderer::lastAxis() const {
  return s_->lastAxis;
}
int TextureStackRenderer::lastSliceCount() const {
  return s_->lastSlices;
}

}  // namespace dc::volume::gl
