#include "volume/dicom_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <vector>

#include "volume/base/format.h"
#include "volume/base/input_file.h"
#include "volume/base/progress.h"
#include "volume/header_fields.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

namespace fs = std::filesystem;

constexpr std::uint32_t kUndefined = 0xffffffffu;
constexpr int kMaxDepth = 8;

struct Reader {
  std::span<const std::byte> b;
  std::size_t pos = 0;
  bool big = false;
  bool explicitVr = true;
  const std::string& path;

  bool has(std::size_t n) const { return n <= b.size() && pos <= b.size() - n; }
  std::uint16_t u16(std::size_t at) const {
    const auto x = std::to_integer<unsigned>(b[at]), y = std::to_integer<unsigned>(b[at + 1]);
    return static_cast<std::uint16_t>(big ? (x << 8 | y) : (y << 8 | x));
  }
  std::uint32_t u32(std::size_t at) const {
    const std::uint32_t lo = u16(at), hi = u16(at + 2);
    return big ? (lo << 16 | hi) : (hi << 16 | lo);
  }
};

struct Element {
  std::uint16_t group = 0, element = 0;
  char vr[2] = {0, 0};
  std::uint32_t length = 0;
  std::size_t value = 0;  // offset of the value
};

bool longLength(const char vr[2]) {
  static const char* kLong[] = {"OB", "OW", "OF", "SQ", "UT", "UN", "OD",
                                "OL", "UC", "UR", "OV", "SV", "UV"};
  for (const char* l : kLong) {
    if (vr[0] == l[0] && vr[1] == l[1]) return true;
  }
  return false;
}

Result<Element> nextElement(Reader& r) {
  Element e;
  if (!r.has(8)) return badInput(r.path, strf("truncated element at byte %zu", r.pos));
  e.group = r.u16(r.pos);
  e.element = r.u16(r.pos + 2);
  const bool delimiter = e.group == 0xfffe;
  if (r.explicitVr && !delimiter) {
    e.vr[0] = static_cast<char>(r.b[r.pos + 4]);
    e.vr[1] = static_cast<char>(r.b[r.pos + 5]);
    if (longLength(e.vr)) {
      if (!r.has(12)) return badInput(r.path, strf("truncated element at byte %zu", r.pos));
      e.length = r.u32(r.pos + 8);
      r.pos += 12;
    } else {
      e.length = r.u16(r.pos + 6);
      r.pos += 8;
    }
  } else {
    e.length = r.u32(r.pos + 4);
    r.pos += 8;
  }
  e.value = r.pos;
  return e;
}

// Skips a value of undefined length (a sequence of items) up to its delimiter.
Result<void> skipUndefined(Reader& r, int depth) {
  if (depth > kMaxDepth) return badInput(r.path, "sequences nest too deeply");
  for (;;) {
    auto e = nextElement(r);
    if (!e) return std::unexpected(e.error());
    if (e->group == 0xfffe && (e->element == 0xe0dd || e->element == 0xe00d)) return {};
    if (e->length == kUndefined) {
      auto ok = skipUndefined(r, depth + 1);
      if (!ok) return ok;
    } else if (e->group == 0xfffe && e->element == 0xe000) {
      continue;  // an item of known length: walk into it
    } else {
      if (!r.has(e->length)) return badInput(r.path, "element runs past the end of the file");
      r.pos += e->length;
    }
  }
}

