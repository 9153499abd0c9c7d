// The seed's texture-stack volume renderer (seed 004 §5.2.3–5.2.5) on OpenGL 4.5 core.
//
// Three axis-aligned stacks of 2D slices (each a set of 2D array textures), each built the first
// time a view needs it and then kept; the stack whose slices face the view most is drawn back to
// front with blending: DVR ("over"), MIP / MinIP (the extreme value wins the depth test) and
// weighted additive projection. Pre-classification stores classified (α·rgb, α) texels and
// interpolates them; post-classification interpolates the scalar and looks the transfer
// function up per fragment. Slices between voxel planes (RenderSettings::sampleStep < 1) blend
// the two neighbouring planes. Sizes are kept as they are (no padding); a volume larger than
// the brick limit (GL_MAX_TEXTURE_SIZE, GL_MAX_ARRAY_TEXTURE_LAYERS or a configured one) is
// split into bricks that share their boundary voxel. MIP and MinIP find the extreme scalar and
// classify it (as the ray caster does), so they always use the scalar stack.
#pragma once

#include <functional>
#include <memory>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/image.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume::gl {

struct StackOptions {
  // Largest brick side in texels (≥ 2); 0: the context's GL_MAX_TEXTURE_SIZE and
  // GL_MAX_ARRAY_TEXTURE_LAYERS. Tests set it small to exercise bricking.
  int brickLimit = 0;
};

// Draws opaque geometry (the viewer's 3D cursor) into the renderer's accumulation buffer
// before the slices: colour premultiplied with alpha 1, depth written. Slices behind it are
// then hidden by the depth test and slices in front blend over it (DVR and additive; in MIP
// and MinIP it is drawn but the extreme-value depth test does not respect it). It is called
// with the accumulation framebuffer and viewport bound, depth test on: it must leave the
// framebuffer binding alone; it may bind its own program and vertex array.
using OpaqueGeometry = std::function<void(const glm::dmat4& clipFromWorld)>;

// Where draw() puts the image: a framebuffer (0: the default one) and the lower-left corner
// of the camera.width × camera.height viewport in it (GL window coordinates).
struct DrawTarget {
  unsigned fbo = 0;
  int x = 0;
  int y = 0;
};

class TextureStackRenderer {
 public:
  // Needs a current GL 4.5 context (loaded), which must stay current while the renderer is
  // used and destroyed. The volume must outlive the renderer: stacks are built from it lazily.
  [[nodiscard]] static Result<TextureStackRenderer> create(const Volume& volume,
                                                           const TransferFunction& tf,
                                                           const StackOptions& options = {});
  TextureStackRenderer(TextureStackRenderer&&) noexcept;
  TextureStackRenderer& operator=(TextureStackRenderer&&) noexcept;
  ~TextureStackRenderer();

  // Takes effect on the next frame; pre-classified stacks are rebuilt when next needed.
  [[nodiscard]] Result<void> setTransferFunction(const TransferFunction& tf);

  // Renders camera.width × camera.height straight RGBA (row 0 at the top).
  [[nodiscard]] Result<Image> render(const Camera& camera, const RenderSettings& settings,
                                     const OpaqueGeometry& opaque = {});
  // Renders into the target's viewport, writing straight RGBA (the background included);
  // leaves blending and depth test off and the target framebuffer bound.
  [[nodiscard]] Result<void> draw(const Camera& camera, const RenderSettings& settings,
                                  const DrawTarget& target, const OpaqueGeometry& opaque = {});

  // Bytes of volume data held in textures now (stacks, gradients, transfer function).
  [[nodiscard]] std::size_t textureBytes() const;
  // Stacks built so far (scalar, pre-classified and gradient stacks counted separately).
  [[nodiscard]] int stacksBuilt() const;
  // The brick limit in use and the stack axis of the last frame.
  [[nodiscard]] int brickLimit() const;
  [[nodiscard]] int lastAxis() const;
  [[nodiscard]] int lastSliceCount() const;

 private:
  struct State;
  explicit TextureStackRenderer(std::unique_ptr<State> s);
  std::unique_ptr<State> s_;
};

}  // namespace dc::volume::gl
