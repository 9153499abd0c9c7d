#include "volume/vtkjs_io.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "volume/base/format.h"
#include "volume/json_fields.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

using nlohmann::json;

Result<std::vector<double>> numbers(const json& v, const char* key, std::size_t n,
                                    const std::string& path) {
  return jsonNumberArray(v, strf("\"%s\"", key), n, path);
}

Result<ScalarType> arrayType(const std::string& name, const std::string& path) {
  if (name == "Uint8Array" || name == "Uint8ClampedArray") return ScalarType::kU8;
  if (name == "Int16Array") return ScalarType::kI16;
  if (name == "Uint16Array") return ScalarType::kU16;
  if (name == "Float32Array") return ScalarType::kF32;
  return badInput(path, "unsupported dataType \"" + name +
                            "\" (DepthCue reads Uint8Array, Int16Array, Uint16Array, "
                            "Float32Array)");
}

// The scalar array: the one registered with setScalars, else the first.
Result<const json*> scalarArray(const json& j, const std::string& path) {
  const json& arrays = jsonField(jsonField(j, "pointData"), "arrays");
  if (!arrays.is_array() || arrays.empty()) return badInput(path, "pointData has no arrays");
  for (const json& a : arrays) {
    if (jsonField(jsonField(jsonField(a, "data"), "ref"), "registration") == "setScalars") {
      return &jsonField(a, "data");
    }
  }
  return &jsonField(arrays[0], "data");
}

Result<void> parseArray(const json& data, const std::string& path, VtkJsIndex& x) {
  if (!jsonField(data, "dataType").is_string()) return badInput(path, "array has no dataType");
  auto type = arrayType(jsonField(data, "dataType").get<std::string>(), path);
  if (!type) return std::unexpected(type.error());
  x.type = *type;
  const json& comps = jsonField(data, "numberOfComponents");
  if (!comps.is_null() && comps != 1) {
    return badInput(path, "numberOfComponents must be 1 (one scalar per voxel)");
  }
  const json& ref = jsonField(data, "ref");
  const json& encode = jsonField(ref, "encode");
  if (encode == "BigEndian") {
    x.endian = Endian::kBig;
  } else if (!encode.is_null() && encode != "LittleEndian") {
    return badInput(path, "ref.encode must be LittleEndian or BigEndian");
  }
  const json& id = jsonField(ref, "id");
  const json& base = jsonField(ref, "basepath");
  if (!id.is_string() || id.get<std::string>().empty() ||
      id.get<std::string>().find('/') != std::string::npos) {
    return badInput(path, "ref.id must name the data file");
  }
  std::filesystem::path p = base.is_string() ? base.get<std::string>() : std::string();
  if (p.is_absolute()) return badInput(path, "ref.basepath must be relative");
  x.dataPath = (p / id.get<std::string>()).string();
  const json& size = jsonField(data, "size");
  if (!size.is_null()) {
    const std::uint64_t n = static_cast<std::uint64_t>(x.dims[0]) * x.dims[1] * x.dims[2];
    if (!size.is_number_integer() || size.get<std::int64_t>() < 0 ||
        static_cast<std::uint64_t>(size.get<std::int64_t>()) != n) {
      return badInput(path, strf("array size %s disagrees with the extent (%llu voxels)",
                                 size.dump().c_str(), (unsigned long long)n));
    }
  }
  return {};
}

}  // namespace

Result<VtkJsIndex> parseVtkJsIndex(std::string_view text, const std::string& path) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return badInput(path, "index.json is not a JSON object");
  if (jsonField(j, "vtkClass") != "vtkImageData") {
    return badInput(path, "vtkClass must be vtkImageData");
  }
  VtkJsIndex x;
  auto extent = numbers(jsonField(j, "extent"), "extent", 6, path);
  if (!extent) return std::unexpected(extent.error());
  glm::dvec3 start;
  for (int a = 0; a < 3; ++a) {
    const double lo = (*extent)[2 * a], hi = (*extent)[2 * a + 1];
    if (lo != std::floor(lo) || hi != std::floor(hi) || hi < lo || hi - lo >= 1e9 ||
        std::fabs(lo) > 1e9) {
      return badInput(path, "extent must be integer pairs lo ≤ hi");
    }
    x.dims[a] = static_cast<std::int64_t>(hi - lo) + 1;
    start[a] = lo;
  }
  glm::dvec3 spacing(1.0), origin(0.0);
  glm::dmat3 direction(1.0);
  if (j.contains("spacing")) {
    auto s = numbers(jsonField(j, "spacing"), "spacing", 3, path);
    if (!s) return std::unexpected(s.error());
    spacing = {(*s)[0], (*s)[1], (*s)[2]};
    auto ok = checkSpacing(spacing, path, "spacing");
    if (!ok) return std::unexpected(ok.error());
  }
  if (j.contains("origin")) {
    auto o = numbers(jsonField(j, "origin"), "origin", 3, path);
    if (!o) return std::unexpected(o.error());
    origin = {(*o)[0], (*o)[1], (*o)[2]};
  }
  if (j.contains("direction")) {
    // vtk.js stores the 3×3 direction column by column: entries 0..2 are the i axis.
    auto d = numbers(jsonField(j, "direction"), "direction", 9, path);
    if (!d) return std::unexpected(d.error());
    for (int c = 0; c < 3; ++c) direction[c] = {(*d)[3 * c], (*d)[3 * c + 1], (*d)[3 * c + 2]};
    x.patientOriented = direction != glm::dmat3(1.0);
  }
  const glm::dvec3 o = origin + direction * (spacing * start);
  x.worldFromVoxel = worldFromAxes(direction[0] * spacing.x, direction[1] * spacing.y,
                                   direction[2] * spacing.z, o);
  auto ok = checkWorldFromVoxel(x.worldFromVoxel, path, "direction and spacing");
  if (!ok) return std::unexpected(ok.error());
  auto data = scalarArray(j, path);
  if (!data) return std::unexpected(data.error());
  ok = parseArray(**data, path, x);
  if (!ok) return std::unexpected(ok.error());
  return x;
}

Result<Volume> readVtkJs(const std::string& folder) {
  const std::string indexPath = (std::filesystem::path(folder) / "index.json").string();
  auto text = readTextFile(indexPath);
  if (!text) return std::unexpected(text.error());
  auto x = parseVtkJsIndex(*text, indexPath);
  if (!x) return std::unexpected(x.error());
  std::string data = (std::filesystem::path(folder) / x->dataPath).string();
  Encoding enc = Encoding::kRaw;
  std::error_code ec;
  if (std::filesystem::exists(data + ".gz", ec)) {
    data += ".gz";
    enc = Encoding::kGzip;
  } else if (!std::filesystem::exists(data, ec)) {
    return badInput(indexPath, "data file " + x->dataPath + "(.gz) does not exist");
  }
  // The size the header claims is checked against the file before anything is allocated.
  auto claimed = Volume::checkedByteSize(x->dims, x->type, indexPath);
  if (!claimed) return std::unexpected(claimed.error());
  auto fits = checkDataSize(data, 0, enc, *claimed);
  if (!fits) return std::unexpected(fits.error());
  auto vol = Volume::allocate(x->dims, x->type, indexPath);
  if (!vol) return vol;
  auto r = readVoxelData(data, 0, enc, x->endian, bytesPerVoxel(x->type), vol->bytes());
  if (!r) return std::unexpected(r.error());
  vol->setWorldFromVoxel(x->worldFromVoxel);
  vol->setPatientOriented(x->patientOriented);
  return vol;
}

}  // namespace dc::volume
