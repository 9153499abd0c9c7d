// The CPU reference ray caster (issue 3): the same transfer functions, compositing modes,
// classification, shading and cameras as the texture stack, multi-threaded over image tiles,
// with early ray termination and empty-space skipping. It is also the engine for the seeds'
// focus+context techniques (000, 001, 003): SampleHooks are called at every sample, so a
// technique changes classification, weighting or shading without touching the loop; without
// hooks an inlined fast path runs.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>

#include <glm/glm.hpp>

#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/empty_space.h"
#include "volume/image.h"
#include "volume/render_settings.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume {

struct NativeProbe;  // volume/probe_shading.h

// What a hook sees at one sample. Colours are premultiplied: (α·r, α·g, α·b, α).
struct SampleContext {
  glm::vec3 voxel;      // position in voxel coordinates (voxel centres at integers)
  glm::vec3 world;      // position in world coordinates
  float t;              // distance from the ray's origin on the near plane, world units
  float depth;          // camera-space depth (along −z)
  float value;          // interpolated physical value
  float stepFraction;   // this sample's segment length / Δs (1 but for a ray's last sample)
  float transmittance;  // DVR: transmittance in front of this sample (1 for other modes)
  int px, py;           // pixel
  int thread;           // worker index in [0, threads): for per-thread accumulators
  int index;            // sample index along the ray from 0 at the entry; −1 for MIP/MinIP
};

// A DVR or additive ray before its first sample: count samples, sample k (k < count − 1) at
// t = tEnter + (k + ½)·dt, the last (partial) one halfway between its start and tExit.
struct RaySamples {
  glm::vec3 originWorld, dirWorld;  // world position = originWorld + t·dirWorld
  float tEnter, tExit, dt;
  int count;
  int px, py, thread;
  [[nodiscard]] float sampleT(int k) const {
    if (k < count - 1) return tEnter + (static_cast<float>(k) + 0.5f) * dt;
    const float full = static_cast<float>(count - 1);
    const float frac = std::clamp((tExit - tEnter - full * dt) / dt, 0.0f, 1.0f);
    return tEnter + (full + 0.5f * frac) * dt;
  }
  [[nodiscard]] glm::vec3 world(int k) const { return originWorld + dirWorld * sampleT(k); }
};

// Per-sample callables; each is optional. They run concurrently on several threads.
// Order at a sample: classify → weight → shade (or the built-in Phong) → depth cue →
// composite → composited. For MIP/MinIP the extreme sample is classified after the ray.
struct SampleHooks {
  // Classification: receives the transfer function's result (premultiplied, α corrected for
  // the step in DVR, reference α otherwise) and may replace it (seed 003's A'(x)).
  std::function<void(const SampleContext&, glm::vec4& rgba)> classify;
  // Weighting: a factor on opacity and colour, e.g. seed 000's ROI weight ω'. Applied to the
  // opacity as 1 − (1 − α)^w in DVR (so it composes with the step correction), linearly
  // otherwise; w ≥ 0.
  std::function<float(const SampleContext&)> weight;
  // Shading: replaces the built-in Phong when set (called whenever shading is on or
  // needsGradient); gradient in physical units per world unit.
  std::function<void(const SampleContext&, const glm::vec3& gradient, glm::vec4& rgba)> shade;
  // After compositing the sample: what was added and the accumulated premultiplied RGBA
  // (seed 003's visibility histograms, seed 000's stored C_L, T_L).
  std::function<void(const SampleContext&, const glm::vec4& sample, const glm::vec4& accum)>
      composited;
  // Before the first and after the last sample of each pixel's ray (result before background).
  std::function<void(int px, int py, int thread)> beginRay;
  std::function<void(int px, int py, int thread, const glm::vec4& result)> endRay;
  // DVR/additive: the samples [first, last) of the ray to take, others are left out (seed
  // 000's supplemental pass marches only the ROI's stretch; its base pass learns the count).
  // Unset: the whole ray. Called after beginRay, only for rays that meet the volume.
  std::function<std::pair<int, int>(const RaySamples&)> samples;
  // Hooks that can make a transparent sample visible must turn off empty-space skipping.
  bool mayRaiseOpacity = false;
  bool needsGradient = false;  // call shade with a gradient even when shading is off
  // Never stop a ray early (seed 000's base pass stores what lies behind opaque samples).
  bool wholeRay = false;
  // Seed 001's probe, whose own `samples` and `shade` these hooks carry: with no other
  // callable set (and DVR or additive), the packet march evaluates it in its lanes.
  std::shared_ptr<const NativeProbe> probe;
  // Whether any callable is set (the fast path runs otherwise).
  [[nodiscard]] bool any() const {
    return classify || weight || shade || composited || beginRay || endRay || samples;
  }
};

