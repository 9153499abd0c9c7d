// Precomputed motion frames kept compactly (issue 16 item 4): each distinct frame once (a
// rocking period shows every angle but its turning points twice), its eyes and composition
// as 8-bit channels, a quarter of the float images' bytes. The frame being presented is
// expanded into a reused SceneFrame, so the presenters keep taking SceneFrame.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "viewer/volume_scene.h"
#include "volume/image.h"

namespace dc::viewer {

// An image as 8-bit channels: round(255·clamp(v, 0, 1)), so a value in [0, 1] comes back
// within 1/510, and the bytes are what the GL presenter uploads for the float image.
struct PackedImage {
  int width = 0, height = 0, channels = 0;
  std::vector<std::uint8_t> bytes;
};
[[nodiscard]] PackedImage packImage(const volume::Image& image);
// Expands into out, reusing its buffer where the size matches.
void unpackImage(const PackedImage& packed, volume::Image& out);

class PackedFrames {
 public:
  PackedFrames() = default;
  // Packs the frames, freeing their float images as it goes; a frame with the angle and slot
  // of an earlier one (a copy) shares its images.
  explicit PackedFrames(std::vector<SceneFrame> frames);
  // Appends one frame, packing its images and leaving it without them (VolumeScene::precompute
  // hands each frame over as it is made, so the float frames are never all held at once).
  void add(SceneFrame& frame);

  [[nodiscard]] int size() const { return static_cast<int>(meta_.size()); }
  [[nodiscard]] bool empty() const { return meta_.empty(); }
  [[nodiscard]] int distinct() const { return static_cast<int>(stored_.size()); }
  [[nodiscard]] double spinDeg(int i) const { return meta_[i].spinDeg; }
  [[nodiscard]] bool composed(int i) const { return meta_[i].composedMode.has_value(); }
  // Frame i with float images, expanded into a buffer kept until a call for another frame.
  [[nodiscard]] const SceneFrame& frame(int i) const;
  // The compositions of every frame (the distinct ones expanded once, copies pointing at
  // them), for a presenter's cache; valid until the next call to any expanding function.
  [[nodiscard]] std::vector<const volume::Image*> composedFrames() const;
  // Drops the expanded buffers (their memory) until the next frame() call.
  void releaseExpanded() const;

  [[nodiscard]] std::size_t bytes() const;                              // the 8-bit images held
  [[nodiscard]] std::size_t floatBytes() const { return floatBytes_; }  // what the frames held
  // The largest |8-bit value − float value| over every channel packed, the float value
  // clamped to [0, 1] first (as the display shows it); clamped() counts the channels outside.
  [[nodiscard]] double maxError() const { return maxError_; }
  [[nodiscard]] std::int64_t clamped() const { return clamped_; }

 private:
  struct Stored {
    PackedImage left, right, composed;
    std::size_t floatBytes = 0;  // the float images packed
  };
  std::vector<Stored> stored_;
  std::vector<int> storedOf_;     // per frame
  std::vector<SceneFrame> meta_;  // per frame, without images
  std::size_t floatBytes_ = 0;
  double maxError_ = 0;
  std::int64_t clamped_ = 0;
  mutable SceneFrame current_;
  mutable int currentStored_ = -1;
  mutable std::vector<volume::Image> composed_;
};

}  // namespace dc::viewer
