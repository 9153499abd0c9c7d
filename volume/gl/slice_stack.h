// The geometry of an axis-aligned slice stack (seed 004 §5.2.3–5.2.4), as plain functions
// testable without a GL context: brick spans, slice positions, the stack a view uses, the
// back-to-front order, and the texels of one brick.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace dc::volume::gl {

// Inclusive voxel index range [first, last] of one brick along one axis.
struct Span {
  int first = 0;
  int last = 0;
  [[nodiscard]] int size() const { return last - first + 1; }
};

// Splits n voxels into spans of at most `limit` voxels (limit ≥ 2) in which neighbours share
// their boundary voxel, so linear interpolation anywhere needs one brick only. No padding.
[[nodiscard]] std::vector<Span> splitAxis(int n, int limit);

// The in-plane axes (u, v) of the stack whose slices are perpendicular to `axis`.
[[nodiscard]] std::array<int, 2> planeAxes(int axis);

// Slice positions (voxel coordinate along the stack axis) for k slices per voxel. Tiling (DVR,
// additive): p_j = −½ + (j + ½)/k, j = 0 .. n·k − 1, so the slices tile the cell box [−½, n − ½]
// evenly, each standing for 1/k of a voxel, and k = 1 puts one slice on every voxel plane.
// Not tiling (MIP, MinIP: every voxel plane must be sampled): p_j = j/k, j = 0 .. (n − 1)·k.
[[nodiscard]] std::vector<double> slicePositions(int n, int slicesPerVoxel, bool tiling = true);

// The two voxel planes around position p (clamped to the edge) and the fraction between them.
struct LayerPair {
  int layer0 = 0;
  int layer1 = 0;
  float frac = 0.0f;
};
[[nodiscard]] LayerPair layersAt(double p, int n);
// The span (index into spans) holding both layers; the first such span.
[[nodiscard]] int spanHolding(const std::vector<Span>& spans, int layer0, int layer1);

// World-space unit normal of the slices perpendicular to voxel axis `axis` and the world
// distance between two slice planes one voxel apart.
struct SlicePlanes {
  glm::dvec3 normal;
  double voxelDistance;
};
[[nodiscard]] SlicePlanes slicePlanes(const glm::dmat4& worldFromVoxel, int axis);

// The stack whose slices face the view direction most (seed 004 Listing 1).
[[nodiscard]] int dominantAxis(const glm::dvec3& viewDirWorld, const glm::dmat4& worldFromVoxel);

// Slice indices from back to front. Orthographic: along the view direction (viewAlongAxis is
// the sign of viewDir · normal). Perspective: by decreasing distance from the eye's plane
// coordinate, which also orders the slices on both sides of an eye inside the volume.
[[nodiscard]] std::vector<int> backToFront(const std::vector<double>& positions, bool orthographic,
                                           double viewAlongAxis, double eyePosition);

// One brick of a stack: its spans along the stack's u, v and layer axes.
struct BrickBox {
  int axis = 2;
  Span u, v, layers;
  [[nodiscard]] std::size_t texels() const {
    return static_cast<std::size_t>(u.size()) * v.size() * layers.size();
  }
};

// Texels of a brick, u fastest, then v, then layer. Values are normalised to [lo, hi] → [0, 1].
// Non-finite voxels lie outside the data (README, "Volumes").
// Scalar: one unorm16 per texel; with `validity`, two (value, then 65535 for a finite voxel and
// 0 for a non-finite one, whose value is 0), so that filtering marks every sample that reads
// a non-finite voxel with a validity below 1.
[[nodiscard]] std::vector<std::uint16_t> scalarTexels(const Volume& vol, const BrickBox& b,
                                                      double lo, double hi, bool validity = false);
// Pre-classified: unorm16 RGBA, opacity-weighted colour (α·rgb, α) at the reference spacing,
// looked up in `table` (straight rgb, α) spanning [lo, hi] linearly; a non-finite voxel is
// transparent black.
[[nodiscard]] std::vector<std::uint16_t> classifiedTexels(const Volume& vol, const BrickBox& b,
                                                          double lo, double hi,
                                                          const std::vector<glm::vec4>& table);
// Gradient: snorm16 RGB, central differences of the normalised value per voxel along the voxel
// axes x, y, z (clamped at the edge), each in [−½, ½]; a difference that reads a non-finite
// voxel is 0.
[[nodiscard]] std::vector<std::int16_t> gradientTexels(const Volume& vol, const BrickBox& b,
                                                       double lo, double hi);

}  // namespace dc::volume::gl
