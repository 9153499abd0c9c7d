#include "volume/raw_io.h"

#include <filesystem>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/gzip_writer.h"
#include "volume/header_fields.h"
#include "volume/json_fields.h"
#include "volume/slice_series.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

using nlohmann::json;

Result<std::vector<double>> numbers(const json& j, const char* key, std::size_t n,
                                    const std::string& path) {
  return jsonNumberArray(jsonField(j, key), strf("\"%s\"", key), n, path);
}

Result<double> number(const json& v, const char* what, const std::string& path) {
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    return badInput(path, strf("%s must be a finite number", what));
  }
  return v.get<double>();
}

Result<std::string> text(const json& j, const char* key, const std::string& path) {
  if (!jsonField(j, key).is_string()) return badInput(path, strf("\"%s\" must be a string", key));
  return jsonField(j, key).get<std::string>();
}

Result<std::int64_t> integer(const json& j, const char* key, const std::string& path) {
  const json& v = jsonField(j, key);
  if (!v.is_number_integer()) return badInput(path, strf("\"%s\" must be an integer", key));
  return v.get<std::int64_t>();
}

Result<void> parseLayout(const json& j, const std::string& path, RawSidecar& s) {
  const bool series = j.contains("slices");
  auto dims = numbers(j, "dims", series ? 2 : 3, path);
  if (!dims) return std::unexpected(dims.error());
  for (std::size_t a = 0; a < dims->size(); ++a) {
    const double d = (*dims)[a];
    if (d != std::floor(d) || d < 1 || d > 1e9) {
      return badInput(path, "\"dims\" must be positive integers");
    }
    s.dims[a] = static_cast<std::int64_t>(d);
  }
  auto type = text(j, "type", path);
  if (!type) return std::unexpected(type.error());
  auto t = parseTypeName(*type);
  if (!t)
    return badInput(path,
                    "unsupported \"type\" \"" + *type + "\" (" + nameList(kScalarTypeNames) + ")");
  s.type = *t;
  if (j.contains("endian")) {
    auto e = text(j, "endian", path);
    if (!e || (*e != "little" && *e != "big")) {
      return badInput(path, "\"endian\" must be \"little\" or \"big\"");
    }
    s.endian = *e == "big" ? Endian::kBig : Endian::kLittle;
  } else if (bytesPerVoxel(s.type) > 1) {
    return badInput(path, "\"endian\" is needed for multi-byte types");
  }
  if (j.contains("encoding")) {
    auto e = text(j, "encoding", path);
    if (!e || (*e != "raw" && *e != "gzip")) {
      return badInput(path, "\"encoding\" must be \"raw\" or \"gzip\"");
    }
    s.encoding = *e == "gzip" ? Encoding::kGzip : Encoding::kRaw;
  }
  if (j.contains("offset")) {
    auto o = integer(j, "offset", path);
    if (!o || *o < 0) return badInput(path, "\"offset\" must be a non-negative integer");
    s.offset = static_cast<std::uint64_t>(*o);
  }
  return {};
}

Result<void> parseGeometry(const json& j, const std::string& path, RawSidecar& s) {
  glm::dvec3 spacing(1.0), origin(0.0);
  if (j.contains("spacing")) {
    auto v = numbers(j, "spacing", 3, path);
    if (!v) return std::unexpected(v.error());
    spacing = {(*v)[0], (*v)[1], (*v)[2]};
    auto ok = checkSpacing(spacing, path, "\"spacing\"");
    if (!ok) return ok;
  }
  if (j.contains("origin")) {
    auto v = numbers(j, "origin", 3, path);
    if (!v) return std::unexpected(v.error());
    origin = {(*v)[0], (*v)[1], (*v)[2]};
  }
  s.worldFromVoxel = worldFromAxes({spacing.x, 0, 0}, {0, spacing.y, 0}, {0, 0, spacing.z}, origin);
  if (j.contains("world_from_voxel")) {
    const json& m = jsonField(j, "world_from_voxel");
    if (!m.is_array() || m.size() != 4) {
      return badInput(path, "\"world_from_voxel\" must be 4 rows of 4 numbers");
    }
    for (int r = 0; r < 4; ++r) {
      auto row = jsonNumberArray(m[r], "a \"world_from_voxel\" row", 4, path);
      if (!row) return std::unexpected(row.error());
      for (int c = 0; c < 4; ++c) s.worldFromVoxel[c][r] = (*row)[c];
    }
    auto ok = checkWorldFromVoxel(s.worldFromVoxel, path, "\"world_from_voxel\"");
    if (!ok) return ok;
    s.patientOriented = true;
  }
  if (j.contains("scaling")) {
    const json& sc = jsonField(j, "scaling");
    if (!sc.is_object()) return badInput(path, "\"scaling\" must be an object");
    auto slope = sc.contains("slope") ? number(jsonField(sc, "slope"), "\"slope\"", path) : 1.0;
    auto inter =
        sc.contains("intercept") ? number(jsonField(sc, "intercept"), "\"intercept\"", path) : 0.0;
    if (!slope || !inter || *slope == 0.0) {
      return badInput(path, "\"scaling\" needs a finite non-zero slope and a finite intercept");
    }
    s.scaling = {*slope, *inter};
  }
  return {};
}

}  // namespace

