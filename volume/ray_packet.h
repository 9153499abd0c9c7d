// The packet ray march (internal to raycaster.cpp): up to eight rays marched together in the
// lanes of AVX2+FMA registers, each lane at its own sample (masked lanes), for the hook-free
// path. Compiled in its own translation unit with the target attribute only, so the build
// never requires the build machine's ISA; RayCaster picks it at run time and keeps the scalar
// march (ray_march.h) as the fallback and the reference.
#pragma once

#include "volume/ray_march.h"
#include "volume/render_settings.h"
#include "volume/volume.h"

namespace dc::volume::detail {

inline constexpr int kPacketLanes = 8;

// Marches rays[0, n) (n ≤ kPacketLanes, all meeting the volume) and writes each one's
// premultiplied RGBA before the background to out[i], as RayMarch::run does.
using PacketMarch = void (*)(const MarchSetup& setup, const Volume& volume, const RayInput* rays,
                             int n, glm::vec4* out, MarchCounters& counters);

// The AVX2+FMA march for this stored type and mode, or null where it does not apply (the
// compiler cannot target AVX2, the CPU lacks it, pre-classification, more than 2^31 voxels).
[[nodiscard]] PacketMarch packetMarchAvx2(ScalarType type, CompositeMode mode,
                                          Classification classification, const Volume& volume);

// Test entry points to the probe's lane arithmetic (false, nothing written, without AVX2):
// seed 001's pq-norm of n points (superquadric.h's pqNorm), and 1 − (1 − a)^f for a > 0, f ≥ 0.
bool pqNormAvx2(const glm::vec3* pts, int n, float p, float q, float* out);
bool scaleOpacityAvx2(const float* a, const float* f, int n, float* out);

// Whether this CPU runs AVX2 and FMA (__builtin_cpu_supports).
[[nodiscard]] bool cpuHasAvx2();

}  // namespace dc::volume::detail
