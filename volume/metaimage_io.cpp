#include "volume/metaimage_io.h"

#include <filesystem>
#include <optional>

#include "volume/base/format.h"
#include "volume/header_fields.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

constexpr std::size_t kMaxHeaderBytes = 1u << 20;

struct Fields {
  std::optional<std::int64_t> ndims;
  std::optional<Dims> dims;
  std::optional<ScalarType> type;
  std::optional<glm::dvec3> spacing;
  glm::dvec3 offset{0.0};
  glm::dmat3 direction{1.0};
  int directionLine = 0;
};

std::optional<bool> parseBool(std::string_view v) {
  const std::string s = toLower(trim(v));
  if (s == "true" || s == "1") return true;
  if (s == "false" || s == "0") return false;
  return std::nullopt;
}

Result<void> parseField(const std::string& path, int line, const std::string& key,
                        std::string_view value, Fields& f, MetaImageHeader& h) {
  const auto bad = [&](const std::string& msg) { return badInput(path, msg, line); };
  const auto vec = [&](std::size_t n) -> Result<std::vector<double>> {
    auto v = parseFiniteList(value);
    if (!v || v->size() != n) return bad(strf("%s must give %zu finite numbers", key.c_str(), n));
    return *v;
  };
  if (key == "ndims") {
    f.ndims = parseInt64(value);
    if (!f.ndims) return bad("NDims is not an integer");
    if (*f.ndims != 3)
      return bad(strf("NDims is %lld; DepthCue reads 3-D volumes", (long long)*f.ndims));
  } else if (key == "dimsize") {
    auto w = splitWords(value);
    if (w.size() != 3) return bad("DimSize must give three integers");
    Dims d{};
    for (int a = 0; a < 3; ++a) {
      auto n = parseInt64(w[a]);
      if (!n || *n <= 0) return bad("DimSize must be positive integers");
      d[a] = *n;
    }
    f.dims = d;
  } else if (key == "elementtype") {
    const std::string t(trim(value));
    if (t == "MET_UCHAR") {
      f.type = ScalarType::kU8;
    } else if (t == "MET_SHORT") {
      f.type = ScalarType::kI16;
    } else if (t == "MET_USHORT") {
      f.type = ScalarType::kU16;
    } else if (t == "MET_FLOAT") {
      f.type = ScalarType::kF32;
    } else {
      return bad("unsupported ElementType " + t +
                 " (DepthCue reads MET_UCHAR, MET_SHORT, MET_USHORT, MET_FLOAT)");
    }
  } else if (key == "elementspacing" || (key == "elementsize" && !f.spacing)) {
    auto v = vec(3);
    if (!v) return std::unexpected(v.error());
    f.spacing = glm::dvec3((*v)[0], (*v)[1], (*v)[2]);
    auto ok = checkSpacing(*f.spacing, path, "ElementSpacing", line);
    if (!ok) return ok;
  } else if (key == "offset" || key == "position" || key == "origin") {
    auto v = vec(3);
    if (!v) return std::unexpected(v.error());
    f.offset = {(*v)[0], (*v)[1], (*v)[2]};
  } else if (key == "transformmatrix" || key == "rotation" || key == "orientation") {
    // ITK writes each axis direction contiguously: entries 3a..3a+2 are axis a.
    auto v = vec(9);
    if (!v) return std::unexpected(v.error());
    for (int a = 0; a < 3; ++a) f.direction[a] = {(*v)[3 * a], (*v)[3 * a + 1], (*v)[3 * a + 2]};
    f.directionLine = line;
  } else if (key == "elementbyteordermsb" || key == "binarydatabyteordermsb") {
    auto b = parseBool(value);
    if (!b) return bad(key + " must be True or False");
    h.endian = *b ? Endian::kBig : Endian::kLittle;
  } else if (key == "compresseddata") {
    auto b = parseBool(value);
    if (!b) return bad("CompressedData must be True or False");
    h.encoding = *b ? Encoding::kGzip : Encoding::kRaw;
  } else if (key == "elementnumberofchannels") {
    if (parseInt64(value) != 1) return bad("ElementNumberOfChannels must be 1");
  } else if (key == "headersize") {
    auto n = parseInt64(value);
    if (!n || *n < -1) return bad("HeaderSize must be an integer ≥ -1");
    h.headerSize = *n;
  } else if (key == "objecttype") {
    if (toLower(trim(value)) != "image") return bad("ObjectType must be Image");
  }
  return {};
}

