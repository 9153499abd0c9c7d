#include "volume/gl/stack_shaders.h"

#include "volume/base/format.h"

namespace dc::volume::gl {

const char* const kSliceVertexShader = R"(#version 450 core
uniform mat4 uClipFromVoxel;
uniform mat4 uWorldFromVoxel;
uniform int uAxis;     // the stack axis: slices are planes of constant voxel coordinate uAxis
uniform float uSlice;  // that coordinate
uniform vec4 uQuad;    // u0, u1, v0, v1: the quad's extent in voxel coordinates
uniform vec4 uTexMap;  // first u and v voxel of the brick, 1/width, 1/height
out vec2 vTex;
out vec3 vWorld;
void main() {
  vec2 c = vec2(gl_VertexID & 1, gl_VertexID >> 1);
  float u = mix(uQuad.x, uQuad.y, c.x);
  float v = mix(uQuad.z, uQuad.w, c.y);
  vec3 p = uAxis == 0 ? vec3(uSlice, u, v) : (uAxis == 1 ? vec3(u, uSlice, v) : vec3(u, v, uSlice));
  vTex = vec2((u - uTexMap.x + 0.5) * uTexMap.z, (v - uTexMap.y + 0.5) * uTexMap.w);
  vWorld = (uWorldFromVoxel * vec4(p, 1.0)).xyz;
  gl_Position = uClipFromVoxel * vec4(p, 1.0);
}
)";

const char* const kSliceFragmentShader = R"(
in vec2 vTex;
in vec3 vWorld;
layout(binding = 0) uniform sampler2DArray uData;  // scalar (r, validity g) or pre-classified (α·rgb, α)
layout(binding = 1) uniform sampler2DArray uGrad;  // normalised-value gradient per voxel
layout(binding = 2) uniform sampler1D uTf;         // straight rgb, reference α
uniform float uTfSize;
uniform float uLayer0;
uniform float uLayer1;
uniform float uLayerFrac;
// Specialised per variant (see sliceFragmentSource): no run-time branching on these.
const int uMode = MODE;
const bool uPre = PRE != 0;
const bool uShade = SHADE != 0;
const int uCue = CUE;  // 0 none, 1 chromostereopsis, 2 atmospheric
uniform bool uOrtho;
uniform vec3 uEye;
uniform vec3 uViewDir;
uniform vec3 uSliceNormal;
uniform float uSliceSpacing;  // world distance between neighbouring slices
uniform float uRefSpacing;    // the transfer function's reference spacing Δs₀
uniform float uAdditiveScale; // 1/D of weighted additive projection
uniform mat3 uNormalFromVoxel;
uniform vec4 uPhong;          // ambient, diffuse, specular, shininess
uniform float uGradEps;
uniform float uCueStrength;
uniform float uCueNear;
uniform float uCueFar;
uniform mat4 uCameraFromWorld;
out vec4 outColour;

// The chromostereopsis ramp, red (near) to violet (far): dc::depthCueSpectrum.
vec3 spectrum(float t) {
  const vec3 stops[6] = vec3[6](vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0), vec3(0, 1, 1),
                                vec3(0, 0, 1), vec3(0.5, 0, 1));
  float x = clamp(t, 0.0, 1.0) * 5.0;
  int i = min(int(floor(x)), 4);
  return mix(stops[i], stops[i + 1], x - float(i));
}

vec4 fetch(sampler2DArray s) {
  return mix(texture(s, vec3(vTex, uLayer0)), texture(s, vec3(vTex, uLayer1)), uLayerFrac);
}

void main() {
  vec3 rayDir = uOrtho ? uViewDir : normalize(vWorld - uEye);
  // The ray crosses the gap between two slices over this length (seed 004 §5.2.2 correction).
  float ds = uSliceSpacing / max(abs(dot(rayDir, uSliceNormal)), 1e-3);
  float value = 0.0;
  vec4 c;  // opacity-weighted colour at the reference spacing
  if (uPre) {
    c = fetch(uData);
  } else {
    vec2 texel = fetch(uData).rg;
    // Green is the validity: below 1 where the sample reads a non-finite voxel, which lies
    // outside the data and contributes nothing (README, "Volumes").
    if (texel.g < 0.999) discard;
    value = clamp(texel.r, 0.0, 1.0);
    vec4 t = texture(uTf, (value * (uTfSize - 1.0) + 0.5) / uTfSize);
    c = vec4(t.rgb * t.a, t.a);
  }
  if (uShade && c.a > 0.0) {
    vec3 g = fetch(uGrad).xyz;
    if (length(g) >= uGradEps) {
      // Blinn–Phong with a headlight, two-sided: h = l, so n·h = n·l.
      float d = abs(dot(normalize(uNormalFromVoxel * g), -rayDir));
      c.rgb = c.rgb * (uPhong.x + uPhong.y * d) + c.a * uPhong.z * pow(d, uPhong.w);
    }
  }
  if (uCue != 0) {
    float depth = -(uCameraFromWorld * vec4(vWorld, 1.0)).z;
    float range = uCueFar - uCueNear;
    float t = range > 0.0 ? clamp((depth - uCueNear) / range, 0.0, 1.0) : 0.0;
    if (uCue == 1) c.rgb *= mix(vec3(1.0), spectrum(t), uCueStrength);
    else c.rgb *= 1.0 - uCueStrength * t;
  }
  if (uMode == 0) {
    // α' = 1 − (1 − α)^(Δs/Δs₀), with α·rgb scaled by the same factor.
    float a = c.a >= 1.0 ? 1.0 : 1.0 - exp((ds / uRefSpacing) * log(1.0 - c.a));
    outColour = c.a > 0.0 ? c * (a / c.a) : vec4(0.0);
  } else if (uMode == 3) {
    outColour = c * (ds * uAdditiveScale);
  } else {
    outColour = c;
  }
#if MODE == 1 || MODE == 2
  // The depth test keeps the extreme value: the largest value is nearest for MIP. Only these
  // variants write gl_FragDepth, so the others keep early depth tests against geometry.
  gl_FragDepth = uMode == 1 ? 0.5 * (1.0 - value) : 0.5 * value;
#endif
}
)";

std::string sliceFragmentSource(int mode, bool pre, bool shade, int cue) {
  return strf(
             "#version 450 core\n#define MODE %d\n#define PRE %d\n#define SHADE %d\n#define CUE "
             "%d\n",
             mode, pre ? 1 : 0, shade ? 1 : 0, cue) +
         kSliceFragmentShader;
}

const char* const kResolveVertexShader = R"(#version 450 core
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2);
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}
)";

const char* const kResolveFragmentShader = R"(#version 450 core
layout(binding = 0) uniform sampler2D uAccum;
uniform ivec2 uOrigin;  // the viewport's lower-left corner in the target
uniform bool uClampAccum;
uniform vec4 uBackground;  // straight RGBA
out vec4 outColour;
void main() {
  vec4 acc = texelFetch(uAccum, ivec2(gl_FragCoord.xy) - uOrigin, 0);
  if (uClampAccum) acc = min(acc, vec4(1.0));
  acc.a = clamp(acc.a, 0.0, 1.0);
  vec3 p = acc.rgb + (1.0 - acc.a) * uBackground.a * uBackground.rgb;
  float a = acc.a + (1.0 - acc.a) * uBackground.a;
  outColour = a > 0.0 ? vec4(clamp(p / a, 0.0, 1.0), a) : vec4(0.0);
}
)";

}  // namespace dc::volume::gl
