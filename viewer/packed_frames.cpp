#include "viewer/packed_frames.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace dc::viewer {
using namespace dc::volume;
namespace {

const std::array<float, 256>& byteValues() {
  static const std::array<float, 256> lut = [] {
    std::array<float, 256> v{};
    for (int i = 0; i < 256; ++i) v[i] = static_cast<float>(i) * (1.0f / 255.0f);
    return v;
  }();
  return lut;
}

std::size_t floatBytesOf(const Image& i) {
  return i.pixels.size() * sizeof(float);
}

// Packs and frees the float image; raises maxError to the largest quantisation error of the
// values in [0, 1] and counts those outside, which packing clamps as an 8-bit display does.
PackedImage packAndFree(Image& image, double& maxError, std::int64_t& clamped) {
  PackedImage p = packImage(image);
  const auto& lut = byteValues();
  for (std::size_t i = 0; i < p.bytes.size(); ++i) {
    const float v = image.pixels[i];
    if (!(v >= 0.0f && v <= 1.0f)) ++clamped;
    maxError = std::max(maxError,
                        static_cast<double>(std::abs(std::clamp(v, 0.0f, 1.0f) - lut[p.bytes[i]])));
  }
  image = Image();
  return p;
}

}  // namespace

PackedImage packImage(const Image& image) {
  PackedImage p{image.width, image.height, image.channels, {}};
  p.bytes.resize(image.pixels.size());
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    p.bytes[i] = static_cast<std::uint8_t>(std::clamp(image.pixels[i], 0.0f, 1.0f) * 255.0f + 0.5f);
  return p;
}

void unpackImage(const PackedImage& p, Image& out) {
  if (out.width != p.width || out.height != p.height || out.channels != p.channels ||
      out.pixels.size() != p.bytes.size()) {
    out = Image();
    out.width = p.width;
    out.height = p.height;
    out.channels = p.channels;
    out.pixels.resize(p.bytes.size());
  }
  const auto& lut = byteValues();
  for (std::size_t i = 0; i < p.bytes.size(); ++i) out.pixels[i] = lut[p.bytes[i]];
}

PackedFrames::PackedFrames(std::vector<SceneFrame> frames) {
  for (SceneFrame& f : frames) add(f);
}

void PackedFrames::add(SceneFrame& f) {
  int same = -1;
  for (std::size_t j = 0; j < meta_.size() && same < 0; ++j) {
    if (meta_[j].spinDeg == f.spinDeg && meta_[j].slot == f.slot &&
        meta_[j].composedMode == f.composedMode)
      same = storedOf_[j];
  }
  if (same < 0) {
    same = static_cast<int>(stored_.size());
    const std::size_t floats =
        floatBytesOf(f.left) + floatBytesOf(f.right) + floatBytesOf(f.composed);
    stored_.push_back({packAndFree(f.left, maxError_, clamped_),
                       packAndFree(f.right, maxError_, clamped_),
                       packAndFree(f.composed, maxError_, clamped_), floats});
  }
  // A copy counts as the float frame it would have been (its images may be gone already).
  floatBytes_ += stored_[same].floatBytes;
  storedOf_.push_back(same);
  meta_.push_back({f.spinDeg, Image(), Image(), Image(), f.composedMode, f.slot});
  f.left = Image();
  f.right = Image();
  f.composed = Image();
}

const SceneFrame& PackedFrames::frame(int i) const {
  const int s = storedOf_[i];
  if (s != currentStored_) {
    unpackImage(stored_[s].left, current_.left);
    unpackImage(stored_[s].right, current_.right);
    unpackImage(stored_[s].composed, current_.composed);
    currentStored_ = s;
  }
  current_.spinDeg = meta_[i].spinDeg;
  current_.composedMode = meta_[i].composedMode;
  current_.slot = meta_[i].slot;
  return current_;
}

std::vector<const Image*> PackedFrames::composedFrames() const {
  composed_.assign(stored_.size(), Image());
  for (std::size_t s = 0; s < stored_.size(); ++s) unpackImage(stored_[s].composed, composed_[s]);
  std::vector<const Image*> out;
  for (int s : storedOf_) out.push_back(&composed_[s]);
  return out;
}

void PackedFrames::releaseExpanded() const {
  current_ = SceneFrame();
  currentStored_ = -1;
  composed_.clear();
  composed_.shrink_to_fit();
}

std::size_t PackedFrames::bytes() const {
  std::size_t n = 0;
  for (const Stored& s : stored_)
    n += s.left.bytes.size() + s.right.bytes.size() + s.composed.bytes.size();
  return n;
}

}  // namespace dc::viewer
