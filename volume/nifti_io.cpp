#include "volume/nifti_io.h"

#include <cmath>
#include <cstring>
#include <filesystem>

#include "volume/base/format.h"
#include "volume/volume_geometry.h"

namespace dc::volume {
namespace {

// Field reader over the header bytes in the file's byte order.
struct NiftiFields {
  std::span<const std::byte> b;
  bool swap = false;
  template <class T>
  T get(std::size_t offset) const {
    T v;
    std::memcpy(&v, b.data() + offset, sizeof v);
    if (swap) {
      if constexpr (sizeof(T) == 2) {
        std::uint16_t u;
        std::memcpy(&u, &v, 2);
        u = __builtin_bswap16(u);
        std::memcpy(&v, &u, 2);
      } else if constexpr (sizeof(T) == 4) {
        std::uint32_t u;
        std::memcpy(&u, &v, 4);
        u = __builtin_bswap32(u);
        std::memcpy(&v, &u, 4);
      }
    }
    return v;
  }
  double f(std::size_t offset) const { return static_cast<double>(get<float>(offset)); }
};

Result<ScalarType> niftiType(const NiftiFields& f, const std::string& path) {
  const auto datatype = f.get<std::int16_t>(70);
  switch (datatype) {
    case 2:
      return ScalarType::kU8;
    case 4:
      return ScalarType::kI16;
    case 512:
      return ScalarType::kU16;
    case 16:
      return ScalarType::kF32;
    default:
      return badInput(path, strf("unsupported datatype %d (DepthCue reads uint8 = 2, int16 = 4, "
                                 "uint16 = 512, float32 = 16)",
                                 datatype));
  }
}

// NIfTI-1 method 2: rotation from the quaternion (b, c, d), qfac from pixdim[0].
glm::dmat4 qformMatrix(const NiftiFields& f, const glm::dvec3& pixdim) {
  const double b = f.f(256), c = f.f(260), d = f.f(264);
  const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
  const double qfac = f.f(76) < 0.0 ? -1.0 : 1.0;
  const glm::dvec3 r0(a * a + b * b - c * c - d * d, 2 * (b * c + a * d), 2 * (b * d - a * c));
  const glm::dvec3 r1(2 * (b * c - a * d), a * a + c * c - b * b - d * d, 2 * (c * d + a * b));
  const glm::dvec3 r2(2 * (b * d + a * c), 2 * (c * d - a * b), a * a + d * d - c * c - b * b);
  return worldFromAxes(r0 * pixdim.x, r1 * pixdim.y, r2 * (pixdim.z * qfac),
                       {f.f(268), f.f(272), f.f(276)});
}

Result<glm::dmat4> niftiGeometry(const NiftiFields& f, const std::string& path) {
  const glm::dvec3 pixdim(f.f(80), f.f(84), f.f(88));
  const auto qformCode = f.get<std::int16_t>(252);
  const auto sformCode = f.get<std::int16_t>(254);
  glm::dmat4 m(1.0);
  const char* field = "pixdim";
  if (sformCode > 0) {
    field = "srow_x/y/z (sform)";
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) m[c][r] = f.f(280 + 16 * r + 4 * c);
    }
  } else {
    auto ok = checkSpacing(pixdim, path, "pixdim[1..3]");
    if (!ok) return std::unexpected(ok.error());
    if (qformCode > 0) {
      field = "quatern_b/c/d (qform)";
      m = qformMatrix(f, pixdim);
    } else {
      m = worldFromAxes({pixdim.x, 0, 0}, {0, pixdim.y, 0}, {0, 0, pixdim.z}, glm::dvec3(0.0));
    }
  }
  auto ok = checkWorldFromVoxel(m, path, field);
  if (!ok) return std::unexpected(ok.error());
  return m;
}

}  // namespace

