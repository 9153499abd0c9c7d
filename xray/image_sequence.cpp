#include "xray/image_sequence.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/base/input_file.h"
#include "volume/base/parallel_for.h"

namespace dc::xray {
using namespace dc::volume;
namespace {

bool isImageFile(const std::filesystem::path& p) {
  static const std::set<std::string> kExt{".png",   ".tif", ".tiff", ".exr", ".dcm",
                                          ".dicom", ".jpg", ".jpeg", ".pgm", ".ppm"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return kExt.contains(ext);
}

// A single folder expands to its image files sorted by name.
Result<std::vector<std::string>> expandPaths(std::span<const std::string> paths) {
  if (paths.size() == 1 && std::filesystem::is_directory(paths[0])) {
    std::vector<std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(paths[0]))
      if (e.is_regular_file() && isImageFile(e.path())) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) return badInput(paths[0], "the folder holds no image files");
    return files;
  }
  return std::vector<std::string>(paths.begin(), paths.end());
}

double bilinear(const Image& im, double x, double y, int c) {
  // Pixel centres at i + 0.5; outside the image the value is 0.
  x -= 0.5, y -= 0.5;
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  auto at = [&](int i, int j) {
    return (i < 0 || j < 0 || i >= im.width || j >= im.height) ? 0.0 : double(im.at(i, j, c));
  };
  return (at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx) * (1 - fy) +
         (at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx) * fy;
}

}  // namespace

glm::dvec2 Similarity2::apply(const glm::dvec2& p) const {
  const double c = std::cos(angleRad), s = std::sin(angleRad);
  return scale * glm::dvec2(c * p.x - s * p.y, s * p.x + c * p.y) + translation;
}

Similarity2 Similarity2::inverse() const {
  Similarity2 inv{1.0 / scale, -angleRad, {0, 0}};
  inv.translation = -inv.apply(translation);
  return inv;
}

Result<Similarity2> fitMarkers(std::span<const glm::dvec2> from, std::span<const glm::dvec2> to,
                               AlignModel model) {
  if (from.size() != to.size() || from.empty())
    return badInput("align", "alignment needs at least one marker in both frames");
  const double n = static_cast<double>(from.size());
  glm::dvec2 mf(0), mt(0);
  for (std::size_t i = 0; i < from.size(); ++i) mf += from[i] / n, mt += to[i] / n;
  if (model == AlignModel::kTranslation) return Similarity2{1.0, 0.0, mt - mf};
  // Umeyama in 2D: the rotation maximising Σ (R·a)·b, and the scale Σ(R·a)·b / Σ|a|².
  double sxx = 0, sxy = 0, var = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const glm::dvec2 a = from[i] - mf, b = to[i] - mt;
    sxx += a.x * b.x + a.y * b.y;
    sxy += a.x * b.y - a.y * b.x;
    var += glm::dot(a, a);
  }
  if (!(var > 1e-12) || !(std::hypot(sxx, sxy) > 1e-12))
    return badInput("align", "a similarity needs at least two distinct markers in each frame");
  Similarity2 s;
  s.angleRad = std::atan2(sxy, sxx);
  s.scale = std::hypot(sxx, sxy) / var;
  s.translation = mt - s.apply(mf) + s.translation;
  return s;
}

Image warpImage(const Image& image, const Similarity2& map) {
  Image out(image.width, image.height, image.channels);
  const Similarity2 inv = map.inverse();
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const glm::dvec2 p = inv.apply({x + 0.5, y + 0.5});
      for (int c = 0; c < image.channels; ++c)
        out.at(x, y, c) = static_cast<float>(bilinear(image, p.x, p.y, c));
    }
  return out;
}

Image medianFilter(const Image& image, int radius) {
  Image out(image.width, image.height, image.channels);
  auto rows = [&](int y0, int y1) {
    std::vector<float> window;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < image.width; ++x)
        for (int c = 0; c < image.channels; ++c) {
          window.clear();
          for (int dy = -radius; dy <= radius; ++dy)
            for (int dx = -radius; dx <= radius; ++dx)
              window.push_back(image.at(std::clamp(x + dx, 0, image.width - 1),
                                        std::clamp(y + dy, 0, image.height - 1), c));
          auto mid = window.begin() + window.size() / 2;
          std::nth_element(window.begin(), mid, window.end());
          out.at(x, y, c) = *mid;
        }
  };
  parallelFor(image.height, 0, [&](std::int64_t y0, std::int64_t y1) {
    rows(static_cast<int>(y0), static_cast<int>(y1));
  });
  return out;
}

