#include "volume/nrrd_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "volume/base/format.h"
#include "volume/gzip_writer.h"
#include "volume/header_fields.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

constexpr std::size_t kMaxNrrdHeaderBytes = 1u << 20;

std::optional<ScalarType> nrrdType(std::string_view name) {
  const std::string n = toLower(name);
  if (n == "uchar" || n == "unsigned char" || n == "uint8" || n == "uint8_t") {
    return ScalarType::kU8;
  }
  if (n == "short" || n == "short int" || n == "signed short" || n == "signed short int" ||
      n == "int16" || n == "int16_t") {
    return ScalarType::kI16;
  }
  if (n == "ushort" || n == "unsigned short" || n == "unsigned short int" || n == "uint16" ||
      n == "uint16_t") {
    return ScalarType::kU16;
  }
  if (n == "float") return ScalarType::kF32;
  return std::nullopt;
}

const char* nrrdTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::kU8:
      return "uint8";
    case ScalarType::kI16:
      return "int16";
    case ScalarType::kU16:
      return "uint16";
    case ScalarType::kF32:
      break;
  }
  return "float";
}

// "(1,0,0) (0,1,0) (0,0,1)" → vectors; nullopt on anything malformed.
std::optional<std::vector<glm::dvec3>> parseVectors(std::string_view s) {
  std::vector<glm::dvec3> out;
  s = trim(s);
  while (!s.empty()) {
    if (s.front() != '(') return std::nullopt;
    const auto close = s.find(')');
    if (close == std::string_view::npos) return std::nullopt;
    auto v = parseFiniteList(s.substr(1, close - 1));
    if (!v || v->size() != 3) return std::nullopt;
    out.emplace_back((*v)[0], (*v)[1], (*v)[2]);
    s = trim(s.substr(close + 1));
  }
  return out;
}

struct NrrdFields {
  std::optional<ScalarType> type;
  std::optional<std::int64_t> dimension;
  std::optional<Dims> sizes;
  std::optional<Endian> endian;
  std::optional<Encoding> encoding;
  std::optional<glm::dvec3> spacings;
  std::optional<std::vector<glm::dvec3>> directions;
  std::optional<glm::dvec3> origin;
  bool lps = false;
  bool ras = false;
  int directionsLine = 0;
};

Result<void> parseField(const std::string& path, int line, std::string_view key,
                        std::string_view value, NrrdFields& f, NrrdHeader& h) {
  const auto bad = [&](const std::string& msg) { return badInput(path, msg, line); };
  const std::string k = toLower(key);
  if (k == "type") {
    f.type = nrrdType(value);
    if (!f.type) {
      return bad("unsupported type \"" + std::string(value) +
                 "\" (DepthCue reads uint8, int16, uint16 and float)");
    }
  } else if (k == "dimension") {
    f.dimension = parseInt64(value);
    if (!f.dimension) return bad("dimension \"" + std::string(value) + "\" is not an integer");
    if (*f.dimension != 3) {
      return bad(strf("dimension is %lld; DepthCue reads 3-D volumes", (long long)*f.dimension));
    }
  } else if (k == "sizes") {
    auto w = splitWords(value);
    if (w.size() != 3) return bad("sizes must give three integers");
    Dims d{};
    for (int a = 0; a < 3; ++a) {
      auto n = parseInt64(w[a]);
      if (!n) return bad("sizes \"" + std::string(value) + "\" are not integers");
      if (*n <= 0) return bad("sizes must be positive, not \"" + std::string(value) + "\"");
      d[a] = *n;
    }
    f.sizes = d;
  } else if (k == "endian") {
    const std::string v = toLower(trim(value));
    if (v == "little") {
      f.endian = Endian::kLittle;
    } else if (v == "big") {
      f.endian = Endian::kBig;
    } else {
      return bad("endian must be little or big, not \"" + std::string(value) + "\"");
    }
  } else if (k == "encoding") {
    const std::string v = toLower(trim(value));
    if (v == "raw") {
      f.encoding = Encoding::kRaw;
    } else if (v == "gzip" || v == "gz") {
      f.encoding = Encoding::kGzip;
    } else {
      return bad("unsupported encoding \"" + std::string(value) + "\" (DepthCue reads raw, gzip)");
    }
  } else if (k == "spacings") {
    auto v = parseFiniteList(value);
    if (!v || v->size() != 3) return bad("spacings must give three finite numbers");
    f.spacings = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    auto ok = checkSpacing(*f.spacings, path, "spacings", line);
    if (!ok) return ok;
  } else if (k == "space directions") {
    f.directions = parseVectors(value);
    if (!f.directions || f.directions->size() != 3) {
      return bad("space directions must be three vectors like (1,0,0) (0,1,0) (0,0,1)");
    }
    f.directionsLine = line;
  } else if (k == "space origin") {
    auto v = parseVectors(value);
    if (!v || v->size() != 1) return bad("space origin must be one vector like (0,0,0)");
    f.origin = (*v)[0];
  } else if (k == "space") {
    const std::string v = toLower(trim(value));
    f.lps = v == "left-posterior-superior" || v == "lps";
    f.ras = v == "right-anterior-superior" || v == "ras";
  } else if (k == "data file" || k == "datafile") {
    const auto v = trim(value);
    if (v.empty()) return bad("data file is empty");
    if (v == "LIST" || splitWords(v).size() > 1) {
      return bad("data file lists or patterns are not supported; give one file");
    }
    h.dataFile = std::string(v);
  } else if (k == "byte skip" || k == "byteskip") {
    auto n = parseInt64(value);
    if (!n || *n < -1) return bad("byte skip must be an integer ≥ -1");
    h.byteSkip = *n;
  } else if (k == "line skip" || k == "lineskip") {
    auto n = parseInt64(value);
    if (!n || *n < 0) return bad("line skip must be a non-negative integer");
    if (*n > 0) return bad("line skip is not supported");
  }
  return {};  // other fields (content, kinds, units, ...) do not change the voxels
}

