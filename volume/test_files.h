// Helpers for the reader tests: a fresh temporary folder and files written from bytes/text.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include <zlib.h>

namespace dc::volume::testing {

inline std::filesystem::path freshDir(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("depthcue_io_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void writeFile(const std::filesystem::path& p, std::string_view bytes) {
  std::ofstream f(p, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// gzip of `data` at zlib `level` (0: stored blocks, whose size grows byte for byte with the data).
inline std::string gzipped(std::string_view data, int level = 6) {
  z_stream z{};
  deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::string out(deflateBound(&z, data.size()) + 64, '\0');
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

// n 16-bit values v(i) = i * step, as bytes in the given order.
inline std::string shorts(int n, int step, bool bigEndian) {
  std::string s;
  for (int i = 0; i < n; ++i) {
    const auto v = static_cast<std::uint16_t>(i * step);
    const char hi = static_cast<char>(v >> 8), lo = static_cast<char>(v & 0xff);
    s += bigEndian ? std::string{hi, lo} : std::string{lo, hi};
  }
  return s;
}

}  // namespace dc::volume::testing