std::string valueText(const Reader& r, const Element& e) {
  std::string s(reinterpret_cast<const char*>(r.b.data() + e.value), e.length);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

// "a\b\c" decimal strings.
Result<std::vector<double>> decimals(const Reader& r, const Element& e, std::size_t n,
                                     const char* name) {
  std::string s = valueText(r, e);
  std::replace(s.begin(), s.end(), '\\', ' ');
  auto v = parseFiniteList(s);
  if (!v || v->size() != n) {
    return badInput(r.path,
                    strf("%s must hold %zu finite numbers, not \"%s\"", name, n, s.c_str()));
  }
  return *v;
}

Result<void> useElement(const Reader& r, const Element& e, DicomSlice& s) {
  const std::uint32_t tag = std::uint32_t(e.group) << 16 | e.element;
  const auto us = [&]() -> std::int64_t { return e.length >= 2 ? r.u16(e.value) : -1; };
  switch (tag) {
    case 0x00280010:
      s.rows = us();
      break;
    case 0x00280011:
      s.columns = us();
      break;
    case 0x00280100:
      s.bitsAllocated = static_cast<int>(us());
      break;
    case 0x00280103:
      s.signedPixels = us() == 1;
      break;
    case 0x00280002:
      if (us() != 1) return badInput(r.path, "SamplesPerPixel must be 1 (grey images)");
      break;
    case 0x00280008: {
      auto n = parseInt64(valueText(r, e));
      if (n && *n > 1) return badInput(r.path, "multi-frame images are not supported");
      break;
    }
    case 0x00200032: {
      auto v = decimals(r, e, 3, "ImagePositionPatient");
      if (!v) return std::unexpected(v.error());
      s.position = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
      break;
    }
    case 0x00200037: {
      auto v = decimals(r, e, 6, "ImageOrientationPatient");
      if (!v) return std::unexpected(v.error());
      s.orientation = std::array<glm::dvec3, 2>{glm::dvec3((*v)[0], (*v)[1], (*v)[2]),
                                                glm::dvec3((*v)[3], (*v)[4], (*v)[5])};
      break;
    }
    case 0x00280030: {
      auto v = decimals(r, e, 2, "PixelSpacing");
      if (!v) return std::unexpected(v.error());
      s.pixelSpacing = {(*v)[0], (*v)[1]};
      break;
    }
    case 0x00281052: {
      auto v = decimals(r, e, 1, "RescaleIntercept");
      if (!v) return std::unexpected(v.error());
      s.scaling.intercept = (*v)[0];
      break;
    }
    case 0x00281053: {
      auto v = decimals(r, e, 1, "RescaleSlope");
      if (!v) return std::unexpected(v.error());
      if ((*v)[0] == 0.0) return badInput(r.path, "RescaleSlope is 0");
      s.scaling.slope = (*v)[0];
      break;
    }
    case 0x0020000e:
      s.seriesUid = valueText(r, e);
      break;
    case 0x00200013:
      s.instanceNumber = parseInt64(valueText(r, e)).value_or(0);
      break;
    default:
      break;
  }
  return {};
}

Result<void> readTransferSyntax(Reader& r) {
  // Group 0002 is always explicit VR little endian.
  std::string syntax;
  while (r.has(8) && r.u16(r.pos) == 0x0002) {
    auto e = nextElement(r);
    if (!e) return std::unexpected(e.error());
    if (e->length == kUndefined || !r.has(e->length)) {
      return badInput(r.path, "file meta information is malformed");
    }
    if (e->element == 0x0010) syntax = valueText(r, *e);
    r.pos += e->length;
  }
  if (syntax == "1.2.840.10008.1.2") {
    r.explicitVr = false;
  } else if (syntax == "1.2.840.10008.1.2.2") {
    r.big = true;
  } else if (syntax != "1.2.840.10008.1.2.1") {
    return badInput(r.path, "transfer syntax \"" + syntax +
                                "\" is not supported (uncompressed little/big endian only)");
  }
  return {};
}

}  // namespace

bool looksLikeDicom(const std::string& path) {
  auto f = openInputFile(path);
  if (!f) return false;
  char magic[4] = {};
  const bool ok =
      std::fseek(f->get(), 128, SEEK_SET) == 0 && std::fread(magic, 1, 4, f->get()) == 4;
  return ok && std::memcmp(magic, "DICM", 4) == 0;
}