std::optional<ScalarType> parseTypeName(std::string_view name) {
  const std::string n = toLower(name);
  if (n == "u8" || n == "uint8" || n == "uchar") return ScalarType::kU8;
  if (n == "i16" || n == "int16" || n == "short") return ScalarType::kI16;
  if (n == "u16" || n == "uint16" || n == "ushort") return ScalarType::kU16;
  if (n == "f32" || n == "float32" || n == "float") return ScalarType::kF32;
  return std::nullopt;
}

Result<RawSidecar> parseRawSidecar(std::string_view text, const std::string& path) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return badInput(path, "sidecar is not valid JSON");
  if (!j.is_object()) return badInput(path, "sidecar must be a JSON object");
  RawSidecar s;
  auto ok = parseLayout(j, path, s);
  if (ok) ok = parseGeometry(j, path, s);
  if (!ok) return std::unexpected(ok.error());
  if (j.contains("data")) {
    auto d = volume::text(j, "data", path);
    if (!d || d->empty()) return badInput(path, "\"data\" must name a file");
    s.data = *d;
  }
  if (j.contains("slices")) {
    auto p = volume::text(j, "slices", path);
    if (!p) return std::unexpected(p.error());
    auto pat = checkSlicePattern(*p);
    if (!pat) return badInput(path, "\"slices\" " + pat.error().message);
    s.slices = *p;
    auto first = integer(j, "first", path);
    auto last = integer(j, "last", path);
    if (!first || !last || *first < 0 || *last < *first || *last - *first >= 100000) {
      return badInput(path, "\"first\" and \"last\" must be integers, 0 ≤ first ≤ last");
    }
    s.first = *first;
    s.dims[2] = *last - *first + 1;
    if (s.encoding != Encoding::kRaw || s.offset != 0) {
      return badInput(path, "slice series are read raw, without \"offset\"");
    }
  }
  return s;
}

std::optional<std::string> findSidecar(const std::string& dataPath) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(dataPath + ".json", ec)) return dataPath + ".json";
  std::filesystem::path p(dataPath);
  if (p.has_extension()) {
    p.replace_extension(".json");
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
  }
  return std::nullopt;
}

Result<Volume> readRawWithSidecar(const std::string& sidecarPath, const std::string& dataPath) {
  auto text = readTextFile(sidecarPath);
  if (!text) return std::unexpected(text.error());
  auto s = parseRawSidecar(*text, sidecarPath);
  if (!s) return std::unexpected(s.error());
  const auto dir = std::filesystem::path(sidecarPath).parent_path();
  if (!s->slices.empty()) {
    auto files = sliceFilesFromPattern((dir / s->slices).string(), s->first, s->dims[2]);
    auto vol = readSliceFiles(files, s->dims[0], s->dims[1], s->type, s->endian, sidecarPath);
    if (!vol) return vol;
    vol->setWorldFromVoxel(s->worldFromVoxel);
    vol->setPatientOriented(s->patientOriented);
    vol->setScaling(s->scaling);
    return vol;
  }
  std::string data = dataPath;
  if (data.empty()) {
    if (!s->data.empty()) {
      data = (dir / s->data).string();
    } else if (sidecarPath.ends_with(".json")) {
      data = sidecarPath.substr(0, sidecarPath.size() - 5);
    }
    std::error_code ec;
    if (data.empty() || !std::filesystem::exists(data, ec)) {
      return badInput(sidecarPath, "names no data file that exists (give \"data\")");
    }
  }
  // The size the header claims is checked against the file before anything is allocated.
  auto claimed = Volume::checkedByteSize(s->dims, s->type, sidecarPath);
  if (!claimed) return std::unexpected(claimed.error());
  auto fits = checkDataSize(data, s->offset, s->encoding, *claimed);
  if (!fits) return std::unexpected(fits.error());
  auto vol = Volume::allocate(s->dims, s->type, sidecarPath);
  if (!vol) return vol;
  auto r =
      readVoxelData(data, s->offset, s->encoding, s->endian, bytesPerVoxel(s->type), vol->bytes());
  if (!r) return std::unexpected(r.error());
  vol->setWorldFromVoxel(s->worldFromVoxel);
  vol->setPatientOriented(s->patientOriented);
  vol->setScaling(s->scaling);
  return vol;
}

Result<void> writeRaw(const Volume& volume, const std::string& path) {
  const auto& d = volume.dims();
  const auto& m = volume.worldFromVoxel();
  json j;
  j["dims"] = {d[0], d[1], d[2]};
  j["type"] = std::string(toString(volume.type()));
  j["endian"] = nativeEndian() == Endian::kLittle ? "little" : "big";
  j["data"] = std::filesystem::path(path).filename().string();
  json rows = json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
  j["world_from_voxel"] = rows;
  j["scaling"] = {{"slope", volume.scaling().slope}, {"intercept", volume.scaling().intercept}};
  auto r = writeVolumeBytes(path, {}, volume.bytes(), false);
  if (!r) return r;
  const std::string text = j.dump(2) + "\n";
  return writeVolumeBytes(path + ".json", text, {}, false);
}

}  // namespace dc::volume
