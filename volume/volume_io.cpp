#include "volume/volume_io.h"

#include <charconv>
#include <filesystem>

#include "volume/base/format.h"
#include "volume/byte_stream.h"
#include "volume/dicom_io.h"
#include "volume/header_fields.h"
#include "volume/metaimage_io.h"
#include "volume/nifti_io.h"
#include "volume/nrrd_io.h"
#include "volume/phantom.h"
#include "volume/raw_io.h"
#include "volume/slice_series.h"
#include "volume/volume_geometry.h"
#include "volume/vtkjs_io.h"

namespace dc::volume {
namespace {

bool parseInt(std::string_view s, std::int64_t& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

std::optional<Result<Volume>> openPhantom(std::string_view source) {
  constexpr std::string_view kPrefix = "phantom:";
  if (!source.starts_with(kPrefix)) return std::nullopt;
  std::string_view rest = source.substr(kPrefix.size());
  std::string_view name = rest.substr(0, rest.find(':'));
  std::string_view size = rest.size() > name.size() ? rest.substr(name.size() + 1) : "128";
  Dims dims{};
  int n = 0;
  std::size_t start = 0;
  while (n < 3 && start <= size.size()) {
    std::size_t end = size.find('x', start);
    if (end == std::string_view::npos) end = size.size();
    if (!parseInt(size.substr(start, end - start), dims[n])) {
      return badInput(source, "phantom size must be N or NXxNYxNZ with integers");
    }
    ++n;
    start = end + 1;
  }
  if (start <= size.size() || (n != 1 && n != 3)) {
    return badInput(source, "phantom size must be N or NXxNYxNZ with integers");
  }
  if (n == 1) dims[1] = dims[2] = dims[0];
  for (auto d : dims) {
    if (d <= 0 || d > 4096) return badInput(source, "phantom dimensions must be in 1..4096");
  }
  if (name == "head") {
    auto ph = makeHeadPhantom(dims);
    if (!ph) return std::unexpected(ph.error());
    return std::move(ph->volume);
  }
  return badInput(source, "unknown phantom \"" + std::string(name) + "\" (expected head)");
}

Result<Volume> openVolume(std::string_view source, const LoadOptions& options) {
  auto ph = openPhantom(source);
  if (!ph) return readVolumeFile(std::string(source), options);
  if (*ph && options.spacing) {
    auto ok = checkSpacing(*options.spacing, source, "--spacing");
    if (!ok) return badUsage(ok.error().message);
    (*ph)->setWorldFromVoxel(withSpacing((*ph)->worldFromVoxel(), *options.spacing));
  }
  return std::move(*ph);
}

namespace {

enum class Format { kUnknown, kNrrd, kNifti, kMetaImage, kSidecar, kVtkJsIndex, kDicom };

Format formatFromName(const std::string& path) {
  const std::string name = toLower(std::filesystem::path(path).filename().string());
  if (name.ends_with(".nrrd") || name.ends_with(".nhdr")) return Format::kNrrd;
  if (name.ends_with(".nii") || name.ends_with(".nii.gz") || name.ends_with(".hdr") ||
      name.ends_with(".hdr.gz")) {
    return Format::kNifti;
  }
  if (name.ends_with(".mhd") || name.ends_with(".mha")) return Format::kMetaImage;
  if (name.ends_with(".dcm")) return Format::kDicom;
  if (name == "index.json") return Format::kVtkJsIndex;
  if (name.ends_with(".json")) return Format::kSidecar;
  return Format::kUnknown;
}

// Tells the format from the first bytes when the name does not.
Format formatFromContent(const std::string& path) {
  auto s = ByteStream::open(path, Encoding::kRaw);
  if (!s) return Format::kUnknown;
  std::string head(kNiftiHeaderBytes, '\0');
  auto n = s->readSome(std::as_writable_bytes(std::span(head)));
  if (!n) return Format::kUnknown;
  head.resize(*n);
  if (head.starts_with("NRRD000")) return Format::kNrrd;
  if (head.size() >= kNiftiHeaderBytes && (head.compare(344, 4, std::string("n+1\0", 4)) == 0 ||
                                           head.compare(344, 4, std::string("ni1\0", 4)) == 0)) {
    return Format::kNifti;
  }
  if (head.starts_with("ObjectType") || head.starts_with("NDims")) return Format::kMetaImage;
  if (head.size() >= 132 && head.compare(128, 4, "DICM") == 0) return Format::kDicom;
  return Format::kUnknown;
}

bool holdsDicom(const std::string& folder) {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(folder, ec)) {
    if (e.is_regular_file(ec) && looksLikeDicom(e.path().string())) return true;
  }
  return false;
}

bool isDirectory(const std::string& path) {
  std::error_code ec;
  return std::filesystem::is_directory(path, ec);
}

Result<Volume> readByFormat(const std::string& path, const LoadOptions& options) {
  if (isDirectory(path)) {
    if (std::filesystem::exists(std::filesystem::path(path) / "index.json")) return readVtkJs(path);
    if (holdsDicom(path)) return readDicomSeries(path);
    return readSliceFolder(path, options);
  }
  if (path.find('%') != std::string::npos && !std::filesystem::exists(path)) {
    return readSlicePattern(path);
  }
  if (auto size = fileSize(path); !size) return std::unexpected(size.error());
  Format f = formatFromName(path);
  if (f == Format::kUnknown) f = formatFromContent(path);
  switch (f) {
    case Format::kNrrd:
      return readNrrd(path);
    case Format::kNifti:
      return readNifti(path);
    case Format::kMetaImage:
      return readMetaImage(path);
    case Format::kVtkJsIndex:
      return readVtkJs(std::filesystem::path(path).parent_path().string());
    case Format::kDicom:
      return readDicomSeries(std::filesystem::path(path).parent_path().string(), path);
    case Format::kSidecar:
      return readRawWithSidecar(path);
    case Format::kUnknown:
      break;
  }
  if (auto sidecar = findSidecar(path)) return readRawWithSidecar(*sidecar, path);
  return badInput(path,
                  "unrecognised volume format (DepthCue reads NRRD, NIfTI-1, MetaImage, vtk.js "
                  "folders, DICOM folders, raw data with a JSON sidecar, numbered slice series)");
}

}  // namespace

Result<Volume> readVolumeFile(const std::string& path, const LoadOptions& options) {
  if (options.spacing) {
    auto ok = checkSpacing(*options.spacing, path, "--spacing");
    if (!ok) return badUsage(ok.error().message);
  }
  auto vol = readByFormat(path, options);
  if (vol && options.spacing) {
    vol->setWorldFromVoxel(withSpacing(vol->worldFromVoxel(), *options.spacing));
  }
  // Every reader's geometry, whichever fields it came from (spacing, origin, directions).
  if (vol) {
    if (auto ok = checkWorldFromVoxel(vol->worldFromVoxel(), path, "the voxel geometry"); !ok)
      return std::unexpected(ok.error());
  }
  return vol;
}

}  // namespace dc::volume