Result<void> finish(const std::string& path, const Fields& f, MetaImageHeader& h) {
  if (!f.ndims) return badInput(path, "header has no NDims");
  if (!f.dims) return badInput(path, "header has no DimSize");
  if (!f.type) return badInput(path, "header has no ElementType");
  if (h.dataFile.empty()) return badInput(path, "header has no ElementDataFile");
  if (h.headerSize == -1 && h.encoding != Encoding::kRaw) {
    return badInput(path, "HeaderSize = -1 needs uncompressed data");
  }
  h.dims = *f.dims;
  h.type = *f.type;
  const glm::dvec3 s = f.spacing.value_or(glm::dvec3(1.0));
  const glm::dmat4 lps =
      worldFromAxes(f.direction[0] * s.x, f.direction[1] * s.y, f.direction[2] * s.z, f.offset);
  auto ok = checkWorldFromVoxel(lps, path, "TransformMatrix", f.directionLine);
  if (!ok) return ok;
  h.worldFromVoxel = rasFromLps(lps);
  h.patientOriented = f.directionLine > 0;
  return {};
}

}  // namespace

Result<MetaImageHeader> parseMetaImageHeader(std::string_view text, const std::string& path) {
  MetaImageHeader h;
  Fields f;
  std::size_t pos = 0;
  int line = 0;
  while (pos < text.size() && h.dataFile.empty()) {
    std::size_t eol = text.find('\n', pos);
    const bool last = eol == std::string_view::npos;
    if (last) eol = text.size();
    std::string_view s = text.substr(pos, eol - pos);
    pos = last ? text.size() : eol + 1;
    ++line;
    s = trim(s);
    if (s.empty() || s.front() == '#') continue;
    const auto eq = s.find('=');
    if (eq == std::string_view::npos) return badInput(path, "line is not \"Key = Value\"", line);
    const std::string key = toLower(trim(s.substr(0, eq)));
    const std::string_view value = trim(s.substr(eq + 1));
    if (key == "elementdatafile") {
      if (value.empty()) return badInput(path, "ElementDataFile is empty", line);
      if (value == "LIST" || splitWords(value).size() > 1) {
        return badInput(path, "ElementDataFile lists and patterns are not supported", line);
      }
      h.dataFile = std::string(value);
      continue;
    }
    auto ok = parseField(path, line, key, value, f, h);
    if (!ok) return std::unexpected(ok.error());
  }
  h.headerBytes = pos;
  auto ok = finish(path, f, h);
  if (!ok) return std::unexpected(ok.error());
  return h;
}

Result<Volume> readMetaImage(const std::string& path) {
  auto head = readFileHead(path, kMaxHeaderBytes);
  if (!head) return std::unexpected(head.error());
  auto h = parseMetaImageHeader(*head, path);
  if (!h) return std::unexpected(h.error());
  const bool local = h->dataFile == "LOCAL";
  std::string data = path;
  std::uint64_t offset = h->headerBytes;
  if (!local) {
    auto file = resolveDataFile(path, h->dataFile, "ElementDataFile");
    if (!file) return std::unexpected(file.error());
    data = *file;
    offset = 0;
  }
  // The size the header claims is checked against the file before anything is allocated.
  auto claimed = Volume::checkedByteSize(h->dims, h->type, path);
  if (!claimed) return std::unexpected(claimed.error());
  if (h->headerSize == -1) {
    auto dsize = fileSize(data);
    if (!dsize) return std::unexpected(dsize.error());
    if (*dsize < offset + *claimed) {
      return badInput(data,
                      strf("truncated: needs %llu bytes of data", (unsigned long long)*claimed));
    }
    offset = *dsize - *claimed;
  } else {
    offset += static_cast<std::uint64_t>(h->headerSize);
  }
  auto fits = checkDataSize(data, offset, h->encoding, *claimed);
  if (!fits) return std::unexpected(fits.error());
  auto vol = Volume::allocate(h->dims, h->type, path);
  if (!vol) return vol;
  auto r =
      readVoxelData(data, offset, h->encoding, h->endian, bytesPerVoxel(h->type), vol->bytes());
  if (!r) return std::unexpected(r.error());
  vol->setWorldFromVoxel(h->worldFromVoxel);
  vol->setPatientOriented(h->patientOriented);
  return vol;
}

}  // namespace dc::volume
