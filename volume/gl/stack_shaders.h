// GLSL 4.50 sources of the texture-stack renderer.
#pragma once

#include <string>

namespace dc::volume::gl {

// Mode numbers shared with the shaders (uMode).
inline constexpr int kShaderDvr = 0;
inline constexpr int kShaderMip = 1;
inline constexpr int kShaderMinip = 2;
inline constexpr int kShaderAdditive = 3;

// One textured slice quad of one brick, placed in voxel space; attributeless (gl_VertexID).
extern const char* const kSliceVertexShader;
// Classification, shading, opacity correction, depth cues and per-mode output of one sample,
// without its #version line and variant defines (MODE, PRE, SHADE, CUE).
extern const char* const kSliceFragmentShader;
// The complete fragment shader of one variant: mode kShader*, cue 0 none, 1 chromo, 2 atmos.
[[nodiscard]] std::string sliceFragmentSource(int mode, bool pre, bool shade, int cue);
// A full-screen triangle.
extern const char* const kResolveVertexShader;
// Premultiplied accumulation → clamp (additive), over the background, straight RGBA.
extern const char* const kResolveFragmentShader;

}  // namespace dc::volume::gl
