#include "volume/slice_series.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>

#include "volume/base/format.h"
#include "volume/base/progress.h"
#include "volume/header_fields.h"
#include "volume/raw_io.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

namespace fs = std::filesystem;

struct Numbered {
  std::int64_t number;
  std::string path;
};

// "CThead.17" → ("CThead.", 17, ""); the last run of digits in the name.
bool splitNumber(const std::string& name, std::string& key, std::int64_t& number) {
  std::size_t end = name.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(name[end - 1]))) --end;
  std::size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(name[begin - 1]))) --begin;
  if (begin == end || end - begin > 9) return false;
  auto n = parseInt64(std::string_view(name).substr(begin, end - begin));
  if (!n) return false;
  number = *n;
  key = name.substr(0, begin) + "#" + name.substr(end);
  return true;
}

}  // namespace

Result<void> checkSlicePattern(const std::string& pattern) {
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    std::size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '%') {
      i = j;
      continue;
    }
    if (j < pattern.size() && pattern[j] == '0') ++j;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) &&
           j - i < 4) {
      ++j;
    }
    if (j >= pattern.size() || pattern[j] != 'd') {
      return badInput(pattern, "pattern may only use %d or %0Nd");
    }
    ++conversions;
    i = j;
  }
  if (conversions != 1) return badInput(pattern, "pattern must hold exactly one %d");
  return {};
}

std::vector<std::string> sliceFilesFromPattern(const std::string& pattern, std::int64_t first,
                                               std::int64_t count) {
  std::vector<std::string> files;
  files.reserve(static_cast<std::size_t>(count));
  for (std::int64_t i = 0; i < count; ++i) {
    // The pattern was checked to hold one %d: a format string from the user, but a safe one.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    files.push_back(strf(pattern.c_str(), static_cast<int>(first + i)));
#pragma GCC diagnostic pop
  }
  return files;
}

Result<std::vector<std::string>> numberedFiles(const std::string& folder) {
  std::map<std::string, std::vector<Numbered>> groups;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (!e.is_regular_file(ec)) continue;
    std::string key;
    std::int64_t n = 0;
    if (splitNumber(e.path().filename().string(), key, n)) {
      groups[key].push_back({n, e.path().string()});
    }
  }
  if (ec) return ioError(folder, "cannot list the folder: " + ec.message());
  std::vector<Numbered>* best = nullptr;
  for (auto& [key, files] : groups) {
    if (!best || files.size() > best->size()) best = &files;
  }
  if (!best || best->size() < 2) {
    return badInput(folder,
                    "folder holds no volume: no index.json, DICOM files, or numbered "
                    "slice files");
  }
  std::sort(best->begin(), best->end(),
            [](const Numbered& a, const Numbered& b) { return a.number < b.number; });
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < best->size(); ++i) {
    if (i > 0 && (*best)[i].number != (*best)[i - 1].number + 1) {
      return badInput(folder, strf("slice series has a gap: %lld follows %lld (in %s)",
                                   (long long)(*best)[i].number, (long long)(*best)[i - 1].number,
                                   fs::path((*best)[i].path).filename().c_str()));
    }
    paths.push_back((*best)[i].path);
  }
  return paths;
}

Result<Volume> readSliceFiles(const std::vector<std::string>& files, std::int64_t nx,
                              std::int64_t ny, ScalarType type, Endian endian,
                              const std::string& what) {
  if (files.empty()) return badInput(what, "slice series is empty");
  auto vol = Volume::allocate({nx, ny, static_cast<std::int64_t>(files.size())}, type, what);
  if (!vol) return vol;
  const std::size_t sliceBytes = static_cast<std::size_t>(nx * ny) * bytesPerVoxel(type);
  Progress progress("read " + what, static_cast<int>(files.size()), loadProgress());
  progress.showAfter(1.0);  // a long series (or a slow disk) only
  for (std::size_t k = 0; k < files.size(); ++k) {
    auto dst = vol->bytes().subspan(k * sliceBytes, sliceBytes);
    auto r = checkDataSize(files[k], 0, Encoding::kRaw, sliceBytes);
    if (r) r = readVoxelData(files[k], 0, Encoding::kRaw, endian, bytesPerVoxel(type), dst);
    if (!r) return std::unexpected(r.error());
    progress.step("slices");
  }
  return vol;
}

Endian guessEndian16(std::span<const std::byte> bytes, std::int64_t rowLength) {
  double asLittle = 0.0, asBig = 0.0;
  const std::size_t n = bytes.size() / 2;
  for (std::size_t i = 1; i < n; ++i) {
    if (rowLength > 0 && i % static_cast<std::size_t>(rowLength) == 0) continue;
    const auto b = [&](std::size_t k) { return std::to_integer<int>(bytes[k]); };
    const int l0 = static_cast<std::int16_t>(b(2 * i - 2) | b(2 * i - 1) << 8);
    const int l1 = static_cast<std::int16_t>(b(2 * i) | b(2 * i + 1) << 8);
    const int g0 = static_cast<std::int16_t>(b(2 * i - 2) << 8 | b(2 * i - 1));
    const int g1 = static_cast<std::int16_t>(b(2 * i) << 8 | b(2 * i + 1));
    asLittle += std::abs(l1 - l0);
    asBig += std::abs(g1 - g0);
  }
  return asBig < asLittle ? Endian::kBig : Endian::kLittle;
}