struct RenderStats {
  std::int64_t rays = 0;     // rays that met the volume
  std::int64_t samples = 0;  // samples taken (skipped ones not counted)
  std::int64_t skippedCells = 0;
  std::int64_t packetRays = 0;  // of those, the rays marched in packets (RayIsa::kAvx2)
  double milliseconds = 0;      // wall clock of render()
  double cpuMilliseconds = 0;   // CPU time of the worker threads, summed (less noisy)
};

// Which march renders hook-free frames and seed 001's probe (SampleHooks::probe): the scalar
// one (the reference and the fallback) or packets of 8 rays in AVX2+FMA lanes. Other hooks
// always take the scalar march; so do pre-classification and CPUs without AVX2+FMA.
enum class RayIsa { kScalar, kAvx2 };
[[nodiscard]] std::string_view toString(RayIsa isa);
// "scalar" or "avx2"; nullopt otherwise.
[[nodiscard]] std::optional<RayIsa> parseRayIsa(std::string_view s);
// Whether this CPU runs the march (__builtin_cpu_supports).
[[nodiscard]] bool isaSupported(RayIsa isa);
// What a new RayCaster uses: the environment's DEPTHCUE_ISA (scalar|avx2) where set and
// supported, the fastest supported one otherwise.
[[nodiscard]] RayIsa defaultRayIsa();

// Holds the per-volume acceleration structure (built once) and the per-transfer-function
// cell visibility (rebuilt when the transfer function changes). The volume must outlive it.
class RayCaster {
 public:
  RayCaster(const Volume& volume, TransferFunction tf, int threads = 0);

  void setTransferFunction(TransferFunction tf);
  [[nodiscard]] const TransferFunction& transferFunction() const { return tf_; }
  [[nodiscard]] const Volume& volume() const { return volume_; }

  // Renders an RGBA float image of camera.width × camera.height (straight alpha).
  [[nodiscard]] Result<Image> render(const Camera& camera, const RenderSettings& settings,
                                     const SampleHooks& hooks = {},
                                     RenderStats* stats = nullptr) const;

  // Bytes held beyond the volume itself (min-max grid and tables).
  [[nodiscard]] std::size_t extraBytes() const;

  // Forces a march (benches, tests); one this CPU lacks falls back to the scalar march.
  void setIsa(RayIsa isa) { isa_ = isa; }
  [[nodiscard]] RayIsa isa() const { return isa_; }

 private:
  const Volume& volume_;
  TransferFunction tf_;
  MinMaxGrid grid_;
  std::vector<std::uint8_t> visible_;   // per cell, for tf_
  std::vector<std::uint8_t> distance_;  // per cell, to the nearest visible one
  std::array<double, 2> range_{0, 1};
  RayIsa isa_ = defaultRayIsa();
};

// One-shot convenience: builds a RayCaster and renders.
[[nodiscard]] Result<Image> renderRayCast(const Volume& volume, const TransferFunction& tf,
                                          const Camera& camera, const RenderSettings& settings,
                                          const SampleHooks& hooks = {});

}  // namespace dc::volume
