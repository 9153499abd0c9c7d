#include "volume/gzip_writer.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <zlib.h>

namespace dc::volume {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

Result<void> writeAll(std::FILE* f, const std::string& path, const void* p, std::size_t n) {
  if (n > 0 && std::fwrite(p, 1, n, f) != n) {
    return ioError(path, std::string("write failed: ") + std::strerror(errno));
  }
  return {};
}

Result<void> writeGzip(std::FILE* f, const std::string& path, std::span<const std::byte> data) {
  z_stream z{};
  if (deflateInit2(&z, 3, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) {
    return makeError(ErrorCode::kInternal, "zlib deflateInit2 failed");
  }
  std::vector<unsigned char> out(256 * 1024);
  std::size_t pos = 0;
  Result<void> r;
  int rc = Z_OK;
  while (r && rc != Z_STREAM_END) {
    const std::size_t chunk = std::min<std::size_t>(data.size() - pos, 1u << 20);
    z.next_in = reinterpret_cast<Bytef*>(const_cast<std::byte*>(data.data() + pos));
    z.avail_in = static_cast<uInt>(chunk);
    pos += chunk;
    const int flush = pos == data.size() ? Z_FINISH : Z_NO_FLUSH;
    do {
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      rc = deflate(&z, flush);
      r = writeAll(f, path, out.data(), out.size() - z.avail_out);
    } while (r && z.avail_out == 0);
  }
  deflateEnd(&z);
  return r;
}

}  // namespace

Result<void> writeVolumeBytes(const std::string& path, std::string_view header,
                              std::span<const std::byte> data, bool compress) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "wb"));
  if (!f) return ioError(path, std::string("cannot create: ") + std::strerror(errno));
  auto r = writeAll(f.get(), path, header.data(), header.size());
  if (r)
    r = compress ? writeGzip(f.get(), path, data)
                 : writeAll(f.get(), path, data.data(), data.size());
  if (!r) return r;
  if (std::fclose(f.release()) != 0) {
    return ioError(path, std::string("write failed: ") + std::strerror(errno));
  }
  return {};
}

}  // namespace dc::volume