Result<NiftiHeader> parseNiftiHeader(std::span<const std::byte> bytes, const std::string& path) {
  if (bytes.size() < kNiftiHeaderBytes) return badInput(path, "truncated NIfTI header");
  NiftiFields f{bytes, false};
  NiftiHeader h;
  if (f.get<std::int32_t>(0) != 348) {
    f.swap = true;
    if (f.get<std::int32_t>(0) != 348) {
      return badInput(path, "not a NIfTI-1 file (sizeof_hdr is not 348)");
    }
  }
  h.endian = (nativeEndian() == Endian::kLittle) != f.swap ? Endian::kLittle : Endian::kBig;
  const char* magic = reinterpret_cast<const char*>(bytes.data() + 344);
  if (std::memcmp(magic, "n+1", 4) == 0) {
    h.pair = false;
  } else if (std::memcmp(magic, "ni1", 4) == 0) {
    h.pair = true;
  } else {
    return badInput(path, "not a NIfTI-1 file (magic is not n+1 or ni1)");
  }
  const auto ndim = f.get<std::int16_t>(40);
  if (ndim < 1 || ndim > 7) return badInput(path, strf("dim[0] is %d, must be 1..7", ndim));
  for (int a = 0; a < 3; ++a) {
    const auto n = a < ndim ? f.get<std::int16_t>(42 + 2 * a) : std::int16_t{1};
    if (n <= 0) return badInput(path, strf("dim[%d] is %d, must be positive", a + 1, n));
    h.dims[a] = n;
  }
  for (int a = 3; a < ndim; ++a) {
    const auto n = f.get<std::int16_t>(42 + 2 * a);
    if (n > 1) {
      return badInput(path,
                      strf("dim[%d] is %d: DepthCue reads 3-D volumes, not series", a + 1, n));
    }
  }
  auto type = niftiType(f, path);
  if (!type) return std::unexpected(type.error());
  h.type = *type;
  const double voxOffset = f.f(108);
  const double minOffset = h.pair ? 0.0 : 352.0;
  if (!std::isfinite(voxOffset) || voxOffset < minOffset || voxOffset > 1e12 ||
      voxOffset != std::floor(voxOffset)) {
    return badInput(path, strf("vox_offset %g is not a whole number ≥ %g", voxOffset, minOffset));
  }
  h.voxOffset = static_cast<std::uint64_t>(voxOffset);
  const double slope = f.f(112), inter = f.f(116);
  if (std::isfinite(slope) && slope != 0.0) {  // slope 0 (or NaN) means no scaling
    h.scaling = {slope, std::isfinite(inter) ? inter : 0.0};
  }
  auto m = niftiGeometry(f, path);
  if (!m) return std::unexpected(m.error());
  h.worldFromVoxel = *m;
  h.patientOriented = f.get<std::int16_t>(252) > 0 || f.get<std::int16_t>(254) > 0;
  return h;
}

Result<Volume> readNifti(const std::string& path) {
  std::byte magic[2]{};
  {
    auto probe = ByteStream::open(path, Encoding::kRaw);
    if (!probe) return std::unexpected(probe.error());
    auto n = probe->readSome(magic);
    if (!n) return std::unexpected(n.error());
  }
  const Encoding enc = (magic[0] == std::byte{0x1f} && magic[1] == std::byte{0x8b})
                           ? Encoding::kGzip
                           : Encoding::kRaw;
  auto s = ByteStream::open(path, enc);
  if (!s) return std::unexpected(s.error());
  std::byte header[kNiftiHeaderBytes];
  auto r = s->readExact(header, "the NIfTI header");
  if (!r) return std::unexpected(r.error());
  auto h = parseNiftiHeader(header, path);
  if (!h) return std::unexpected(h.error());

  std::string dataPath = path;
  Encoding dataEnc = enc;
  std::uint64_t offset = h->voxOffset;
  if (h->pair) {
    std::string p = path;
    if (p.ends_with(".gz")) p.resize(p.size() - 3);
    if (!p.ends_with(".hdr")) return badInput(path, "a two-file NIfTI header must end in .hdr");
    p.replace(p.size() - 4, 4, ".img");
    dataPath = std::filesystem::exists(p + ".gz") && !std::filesystem::exists(p) ? p + ".gz" : p;
    dataEnc = dataPath.ends_with(".gz") ? Encoding::kGzip : Encoding::kRaw;
  }
  // The size the header claims is checked against the file before anything is allocated.
  auto claimed = Volume::checkedByteSize(h->dims, h->type, path);
  if (!claimed) return std::unexpected(claimed.error());
  auto fits = h->pair ? checkDataSize(dataPath, dataEnc == Encoding::kRaw ? offset : 0, dataEnc,
                                      *claimed + (dataEnc == Encoding::kGzip ? offset : 0))
                      : checkDataSize(path, enc == Encoding::kRaw ? offset : 0, enc,
                                      *claimed + (enc == Encoding::kGzip ? offset : 0));
  if (!fits) return std::unexpected(fits.error());
  auto vol = Volume::allocate(h->dims, h->type, path);
  if (!vol) return vol;
  if (h->pair) {
    auto d = ByteStream::open(dataPath, dataEnc, dataEnc == Encoding::kRaw ? offset : 0);
    if (!d) return std::unexpected(d.error());
    if (dataEnc == Encoding::kGzip) r = d->skip(offset, "vox_offset");
    if (r) r = d->readExact(vol->bytes(), "voxel data");
    if (r) r = d->expectEnd();
  } else {
    r = s->skip(offset - kNiftiHeaderBytes, "the header extension");
    if (r) r = s->readExact(vol->bytes(), "voxel data");
    if (r) r = s->expectEnd();
  }
  if (!r) return std::unexpected(r.error());
  toNativeEndian(vol->bytes(), bytesPerVoxel(h->type), h->endian);
  vol->setWorldFromVoxel(h->worldFromVoxel);
  vol->setPatientOriented(h->patientOriented);
  vol->setScaling(h->scaling);
  return vol;
}

}  // namespace dc::volume
