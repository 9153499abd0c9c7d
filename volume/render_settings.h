// Render settings shared by every volume renderer (CPU ray caster, GL texture stack, viewer).
// They fix what an image means, so that two renderers given the same settings, volume,
// transfer function and camera agree up to sampling error (seed 004 §5.2).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/enum_names.h"

namespace dc::volume {

// How the samples along a ray become one pixel (seed 004 §5.2.1, eq. 3–4 and Listing 4).
//  kDvr       front-to-back "over": C += T·α·c, T *= 1 − α, with α corrected for the step.
//  kMip       the sample of largest data value along the ray, classified: (α·c, α) with α the
//             transfer function's reference opacity (not step-corrected).
//  kMinip     the same with the smallest data value (only samples inside the volume count).
//  kAdditive  weighted additive projection (X-ray-like): (Σ α·c·Δs, Σ α·Δs) / D, clamped to 1,
//             with α the reference opacity and D = RenderSettings::additiveDepth, or when that
//             is ≤ 0 the extent of the volume's bounding box along the camera's view axis (so a
//             face-on texture stack of n slices weighting each slice 1/n gives the same sum).
// Every result is opacity-weighted colour A·rgb and coverage A, then put over the background:
// P = A·rgb + (1 − A)·bg.a·bg.rgb, a = A + (1 − A)·bg.a; the image stores straight RGBA
// (P/a where a > 0), which with the default opaque background is P itself.
enum class CompositeMode { kDvr, kMip, kMinip, kAdditive };

// Post: interpolate the scalar, then look up the transfer function. Pre: look up the transfer
// function at the voxels and interpolate opacity-weighted colour (α·rgb, α) trilinearly, then
// correct the interpolated α for the step (and scale α·rgb by the same factor).
enum class Classification { kPre, kPost };

// Blinn–Phong with a headlight (light at the eye, along each ray), two-sided, from the
// gradient of the scalar field by central differences (one voxel each way, in voxel space,
// mapped to world by the inverse transpose of worldFromVoxel):
//   c' = c·(ambient + diffuse·|n·l|) + specular·|n·h|^shininess,  n = ∇f/|∇f|, h = l here.
// Where |∇f| is below gradientEpsilon (relative to the value range per voxel) the sample is
// left unshaded: c' = c. Opacity is never changed by shading.
struct PhongParams {
  double ambient = 0.3;
  double diffuse = 0.7;
  double specular = 0.2;
  double shininess = 24.0;
  double gradientEpsilon = 1e-6;
  bool operator==(const PhongParams&) const = default;
};

// Depth cues applied to each sample's colour before compositing, so they work with every
// compositing mode (seed 004 §5.2.5). t = (depth − near)/(far − near) clamped to [0, 1], depth
// the camera-space distance along −z; near/far are the bounding box's nearest and farthest
// corner depths unless given (seed: "the bounding box is used as an indication of the range").
//  kChromo  c' = c ⊙ mix(1, spectrum(t), strength); spectrum runs red (t = 0, near) through
//           yellow, green, cyan, blue to violet (t = 1, far): depthCueSpectrum below.
//  kAtmos   c' = c·(1 − strength·t): darker with depth, monotone (opacity unchanged).
enum class DepthCue { kNone, kChromo, kAtmos };

struct DepthCueSettings {
  DepthCue cue = DepthCue::kNone;
  double strength = 1.0;            // [0, 1]; chromo default 1, atmos commonly 0.6–0.8
  std::optional<double> nearDepth;  // camera-space depth, overrides the bounding box
  std::optional<double> farDepth;
  bool operator==(const DepthCueSettings&) const = default;
};

struct RenderSettings {
  CompositeMode mode = CompositeMode::kDvr;
  Classification classification = Classification::kPost;
  bool shading = false;
  PhongParams phong;
  // Distance between samples along a ray as a fraction of the smallest voxel spacing
  // (0.5 = two samples per voxel). Opacities are corrected to it from the transfer
  // function's reference spacing: α' = 1 − (1 − α)^(Δs/Δs₀).
  double sampleStep = 0.5;
  DepthCueSettings depthCue;
  glm::dvec4 background{0.0, 0.0, 0.0, 1.0};  // straight (not premultiplied) RGBA
  double additiveDepth = 0.0;                 // D of kAdditive in world units; ≤ 0: automatic
  // Early ray termination (DVR): stop once accumulated opacity reaches this; 1 disables.
  double terminationOpacity = 0.99;
  bool emptySpaceSkipping = true;
  int threads = 0;  // CPU renderers: 0 = all hardware threads
  bool operator==(const RenderSettings&) const = default;
};

// The chromostereopsis ramp: t = 0 red, 0.2 yellow, 0.4 green, 0.6 cyan, 0.8 blue,
// 1 violet (0.5, 0, 1), linear between.
[[nodiscard]] glm::dvec3 depthCueSpectrum(double t);

inline constexpr EnumNames<CompositeMode, 4> kCompositeModeNames{{
    {CompositeMode::kDvr, "dvr"},
    {CompositeMode::kMip, "mip"},
    {CompositeMode::kMinip, "minip"},
    {CompositeMode::kAdditive, "additive"},
}};
inline constexpr EnumNames<Classification, 2> kClassificationNames{{
    {Classification::kPre, "pre"},
    {Classification::kPost, "post"},
}};
inline constexpr EnumNames<DepthCue, 3> kDepthCueNames{{
    {DepthCue::kNone, "none"},
    {DepthCue::kChromo, "chromo"},
    {DepthCue::kAtmos, "atmos"},
}};

[[nodiscard]] std::string_view toString(CompositeMode m);
[[nodiscard]] std::string_view toString(Classification c);
[[nodiscard]] std::string_view toString(DepthCue d);
[[nodiscard]] std::optional<CompositeMode> parseCompositeMode(std::string_view s);
[[nodiscard]] std::optional<Classification> parseClassification(std::string_view s);
[[nodiscard]] std::optional<DepthCue> parseDepthCue(std::string_view s);

}  // namespace dc::volume