Result<ImageSequence> ImageSequence::load(std::span<const std::string> paths) {
  auto files = expandPaths(paths);
  if (!files) return std::unexpected(files.error());
  if (files->empty()) return badUsage("a sequence needs at least one image file");
  ImageSequence seq;
  for (const std::string& f : *files) {
    auto img = readImage(f);
    if (!img) return std::unexpected(img.error());
    if (!seq.frames_.empty()) {
      const Image& first = seq.frames_[0].image;
      if (img->width != first.width || img->height != first.height ||
          img->channels != first.channels)
        return badInput(
            f, strf("is %d×%d×%d but the sequence's first image is %d×%d×%d", img->width,
                    img->height, img->channels, first.width, first.height, first.channels));
    }
    seq.frames_.push_back({std::move(*img), f, std::nullopt});
  }
  return seq;
}

Result<ImageSequence> ImageSequence::fromImages(std::vector<Image> images) {
  if (images.empty()) return badUsage("a sequence needs at least one image");
  ImageSequence seq;
  for (Image& im : images) {
    if (im.width != images[0].width || im.height != images[0].height ||
        im.channels != images[0].channels)
      return badInput("sequence", "all images of a sequence must have one size");
    seq.frames_.push_back({std::move(im), "", std::nullopt});
  }
  return seq;
}

void ImageSequence::setAngles(double fromDeg, double stepDeg) {
  for (int i = 0; i < size(); ++i) frames_[i].thetaDeg = fromDeg + i * stepDeg;
}

std::vector<int> ImageSequence::animationOrder(Loop loop) const {
  std::vector<int> order;
  for (int i = 0; i < size(); ++i) order.push_back(i);
  if (loop == Loop::kPingPong)
    for (int i = size() - 2; i > 0; --i) order.push_back(i);
  return order;
}

Result<std::vector<StereoPairIndex>> ImageSequence::stereoPairs(int framesApart) const {
  if (framesApart < 1 || framesApart >= size())
    return badUsage(strf("stereo pairs need 1 ≤ frames apart < %d (the sequence length), not %d",
                         size(), framesApart));
  std::vector<StereoPairIndex> pairs;
  for (int i = 0; i + framesApart < size(); ++i) pairs.push_back({i, i + framesApart});
  return pairs;
}

void ImageSequence::placeMarker(const std::string& name, const glm::dvec2& pixel) {
  markers_[name].assign(frames_.size(), pixel);
}

Result<void> ImageSequence::moveMarker(const std::string& name, int frame, const glm::dvec2& pixel,
                                       MarkerSync sync) {
  auto it = markers_.find(name);
  if (it == markers_.end()) return badUsage("no marker named \"" + name + "\"");
  if (frame < 0 || frame >= size()) return badUsage(strf("no frame %d", frame));
  const glm::dvec2 delta = pixel - it->second[frame];
  if (sync == MarkerSync::kThisFrame) {
    it->second[frame] = pixel;
  } else {
    for (glm::dvec2& p : it->second) p += delta;
    it->second[frame] = pixel;  // exact where the user put it
  }
  return {};
}

std::optional<glm::dvec2> ImageSequence::marker(const std::string& name, int frame) const {
  auto it = markers_.find(name);
  if (it == markers_.end() || frame < 0 || frame >= size()) return std::nullopt;
  return it->second[frame];
}

std::vector<std::string> ImageSequence::markerNames() const {
  std::vector<std::string> names;
  for (const auto& [name, pos] : markers_) names.push_back(name);
  return names;
}

Result<void> ImageSequence::crop(int x, int y, int w, int h) {
  if (w < 1 || h < 1 || x < 0 || y < 0 || x + w > width() || y + h > height())
    return badUsage(
        strf("crop %d,%d %d×%d is not inside the %d×%d images", x, y, w, h, width(), height()));
  for (Frame& f : frames_) {
    Image out(w, h, f.image.channels);
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i)
        for (int c = 0; c < f.image.channels; ++c) out.at(i, j, c) = f.image.at(x + i, y + j, c);
    f.image = std::move(out);
  }
  for (auto& [name, pos] : markers_)
    for (glm::dvec2& p : pos) p -= glm::dvec2(x, y);
  return {};
}