Result<void> finish(const std::string& path, NrrdFields& f, NrrdHeader& h) {
  if (!f.type) return badInput(path, "header has no type field");
  if (!f.dimension) return badInput(path, "header has no dimension field");
  if (!f.sizes) return badInput(path, "header has no sizes field");
  if (!f.encoding) return badInput(path, "header has no encoding field");
  h.type = *f.type;
  h.dims = *f.sizes;
  h.encoding = *f.encoding;
  if (bytesPerVoxel(h.type) > 1 && !f.endian) {
    return badInput(path, "header has no endian field, needed for multi-byte types");
  }
  h.endian = f.endian.value_or(Endian::kLittle);
  if (h.byteSkip == -1 && h.encoding != Encoding::kRaw) {
    return badInput(path, "byte skip -1 is only allowed with raw encoding");
  }
  const glm::dvec3 origin = f.origin.value_or(glm::dvec3(0.0));
  if (f.directions) {
    const auto& d = *f.directions;
    h.worldFromVoxel = worldFromAxes(d[0], d[1], d[2], origin);
    auto ok = checkWorldFromVoxel(h.worldFromVoxel, path, "space directions", f.directionsLine);
    if (!ok) return ok;
  } else {
    const glm::dvec3 s = f.spacings.value_or(glm::dvec3(1.0));
    h.worldFromVoxel = worldFromAxes({s.x, 0.0, 0.0}, {0.0, s.y, 0.0}, {0.0, 0.0, s.z}, origin);
  }
  if (f.lps) h.worldFromVoxel = rasFromLps(h.worldFromVoxel);
  h.patientOriented = f.lps || f.ras;
  return {};
}

Result<void> parseKeyValue(const std::string& path, int line, std::string_view key,
                           std::string_view value, NrrdHeader& h) {
  if (trim(key) != "depthcue_scaling") return {};
  auto v = parseFiniteList(value);
  if (!v || v->size() != 2 || (*v)[0] == 0.0) {
    return badInput(path, "depthcue_scaling must be two finite numbers, slope non-zero", line);
  }
  h.scaling = {(*v)[0], (*v)[1]};
  return {};
}

}  // namespace

Result<NrrdHeader> parseNrrdHeader(std::string_view text, const std::string& path) {
  NrrdHeader h;
  NrrdFields f;
  std::size_t pos = 0;
  int line = 0;
  bool ended = false;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    const bool last = eol == std::string_view::npos;
    if (last) eol = text.size();
    std::string_view s = text.substr(pos, eol - pos);
    if (!s.empty() && s.back() == '\r') s.remove_suffix(1);
    pos = last ? text.size() : eol + 1;
    ++line;
    if (line == 1) {
      if (s.size() != 8 || !s.starts_with("NRRD000") || s[7] < '1' || s[7] > '9') {
        return badInput(path, "not a NRRD file (the first line must be NRRD000N)", 1);
      }
      continue;
    }
    if (s.empty()) {
      ended = true;
      break;
    }
    if (s.front() == '#') continue;
    if (const auto kv = s.find(":="); kv != std::string_view::npos) {
      auto ok = parseKeyValue(path, line, s.substr(0, kv), s.substr(kv + 2), h);
      if (!ok) return std::unexpected(ok.error());
      continue;
    }
    const auto colon = s.find(": ");
    if (colon == std::string_view::npos) {
      return badInput(path, "header line is not \"field: value\"", line);
    }
    auto ok = parseField(path, line, s.substr(0, colon), trim(s.substr(colon + 2)), f, h);
    if (!ok) return std::unexpected(ok.error());
  }
  h.headerBytes = pos;
  if (!ended && h.dataFile.empty()) {
    return badInput(path, "header ends without a blank line and names no data file");
  }
  auto ok = finish(path, f, h);
  if (!ok) return std::unexpected(ok.error());
  return h;
}

