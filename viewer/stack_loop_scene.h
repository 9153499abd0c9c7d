// The volume scene drawn live by the seed's texture stack (seed 004 §5.2.3–5.2.6): nothing is
// precomputed; every display frame renders each shown eye with the rig of the current rocking
// angle, draws the 3D cursor and markers into each eye at their depth (the part of the volume in
// front of that depth covers them, in every compositing mode, as the ray-cast path does it:
// viewer/cursor.h) and composes the eyes for the output mode.
#pragma once

#include <cstdio>
#include <memory>

#include "viewer/cursor.h"
#include "viewer/loop_scene.h"
#include "viewer/volume_scene.h"
#include "volume/base/result.h"
#include "volume/gl/texture_stack_renderer.h"
#include "volume/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::viewer {

class LiveStackScene {
 public:
  // Needs a current GL 4.5 context that stays current while the result is used. The scene
  // (its rig, output mode, cue, render settings, cursor styles) and the volume outlive it.
  [[nodiscard]] static Result<std::unique_ptr<LiveStackScene>> create(
      const VolumeScene& scene, const volume::Volume& volume, const volume::TransferFunction& tf);

  // The eyes the scene shows at rocking angle spinDeg (motion-only: the centre eye in `left`;
  // a mono mode: that eye alone), with the cursor (may be null) and its markers drawn in.
  [[nodiscard]] Result<void> renderEyes(double spinDeg, const Cursor3D* cursor, volume::Image& left,
                                        volume::Image& right);
  // The same composed for the scene's output mode (not quad-buffer).
  [[nodiscard]] Result<void> renderComposed(double spinDeg, const Cursor3D* cursor,
                                            volume::Image& out);
  // What lies in front of camera depth depthLimit over a window: the stack's slices nearer
  // than that depth, accumulated as the ray caster's FrontLayer is.
  [[nodiscard]] Result<FrontLayer> frontLayer(const volume::Camera& camera, glm::ivec2 origin,
                                              glm::ivec2 size, double depthLimit);
  [[nodiscard]] const VolumeScene& scene() const { return scene_; }

 private:
  LiveStackScene(const VolumeScene& scene, volume::gl::TextureStackRenderer stack);
  [[nodiscard]] Result<void> renderEye(const StereoRig& rig, Eye eye, const Cursor3D* cursor,
                                       volume::Image& out);
  const VolumeScene& scene_;
  volume::gl::TextureStackRenderer stack_;
  volume::Image left_, right_;
};

// The loop's view of a live stack scene (`depthcue view --renderer stack`, the study's volume
// trials): prepare() draws nothing ahead; each presented frame is rendered at the moment's
// rocking angle. The scene (which must outlive the result) may change mode and cue.
[[nodiscard]] std::unique_ptr<LoopScene> makeStackLoopScene(VolumeScene& scene,
                                                            std::unique_ptr<LiveStackScene> live,
                                                            std::FILE* log);

}  // namespace dc::viewer