Result<AlignReport> ImageSequence::alignByMarkers(int referenceFrame, AlignModel model) {
  if (referenceFrame < 0 || referenceFrame >= size())
    return badUsage(strf("no reference frame %d", referenceFrame));
  if (markers_.empty()) return badUsage("alignment needs markers; none are placed");
  AlignReport report;
  std::vector<glm::dvec2> ref, cur;
  for (const auto& [name, pos] : markers_) ref.push_back(pos[referenceFrame]);
  for (int f = 0; f < size(); ++f) {
    cur.clear();
    for (const auto& [name, pos] : markers_) cur.push_back(pos[f]);
    auto map =
        f == referenceFrame ? Result<Similarity2>(Similarity2{}) : fitMarkers(cur, ref, model);
    if (!map) return std::unexpected(map.error());
    double se = 0;
    for (std::size_t m = 0; m < cur.size(); ++m) {
      const glm::dvec2 d = map->apply(cur[m]) - ref[m];
      se += glm::dot(d, d);
    }
    report.frameToReference.push_back(*map);
    report.residualPx.push_back(std::sqrt(se / cur.size()));
  }
  // Apply only after every fit succeeded, so that a failure leaves the sequence as it was.
  for (int f = 0; f < size(); ++f) {
    if (f == referenceFrame) continue;
    frames_[f].image = warpImage(frames_[f].image, report.frameToReference[f]);
    for (auto& [name, pos] : markers_) pos[f] = report.frameToReference[f].apply(pos[f]);
  }
  return report;
}

Result<void> ImageSequence::medianDenoise(int radius) {
  if (radius < 1 || radius > 16)
    return badUsage(strf("median radius must be 1–16, not %d", radius));
  for (Frame& f : frames_) f.image = medianFilter(f.image, radius);
  return {};
}

namespace {

// Marker positions: within the largest image side a geometry allows, either way.
constexpr double kMaxMarkerPx = 1 << 20;

std::optional<glm::dvec2> point(const nlohmann::json& j) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) return {};
  glm::dvec2 p(j[0].get<double>(), j[1].get<double>());
  if (!(std::abs(p.x) <= kMaxMarkerPx && std::abs(p.y) <= kMaxMarkerPx)) return {};
  return p;
}

}  // namespace

Result<void> readMarkers(ImageSequence& seq, const nlohmann::json& j, const std::string& what) {
  if (!j.is_object() || !j.contains("markers") || !j["markers"].is_object())
    return badInput(what, "expected {\"markers\": {\"NAME\": [u, v] or [[u, v], ...]}}");
  for (const auto& [key, value] : j.items())
    if (key != "markers" && key != "comment")
      return badInput(what, strf("unknown key \"%s\"", key.c_str()));
  for (const auto& [name, value] : j["markers"].items()) {
    if (auto p = point(value)) {
      seq.placeMarker(name, *p);
      continue;
    }
    if (!value.is_array() || static_cast<int>(value.size()) != seq.size())
      return badInput(what, strf("marker \"%s\" must be [u, v] (pixels within ±2^20) or one "
                                 "[u, v] per frame (%d)",
                                 name.c_str(), seq.size()));
    seq.placeMarker(name, {0, 0});
    for (int f = 0; f < seq.size(); ++f) {
      auto p = point(value[f]);
      if (!p)
        return badInput(what, strf("marker \"%s\", frame %d: not [u, v] (pixels within ±2^20)",
                                   name.c_str(), f));
      if (auto ok = seq.moveMarker(name, f, *p, MarkerSync::kThisFrame); !ok)
        return std::unexpected(ok.error());
    }
  }
  return {};
}

Result<void> loadMarkers(ImageSequence& seq, const std::string& path) {
  auto text = readTextFile(path);
  if (!text) return std::unexpected(text.error());
  nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded()) return badInput(path, "not valid JSON");
  return readMarkers(seq, j, path);
}

nlohmann::json markersToJson(const ImageSequence& seq) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& name : seq.markerNames()) {
    nlohmann::json per = nlohmann::json::array();
    for (int f = 0; f < seq.size(); ++f) {
      const glm::dvec2 p = *seq.marker(name, f);
      per.push_back({p.x, p.y});
    }
    out[name] = per;
  }
  return out;
}

}  // namespace dc::xray
