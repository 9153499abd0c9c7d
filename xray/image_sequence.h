// X-ray image sequences and stereo pairs from files, and their preparation (seed 004 §5.3.3):
// animation, pairs N frames apart, crop, alignment by markers, median denoising, and
// markers whose positions stay in sync across all images of the sequence.
#pragma once

#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

#include "volume/base/result.h"
#include "volume/image.h"

namespace dc::xray {

// A 2D map from a frame's pixels to the reference's: q = scale·R(angle)·p + translation.
struct Similarity2 {
  double scale = 1.0;
  double angleRad = 0.0;
  glm::dvec2 translation{0.0};
  [[nodiscard]] glm::dvec2 apply(const glm::dvec2& p) const;
  [[nodiscard]] Similarity2 inverse() const;
};

enum class AlignModel { kTranslation, kSimilarity };
enum class MarkerSync {
  kAllFrames,  // one drag moves the marker by the same amount in every frame (the seed's sync)
  kThisFrame,  // fine-tune one frame where the feature moved
};
enum class Loop { kForward, kPingPong };

struct StereoPairIndex {
  int left = 0;
  int right = 0;
};

struct AlignReport {
  std::vector<Similarity2> frameToReference;  // one per frame (identity for the reference)
  std::vector<double> residualPx;             // RMS marker misfit per frame after the fit
};

class ImageSequence {
 public:
  struct Frame {
    volume::Image image;
    std::string source;              // file it came from ("" when built in memory)
    std::optional<double> thetaDeg;  // gantry angle, when known
  };

  // Files in the given order (a single folder: its image files sorted by name), all of one
  // size and channel count, read through OpenImageIO (PNG, TIFF, DICOM, EXR; 16-bit kept).
  [[nodiscard]] static Result<ImageSequence> load(std::span<const std::string> paths);
  [[nodiscard]] static Result<ImageSequence> fromImages(std::vector<volume::Image> images);

  [[nodiscard]] int size() const { return static_cast<int>(frames_.size()); }
  [[nodiscard]] const Frame& frame(int i) const { return frames_.at(i); }
  [[nodiscard]] int width() const { return frames_.empty() ? 0 : frames_[0].image.width; }
  [[nodiscard]] int height() const { return frames_.empty() ? 0 : frames_[0].image.height; }
  // Angles from..step for each frame in order (e.g. a DRR or a scanned sequence).
  void setAngles(double fromDeg, double stepDeg);

  // The frame order of the motion-cue animation.
  [[nodiscard]] std::vector<int> animationOrder(Loop loop) const;
  // (i, i + framesApart) for every i: the stereo angle is framesApart angle steps.
  [[nodiscard]] Result<std::vector<StereoPairIndex>> stereoPairs(int framesApart) const;

  // Markers: named image positions (pixels, u right, v down), one per frame.
  void placeMarker(const std::string& name, const glm::dvec2& pixel);  // same place, all frames
  [[nodiscard]] Result<void> moveMarker(const std::string& name, int frame, const glm::dvec2& pixel,
                                        MarkerSync sync = MarkerSync::kAllFrames);
  [[nodiscard]] std::optional<glm::dvec2> marker(const std::string& name, int frame) const;
  [[nodiscard]] std::vector<std::string> markerNames() const;

  // Every frame cut to [x, x+w)×[y, y+h); markers shift with the pixels.
  [[nodiscard]] Result<void> crop(int x, int y, int w, int h);
  // Fits each frame's markers to the reference frame's by least squares (translation needs
  // ≥ 1 marker, similarity ≥ 2 distinct), resamples the frame (bilinear, 0 outside) and moves
  // its markers by the same map, so they stay on their features.
  [[nodiscard]] Result<AlignReport> alignByMarkers(int referenceFrame, AlignModel model);
  // Median over a (2r+1)² window per channel, edges clamped; markers are unchanged.
  [[nodiscard]] Result<void> medianDenoise(int radius);

 private:
  std::vector<Frame> frames_;
  std::map<std::string, std::vector<glm::dvec2>> markers_;  // name → position per frame
};

// Markers from JSON: {"markers": {"NAME": [u, v] (every frame) or [[u, v], ...] (one per
// frame)}}. Unknown keys, wrong shapes and a wrong frame count are bad input naming `what`.
[[nodiscard]] Result<void> readMarkers(ImageSequence& seq, const nlohmann::json& j,
                                       const std::string& what);
[[nodiscard]] Result<void> loadMarkers(ImageSequence& seq, const std::string& path);
[[nodiscard]] nlohmann::json markersToJson(const ImageSequence& seq);

// Least squares map taking `from` onto `to` (Umeyama without reflection for kSimilarity).
[[nodiscard]] Result<Similarity2> fitMarkers(std::span<const glm::dvec2> from,
                                             std::span<const glm::dvec2> to, AlignModel model);
// image resampled so that output pixel q shows input position map⁻¹(q) (bilinear, 0 outside).
[[nodiscard]] volume::Image warpImage(const volume::Image& image, const Similarity2& map);
[[nodiscard]] volume::Image medianFilter(const volume::Image& image, int radius);

}  // namespace dc::xray
