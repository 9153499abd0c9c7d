#include "volume/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace dc::volume {

glm::dvec3 Camera::eyeWorld() const {
  return glm::dvec3(glm::inverse(cameraFromWorld) * glm::dvec4(0, 0, 0, 1));
}

Ray Camera::rayThroughPixel(double px, double py) const {
  const glm::dmat4 worldFromClip = glm::inverse(clipFromWorld());
  const double ndcX = 2.0 * px / width - 1.0;
  const double ndcY = 1.0 - 2.0 * py / height;
  glm::dvec4 nearH = worldFromClip * glm::dvec4(ndcX, ndcY, -1.0, 1.0);
  glm::dvec4 farH = worldFromClip * glm::dvec4(ndcX, ndcY, 1.0, 1.0);
  glm::dvec3 nearW = glm::dvec3(nearH) / nearH.w;
  glm::dvec3 farW = glm::dvec3(farH) / farH.w;
  return {nearW, glm::normalize(farW - nearW)};
}

glm::dvec3 Camera::pixelFromWorld(const glm::dvec3& world) const {
  glm::dvec4 cam = cameraFromWorld * glm::dvec4(world, 1.0);
  glm::dvec4 clip = clipFromCamera * cam;
  glm::dvec3 ndc = glm::dvec3(clip) / clip.w;
  return {(ndc.x + 1.0) * 0.5 * width, (1.0 - ndc.y) * 0.5 * height, -cam.z};
}

Camera Camera::lookAt(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                      double fovYDeg, int width, int height, double nearDist, double farDist) {
  Camera c;
  c.width = width;
  c.height = height;
  c.cameraFromWorld = glm::lookAt(eye, target, up);
  c.clipFromCamera = glm::perspective(glm::radians(fovYDeg), static_cast<double>(width) / height,
                                      nearDist, farDist);
  return c;
}

glm::dmat4 Camera::frustum(double left, double right, double bottom, double top, double nearDist,
                           double farDist) {
  return glm::frustum(left, right, bottom, top, nearDist, farDist);
}

Camera orbitCamera(const glm::dvec3& target, double dist, double azimuthDeg, double elevationDeg,
                   double fovYDeg, int width, int height) {
  const double az = glm::radians(azimuthDeg), el = glm::radians(elevationDeg);
  glm::dvec3 dir(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
  glm::dvec3 eye = target + dist * dir;
  glm::dvec3 up = std::abs(std::cos(el)) < 1e-9 ? glm::dvec3(0, 0, -1) : glm::dvec3(0, 1, 0);
  return Camera::lookAt(eye, target, up, fovYDeg, width, height, dist * 0.01, dist * 4.0);
}

}  // namespace dc::volume