namespace {

// Layout from the slice size alone (see readSliceFolder).
Result<Volume> readHeaderlessSlices(const std::vector<std::string>& files,
                                    const std::string& what) {
  auto size = fileSize(files.front());
  if (!size) return std::unexpected(size.error());
  const auto side8 = static_cast<std::int64_t>(std::llround(std::sqrt(double(*size))));
  const auto side16 = static_cast<std::int64_t>(std::llround(std::sqrt(*size / 2.0)));
  if (side16 > 0 && std::uint64_t(2 * side16 * side16) == *size) {
    // Read as native order, then turn over in place if the data say otherwise.
    auto vol = readSliceFiles(files, side16, side16, ScalarType::kI16, nativeEndian(), what);
    if (!vol) return vol;
    const std::size_t sliceBytes = static_cast<std::size_t>(*size);
    const auto mid = vol->bytes().subspan(sliceBytes * (files.size() / 2), sliceBytes);
    if (guessEndian16(mid, side16) != nativeEndian()) reverseBytes(vol->bytes(), 2);
    return vol;
  }
  if (side8 > 0 && std::uint64_t(side8 * side8) == *size) {
    return readSliceFiles(files, side8, side8, ScalarType::kU8, Endian::kLittle, what);
  }
  return badInput(what, strf("slices of %llu bytes are not square 8- or 16-bit images; give a "
                             "sidecar JSON with \"slices\", \"dims\" and \"type\"",
                             (unsigned long long)*size));
}

// The Stanford volume archive's `.info` beside headerless slices states the voxels' shape
// ("X:Y:Z shape of each voxel is 1:1:2", CThead): taken as the spacing in mm (the archive
// gives no unit; the aspect is what matters to a rendering). nullopt when no .info says it.
Result<std::optional<glm::dvec3>> infoVoxelShape(const std::string& folder) {
  static const std::regex kShape(
      R"(X\s*:\s*Y\s*:\s*Z\s+shape\s+of\s+each\s+voxel\s+is\s+([0-9]*\.?[0-9]+)\s*:\s*)"
      R"(([0-9]*\.?[0-9]+)\s*:\s*([0-9]*\.?[0-9]+))",
      std::regex::icase);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.path().extension() != ".info" || !e.is_regular_file(ec)) continue;
    auto text = readTextFile(e.path().string());
    if (!text) return std::unexpected(text.error());
    std::smatch m;
    if (!std::regex_search(*text, m, kShape)) continue;
    // strtod, not stod: a digit string past the double range gives inf (refused below).
    const auto num = [&](int k) { return std::strtod(m[k].str().c_str(), nullptr); };
    const glm::dvec3 shape(num(1), num(2), num(3));
    auto ok = checkSpacing(shape, e.path().string(), "the voxel shape");
    if (!ok) return std::unexpected(ok.error());
    return shape;
  }
  return std::optional<glm::dvec3>{};
}

}  // namespace

Result<Volume> readSliceFolder(const std::string& folder, const LoadOptions&) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.path().extension() != ".json" || !e.is_regular_file(ec)) continue;
    auto text = readTextFile(e.path().string());
    if (text && text->find("\"slices\"") != std::string::npos) {
      return readRawWithSidecar(e.path().string());
    }
  }
  auto files = numberedFiles(folder);
  if (!files) return std::unexpected(files.error());
  auto shape = infoVoxelShape(folder);
  if (!shape) return std::unexpected(shape.error());
  auto vol = readHeaderlessSlices(*files, folder);
  if (vol && *shape) vol->setWorldFromVoxel(withSpacing(vol->worldFromVoxel(), **shape));
  return vol;
}

Result<Volume> readSlicePattern(const std::string& pattern) {
  auto ok = checkSlicePattern(pattern);
  if (!ok) return std::unexpected(ok.error());
  std::error_code ec;
  std::int64_t first = 0;
  while (first < 2 && !fs::is_regular_file(sliceFilesFromPattern(pattern, first, 1)[0], ec)) {
    ++first;
  }
  if (first == 2) return badInput(pattern, "no slice file numbered 0 or 1 matches the pattern");
  std::int64_t count = 1;
  while (count < 100000 &&
         fs::is_regular_file(sliceFilesFromPattern(pattern, first + count, 1)[0], ec)) {
    ++count;
  }
  return readHeaderlessSlices(sliceFilesFromPattern(pattern, first, count), pattern);
}

}  // namespace dc::volume
