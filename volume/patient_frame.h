// Anatomical views: where the patient's RAS frame lies in a volume's world, and the rotation
// that shows it from the front, back, sides, top or bottom (README, "Orientation").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <glm/glm.hpp>

#include "volume/base/enum_names.h"
#include "volume/camera.h"
#include "volume/volume.h"

namespace dc::volume {

// Views in the patient frame. Anterior: from the front, superior up, the patient's right on
// the image's left (as radiologists show it); posterior: from behind, superior up; left and
// right: lateral views from that side, superior up; superior and inferior: axial views from
// above and below, anterior up.
enum class AnatomicalView : std::uint8_t {
  kAnterior,
  kPosterior,
  kLeft,
  kRight,
  kSuperior,
  kInferior
};
inline constexpr EnumNames<AnatomicalView, 6> kAnatomicalViewNames{{
    {AnatomicalView::kAnterior, "anterior"},
    {AnatomicalView::kPosterior, "posterior"},
    {AnatomicalView::kLeft, "left"},
    {AnatomicalView::kRight, "right"},
    {AnatomicalView::kSuperior, "superior"},
    {AnatomicalView::kInferior, "inferior"},
}};

// The view frame is the orbit camera's at azimuth 0, elevation 0 (volume/camera.h): x to the
// image's right, y up, z towards the viewer. A rotation (a signed permutation).
[[nodiscard]] glm::dmat3 viewFromPatient(AnatomicalView view);

// The patient's RAS axes in the volume's world. Identity for a patient-oriented volume (the
// readers' world is RAS); for one whose file states no orientation, the documented assumption
// kAssumedOrientation: axial slices stored as DICOM stores them, voxel i towards the patient's
// left, j towards posterior, k towards superior (world +x = L, +y = P, +z = S).
inline constexpr std::string_view kAssumedOrientation =
    "axial slices as DICOM stores them (x to the patient's left, y posterior, z superior)";
[[nodiscard]] glm::dmat3 patientFromWorld(const Volume& volume);

// viewFromPatient(view) · patientFromWorld(volume): the rotation a renderer applies to world
// coordinates (about any centre) to show `view`.
[[nodiscard]] glm::dmat3 viewFromWorld(const Volume& volume, AnatomicalView view);

// orbitCamera (volume/camera.h) in the frame viewFromWorld turns world into: azimuth about the
// view's up axis from its viewer direction, elevation towards its up axis. With the identity,
// orbitCamera itself.
[[nodiscard]] Camera orbitCameraInView(const glm::dmat3& viewFromWorld, const glm::dvec3& target,
                                       double dist, double azimuthDeg, double elevationDeg,
                                       double fovYDeg, int width, int height);

// A three-letter code naming the patient direction each voxel axis points towards, i then j
// then k: R or L, A or P, S or I, one of each pair ("LPS": DICOM-stored axial slices, "LPI":
// the same slices numbered from the top of the head). The RAS directions as columns; a code of
// another length, letter or a repeated axis is a usage error naming `option`.
[[nodiscard]] Result<glm::dmat3> parseVoxelOrientation(std::string_view code,
                                                       std::string_view option);
// Gives the volume's voxel axes these RAS directions (spacing kept, the world origin mapped
// along) and marks it patient-oriented: what --orientation does for a file that lacks it.
void setVoxelOrientation(Volume& volume, const glm::dmat3& rasFromVoxelAxes);

// The note a command prints once for a volume without orientation, naming the source.
[[nodiscard]] std::string assumedOrientationNote(std::string_view source);

}  // namespace dc::volume