Result<DicomSlice> parseDicom(std::span<const std::byte> bytes, const std::string& path) {
  Reader r{bytes, 132, false, true, path};
  if (bytes.size() < 132 || std::memcmp(bytes.data() + 128, "DICM", 4) != 0) {
    return badInput(path, "not a DICOM file (no DICM at byte 128)");
  }
  auto ok = readTransferSyntax(r);
  if (!ok) return std::unexpected(ok.error());
  DicomSlice s;
  s.endian = r.big ? Endian::kBig : Endian::kLittle;
  for (;;) {
    if (r.pos >= bytes.size()) return badInput(path, "no pixel data");
    auto e = nextElement(r);
    if (!e) return std::unexpected(e.error());
    if (e->group == 0x7fe0 && e->element == 0x0010) {
      if (e->length == kUndefined) {
        return badInput(path, "encapsulated (compressed) pixel data are not supported");
      }
      s.pixelOffset = e->value;
      s.pixelBytes = e->length;
      break;
    }
    if (e->length == kUndefined) {
      ok = skipUndefined(r, 0);
      if (!ok) return std::unexpected(ok.error());
      continue;
    }
    if (!r.has(e->length)) return badInput(path, "element runs past the end of the file");
    ok = useElement(r, *e, s);
    if (!ok) return std::unexpected(ok.error());
    r.pos += e->length;
  }
  if (s.rows <= 0 || s.columns <= 0) return badInput(path, "Rows and Columns must be positive");
  if (s.bitsAllocated != 8 && s.bitsAllocated != 16) {
    return badInput(path, strf("BitsAllocated %d is not supported (8 or 16)", s.bitsAllocated));
  }
  const std::uint64_t need = static_cast<std::uint64_t>(s.rows * s.columns) * (s.bitsAllocated / 8);
  if (s.pixelBytes < need || bytes.size() - s.pixelOffset < need) {
    return badInput(path, strf("truncated: pixel data hold %llu of the %llu bytes needed",
                               (unsigned long long)std::min<std::uint64_t>(
                                   s.pixelBytes, bytes.size() - s.pixelOffset),
                               (unsigned long long)need));
  }
  s.pixelBytes = need;
  auto sp = checkSpacing({s.pixelSpacing.x, s.pixelSpacing.y, 1.0}, path, "PixelSpacing");
  if (!sp) return std::unexpected(sp.error());
  return s;
}

namespace {

struct Entry {
  std::string path;
  DicomSlice slice;
  double key = 0.0;
};

Result<std::vector<Entry>> scanFolder(const std::string& folder, const std::string& seriesOf) {
  const auto parseFile = [](const std::string& p) -> Result<DicomSlice> {
    auto bytes = readTextFile(p, std::uint64_t{1} << 30);
    if (!bytes) return std::unexpected(bytes.error());
    return parseDicom(std::as_bytes(std::span(*bytes)), p);
  };
  std::vector<Entry> all;
  std::error_code ec;
  if (!seriesOf.empty()) {  // the file asked for must itself be sound
    auto s = parseFile(seriesOf);
    if (!s) return std::unexpected(s.error());
  }
  for (const auto& f : fs::directory_iterator(folder, ec)) {
    const std::string p = f.path().string();
    if (!f.is_regular_file(ec) || !looksLikeDicom(p)) continue;
    auto s = parseFile(p);
    // Opening one file: a broken neighbour of unknown series is not this series' problem.
    if (!s && !seriesOf.empty()) continue;
    if (!s) return std::unexpected(s.error());
    all.push_back({p, std::move(*s), 0.0});
  }
  if (ec) return ioError(folder, "cannot list the folder: " + ec.message());
  if (all.empty()) return badInput(folder, "holds no DICOM files");
  std::string series = all.front().slice.seriesUid;
  if (!seriesOf.empty()) {
    for (const auto& e : all) {
      if (fs::equivalent(e.path, seriesOf, ec)) series = e.slice.seriesUid;
    }
  }
  std::erase_if(all, [&](const Entry& e) { return e.slice.seriesUid != series; });
  return all;
}

// Sorts along the slice normal and returns worldFromVoxel (RAS) for the sorted series.
Result<glm::dmat4> sortSeries(std::vector<Entry>& all, const std::string& folder) {
  const DicomSlice& a = all.front().slice;
  const bool geometric = std::all_of(all.begin(), all.end(), [](const Entry& e) {
    return e.slice.position && e.slice.orientation;
  });
  glm::dvec3 rowDir(1, 0, 0), colDir(0, 1, 0);
  if (geometric) {
    rowDir = (*a.orientation)[0];
    colDir = (*a.orientation)[1];
  }
  const glm::dvec3 normal = glm::cross(rowDir, colDir);
  for (auto& e : all) {
    e.key = geometric ? glm::dot(*e.slice.position, normal) : double(e.slice.instanceNumber);
  }
  std::sort(all.begin(), all.end(), [](const Entry& x, const Entry& y) { return x.key < y.key; });
  double step = 1.0;
  if (all.size() > 1 && geometric) {
    step = (all.back().key - all.front().key) / double(all.size() - 1);
    for (std::size_t i = 1; i < all.size(); ++i) {
      const double d = all[i].key - all[i - 1].key;
      if (!(std::fabs(d - step) <= 0.01 * std::fabs(step)) || !(step > 0.0)) {
        return badInput(all[i].path, strf("slices are not evenly spaced: %g mm after the "
                                          "previous slice, %g on average",
                                          d, step));
      }
    }
  }
  const glm::dvec3 origin = geometric ? *all.front().slice.position : glm::dvec3(0.0);
  const glm::dmat4 lps =
      worldFromAxes(rowDir * a.pixelSpacing.y, colDir * a.pixelSpacing.x, normal * step, origin);
  auto ok = checkWorldFromVoxel(lps, folder, "ImageOrientationPatient");
  if (!ok) return std::unexpected(ok.error());
  return rasFromLps(lps);
}

}  // namespace

