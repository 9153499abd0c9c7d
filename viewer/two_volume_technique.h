// The volume scene's techniques with a second co-registered volume: seed 000's dual-modality
// DVR (eq. 5, the ROI fixed at the technique's centre with its axis towards each eye) and seed
// 003's visibility guidance. With visibility the opacity modulation is computed once for the
// whole sequence, from the centre view at the rocking's 0°, and every eye of every frame is
// rendered with those factors: the context then looks the same in both eyes and all frames
// (a per-view modulation would change it between the eyes and over the motion, against the
// stereo and kinetic depth cues the study measures).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "viewer/eye_renderer.h"
#include "volume/base/result.h"
#include "volume/camera.h"
#include "volume/focus_context.h"
#include "volume/raycaster.h"
#include "volume/transfer_function.h"
#include "volume/visibility_guided.h"
#include "volume/volume.h"
#include "volume/volume_pair.h"

namespace dc::viewer {

// The second volume of a scene: dual's other modality or visibility's functional volume.
struct SecondVolume {
  const volume::Volume* volume = nullptr;      // must outlive the scene; null: none
  std::string name;                            // its source, for messages
  std::string firstName = "the volume";        // the first volume's source, for messages
  std::optional<volume::TransferFunction> tf;  // none: secondVolumeRamp
};

// A second volume's source: a volume file (or folder), or "phantom:tumour", seed 003's synthetic
// PET tumour on first's grid (volume/tumour_phantom.h). Refused when a voxel is not finite.
inline constexpr const char* kTumourSource = "phantom:tumour";
[[nodiscard]] Result<volume::Volume> openSecondVolume(const std::string& source,
                                                      const volume::Volume& first);

// A focus modality's transfer function: a hot (red to yellow) ramp over the volume's range.
[[nodiscard]] volume::TransferFunction secondVolumeRamp(const volume::Volume& v);

class TwoVolumeTechnique {
 public:
  // caster marches the first volume with its transfer function; p.technique is dual or
  // visibility. Refused (naming the files): no second volume where one is needed, grids that
  // do not overlap, a window that selects nothing, the per-ray histogram (it differs per view).
  [[nodiscard]] static Result<std::unique_ptr<TwoVolumeTechnique>> make(
      const volume::RayCaster& caster, const volume::TechniqueParams& p, const SecondVolume& second,
      const std::string& firstName);

  // Sets the renderer's hooks (dual) or image technique (visibility); visibility first
  // modulates at centreCamera. note: one line saying how the technique is applied (dual:
  // roiFollows says its ROI follows the cursor from the technique's centre).
  [[nodiscard]] Result<void> install(EyeRenderer& renderer, const volume::Camera& centreCamera,
                                     std::string& note, bool roiFollows = false);
  // Dual: the two modalities' classification, as a region follower uses it (else null).
  [[nodiscard]] const volume::FocusContext* dual() const { return dual_.get(); }

  // Visibility: the cumulative per-bin factors every view uses (empty before install).
  [[nodiscard]] const std::vector<float>& sequenceFactors() const { return factors_; }
  [[nodiscard]] const volume::VisibilityGuided* visibility() const { return vg_ ? &*vg_ : nullptr; }

 private:
  TwoVolumeTechnique() = default;
  const volume::RayCaster* caster_ = nullptr;
  volume::TechniqueParams p_;
  std::string secondName_;
  std::optional<volume::VolumePair> pair_;
  volume::TransferFunction secondTf_;
  std::unique_ptr<volume::FocusContext> dual_;
  std::optional<volume::VisibilityGuided> vg_;
  std::vector<float> factors_;
};

}  // namespace dc::viewer
