// A pinhole (or orthographic) camera shared by every renderer: the CPU ray caster, the GL
// texture stack and the stereo viewer, which builds off-axis frusta through the same type.
#pragma once

#include <glm/glm.hpp>

namespace dc::volume {

struct Ray {
  glm::dvec3 origin;
  glm::dvec3 direction;  // unit length
};

// Camera space: x right, y up, looking down −z (OpenGL convention). Image pixel (0, 0) is the
// top-left pixel; pixel centres sit at half-integers.
struct Camera {
  glm::dmat4 cameraFromWorld{1.0};
  glm::dmat4 clipFromCamera{1.0};
  int width = 512;
  int height = 512;

  [[nodiscard]] glm::dmat4 clipFromWorld() const { return clipFromCamera * cameraFromWorld; }
  [[nodiscard]] glm::dvec3 eyeWorld() const;
  [[nodiscard]] bool isOrthographic() const { return clipFromCamera[3][3] != 0.0; }

  // The ray through image position (px, py) in pixels, starting on the near plane.
  [[nodiscard]] Ray rayThroughPixel(double px, double py) const;
  // World point to pixel position (x, y) and camera-space depth (positive in front).
  [[nodiscard]] glm::dvec3 pixelFromWorld(const glm::dvec3& world) const;

  // Symmetric perspective looking from eye to target; fovY in degrees.
  [[nodiscard]] static Camera lookAt(const glm::dvec3& eye, const glm::dvec3& target,
                                     const glm::dvec3& up, double fovYDeg, int width, int height,
                                     double nearDist, double farDist);
  // Asymmetric frustum given by its edges on the near plane (glFrustum semantics).
  [[nodiscard]] static glm::dmat4 frustum(double left, double right, double bottom, double top,
                                          double nearDist, double farDist);
};

// A camera that orbits target at distance dist: azimuth about world +y from the +z axis,
// elevation towards +y, both in degrees. The usual camera of `depthcue render`.
[[nodiscard]] Camera orbitCamera(const glm::dvec3& target, double dist, double azimuthDeg,
                                 double elevationDeg, double fovYDeg, int width, int height);

}  // namespace dc::volume
