#include "volume/patient_frame.h"

namespace dc::volume {

glm::dmat3 viewFromPatient(AnatomicalView view) {
  // Rows: the image's right, the image's up and the direction towards the viewer, in RAS.
  glm::dvec3 right(0.0), up(0.0), toViewer(0.0);
  switch (view) {
    case AnatomicalView::kAnterior:
      right = {-1, 0, 0};
      up = {0, 0, 1};
      toViewer = {0, 1, 0};
      break;
    case AnatomicalView::kPosterior:
      right = {1, 0, 0};
      up = {0, 0, 1};
      toViewer = {0, -1, 0};
      break;
    case AnatomicalView::kLeft:
      right = {0, -1, 0};
      up = {0, 0, 1};
      toViewer = {-1, 0, 0};
      break;
    case AnatomicalView::kRight:
      right = {0, 1, 0};
      up = {0, 0, 1};
      toViewer = {1, 0, 0};
      break;
    case AnatomicalView::kSuperior:
      right = {1, 0, 0};
      up = {0, 1, 0};
      toViewer = {0, 0, 1};
      break;
    case AnatomicalView::kInferior:
      right = {-1, 0, 0};
      up = {0, 1, 0};
      toViewer = {0, 0, -1};
      break;
  }
  return glm::transpose(glm::dmat3(right, up, toViewer));
}

glm::dmat3 patientFromWorld(const Volume& volume) {
  if (volume.patientOriented()) return glm::dmat3(1.0);
  // kAssumedOrientation: world +x is the patient's left, +y posterior (LPS).
  return glm::dmat3(glm::dvec3(-1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1));
}

glm::dmat3 viewFromWorld(const Volume& volume, AnatomicalView view) {
  return viewFromPatient(view) * patientFromWorld(volume);
}

Camera orbitCameraInView(const glm::dmat3& viewFromWorld, const glm::dvec3& target, double dist,
                         double azimuthDeg, double elevationDeg, double fovYDeg, int width,
                         int height) {
  Camera c =
      orbitCamera(viewFromWorld * target, dist, azimuthDeg, elevationDeg, fovYDeg, width, height);
  c.cameraFromWorld = c.cameraFromWorld * glm::dmat4(viewFromWorld);
  return c;
}

Result<glm::dmat3> parseVoxelOrientation(std::string_view code, std::string_view option) {
  const auto bad = [&] {
    return badUsage(std::string(option) +
                    " must be three letters, one of R/L, A/P and S/I each, giving the direction "
                    "of voxel axes i, j, k (e.g. LPS), not \"" +
                    std::string(code) + "\"");
  };
  if (code.size() != 3) return bad();
  glm::dmat3 m(0.0);
  bool used[3] = {false, false, false};
  for (int a = 0; a < 3; ++a) {
    int axis = -1;
    double sign = 1.0;
    switch (code[a]) {
      case 'L':
        sign = -1.0;
        [[fallthrough]];
      case 'R':
        axis = 0;
        break;
      case 'P':
        sign = -1.0;
        [[fallthrough]];
      case 'A':
        axis = 1;
        break;
      case 'I':
        sign = -1.0;
        [[fallthrough]];
      case 'S':
        axis = 2;
        break;
      default:
        return bad();
    }
    if (used[axis]) return bad();
    used[axis] = true;
    m[a][axis] = sign;
  }
  return m;
}

void setVoxelOrientation(Volume& volume, const glm::dmat3& rasFromVoxelAxes) {
  const glm::dvec3 s = volume.spacing();
  const glm::dvec3 origin(volume.worldFromVoxel()[3]);
  glm::dmat4 m(1.0);
  for (int a = 0; a < 3; ++a) m[a] = glm::dvec4(rasFromVoxelAxes[a] * s[a], 0.0);
  m[3] = glm::dvec4(rasFromVoxelAxes * origin, 1.0);
  volume.setWorldFromVoxel(m);
  volume.setPatientOriented(true);
}

std::string assumedOrientationNote(std::string_view source) {
  return std::string(source) + ": no patient orientation in the file; assuming " +
         std::string(kAssumedOrientation);
}

}  // namespace dc::volume