Result<Volume> readDicomSeries(const std::string& folder, const std::string& seriesOf) {
  auto all = scanFolder(folder, seriesOf);
  if (!all) return std::unexpected(all.error());
  const DicomSlice& a = all->front().slice;
  for (const auto& e : *all) {
    const DicomSlice& s = e.slice;
    if (s.rows != a.rows || s.columns != a.columns || s.bitsAllocated != a.bitsAllocated ||
        s.signedPixels != a.signedPixels || s.endian != a.endian) {
      return badInput(e.path, "slice layout differs from the rest of the series");
    }
    if (s.scaling.slope != a.scaling.slope || s.scaling.intercept != a.scaling.intercept) {
      return badInput(e.path, "rescale slope/intercept differ from the rest of the series");
    }
  }
  auto world = sortSeries(*all, folder);
  if (!world) return std::unexpected(world.error());
  const ScalarType type = a.bitsAllocated == 8
                              ? ScalarType::kU8
                              : (a.signedPixels ? ScalarType::kI16 : ScalarType::kU16);
  auto vol =
      Volume::allocate({a.columns, a.rows, static_cast<std::int64_t>(all->size())}, type, folder);
  if (!vol) return vol;
  const std::size_t sliceBytes = static_cast<std::size_t>(a.pixelBytes);
  Progress progress("read " + folder, static_cast<int>(all->size()), loadProgress());
  progress.showAfter(1.0);  // a long series (or a slow disk) only
  for (std::size_t k = 0; k < all->size(); ++k) {
    const auto& e = (*all)[k];
    auto s = ByteStream::open(e.path, Encoding::kRaw, e.slice.pixelOffset);
    if (!s) return std::unexpected(s.error());
    auto dst = vol->bytes().subspan(k * sliceBytes, sliceBytes);
    auto r = s->readExact(dst, "pixel data");
    if (!r) return std::unexpected(r.error());
    toNativeEndian(dst, bytesPerVoxel(type), e.slice.endian);
    progress.step("slices");
  }
  vol->setWorldFromVoxel(*world);
  vol->setPatientOriented(true);  // ImageOrientationPatient/ImagePositionPatient (LPS)
  vol->setScaling(a.scaling);
  return vol;
}

}  // namespace dc::volume