Result<Volume> readNrrd(const std::string& path) {
  auto head = readFileHead(path, kMaxNrrdHeaderBytes);
  if (!head) return std::unexpected(head.error());
  auto h = parseNrrdHeader(*head, path);
  if (!h) return std::unexpected(h.error());

  std::string dataPath = path;
  std::uint64_t offset = h->headerBytes;
  if (!h->dataFile.empty()) {
    auto file = resolveDataFile(path, h->dataFile, "data file");
    if (!file) return std::unexpected(file.error());
    dataPath = *file;
    offset = 0;
  }
  // The size the header claims is checked against the file before anything is allocated.
  auto claimed = Volume::checkedByteSize(h->dims, h->type, path);
  if (!claimed) return std::unexpected(claimed.error());
  const std::uint64_t dataBytes = *claimed;
  if (h->encoding == Encoding::kRaw) {
    auto dsize = fileSize(dataPath);
    if (!dsize) return std::unexpected(dsize.error());
    if (h->byteSkip == -1) {
      if (*dsize < dataBytes) {
        return badInput(dataPath, strf("truncated: needs %llu bytes of data, holds %llu",
                                       (unsigned long long)dataBytes, (unsigned long long)*dsize));
      }
      offset = *dsize - dataBytes;
    } else {
      offset += static_cast<std::uint64_t>(h->byteSkip);
    }
  }
  auto fits = checkDataSize(dataPath, offset, h->encoding,
                            dataBytes + (h->encoding == Encoding::kGzip ? h->byteSkip : 0));
  if (!fits) return std::unexpected(fits.error());
  auto vol = Volume::allocate(h->dims, h->type, path);
  if (!vol) return vol;
  auto s = ByteStream::open(dataPath, h->encoding, offset);
  if (!s) return std::unexpected(s.error());
  if (h->encoding == Encoding::kGzip && h->byteSkip > 0) {
    auto sk = s->skip(static_cast<std::uint64_t>(h->byteSkip), "byte skip");
    if (!sk) return std::unexpected(sk.error());
  }
  auto r = s->readExact(vol->bytes(), "voxel data");
  if (r) r = s->expectEnd();
  if (!r) return std::unexpected(r.error());
  toNativeEndian(vol->bytes(), bytesPerVoxel(h->type), h->endian);
  vol->setWorldFromVoxel(h->worldFromVoxel);
  vol->setPatientOriented(h->patientOriented);
  vol->setScaling(h->scaling);
  return vol;
}

Result<void> writeNrrd(const Volume& volume, const std::string& path, bool compress) {
  const auto& d = volume.dims();
  const auto& m = volume.worldFromVoxel();
  std::string header = "NRRD0004\n# written by DepthCue\n";
  header +=
      strf("type: %s\ndimension: 3\nspace: right-anterior-superior\n", nrrdTypeName(volume.type()));
  header += strf("sizes: %lld %lld %lld\n", (long long)d[0], (long long)d[1], (long long)d[2]);
  header += "space directions:";
  for (int a = 0; a < 3; ++a) header += strf(" (%.17g,%.17g,%.17g)", m[a][0], m[a][1], m[a][2]);
  header += strf("\nspace origin: (%.17g,%.17g,%.17g)\n", m[3][0], m[3][1], m[3][2]);
  header += strf("endian: %s\nencoding: %s\n", nativeEndian() == Endian::kLittle ? "little" : "big",
                 compress ? "gzip" : "raw");
  const auto& sc = volume.scaling();
  if (sc.slope != 1.0 || sc.intercept != 0.0) {
    header += strf("depthcue_scaling:=%.17g %.17g\n", sc.slope, sc.intercept);
  }
  header += "\n";
  return writeVolumeBytes(path, header, volume.bytes(), compress);
}

}  // namespace dc::volume
