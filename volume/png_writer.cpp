#include "volume/png_writer.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <zlib.h>

namespace dc::volume {
namespace {

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<std::uint8_t>(v >> shift));
}

void appendChunk(std::vector<std::uint8_t>& out, const char (&type)[5], const std::uint8_t* data,
                 std::size_t size) {
  putU32(out, static_cast<std::uint32_t>(size));
  const std::size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + start, static_cast<uInt>(size + 4));
  putU32(out, static_cast<std::uint32_t>(crc));
}

// float -> integer as OpenImageIO converts: scale, round half away from zero, clamp.
std::uint32_t quantise(float v, float maxValue) {
  if (!(v > 0.0f)) return 0;  // NaN and negatives
  return static_cast<std::uint32_t>(std::min(v, 1.0f) * maxValue + 0.5f);
}

int paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

// Filters one row (PNG filter types 0-4) and keeps the one with the smallest sum of absolute
// signed bytes, libpng's heuristic.
void filterRow(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n, int bpp,
               std::vector<std::uint8_t>& out) {
  std::array<std::vector<std::uint8_t>, 5> cand;
  std::size_t best = 0;
  long long bestCost = -1;
  for (int f = 0; f < 5; ++f) {
    std::vector<std::uint8_t>& c = cand[f];
    c.resize(n + 1);
    c[0] = static_cast<std::uint8_t>(f);
    long long cost = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int a = i >= static_cast<std::size_t>(bpp) ? row[i - bpp] : 0;
      const int b = prev != nullptr ? prev[i] : 0;
      const int cc = prev != nullptr && i >= static_cast<std::size_t>(bpp) ? prev[i - bpp] : 0;
      const int pred = f == 0   ? 0
                       : f == 1 ? a
                       : f == 2 ? b
                       : f == 3 ? (a + b) / 2
                                : paeth(a, b, cc);
      const auto v = static_cast<std::uint8_t>(row[i] - pred);
      c[i + 1] = v;
      cost += v < 128 ? v : 256 - v;
    }
    if (bestCost < 0 || cost < bestCost) {
      bestCost = cost;
      best = static_cast<std::size_t>(f);
    }
  }
  out.insert(out.end(), cand[best].begin(), cand[best].end());
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

}  // namespace

Result<void> writePng(const std::string& path, const Image& image, int bits) {
  if (image.channels < 1 || image.channels > 4 || (bits != 8 && bits != 16))
    return badUsage(path + ": PNG holds 1 to 4 channels of 8 or 16 bits");
  const int bytesPerSample = bits / 8;
  const int bpp = image.channels * bytesPerSample;
  const std::size_t rowBytes = static_cast<std::size_t>(image.width) * bpp;
  const float maxValue = bits == 16 ? 65535.0f : 255.0f;

  std::vector<std::uint8_t> filtered;
  filtered.reserve((rowBytes + 1) * image.height);
  std::vector<std::uint8_t> row(rowBytes), prev(rowBytes);
  for (int y = 0; y < image.height; ++y) {
    const float* src =
        image.pixels.data() + static_cast<std::size_t>(y) * image.width * image.channels;
    for (int x = 0; x < image.width; ++x) {
      const std::size_t first = static_cast<std::size_t>(x) * image.channels;
      std::array<std::uint32_t, 4> q{};
      for (int c = 0; c < image.channels; ++c) q[c] = quantise(src[first + c], maxValue);
      // Our pixels carry associated (premultiplied) alpha, PNG's are straight: divide by
      // alpha on the integers, as OpenImageIO does.
      if (const int a = image.channels - 1;
          (image.channels == 2 || image.channels == 4) && q[a] != 0) {
        const auto levels = static_cast<std::uint32_t>(maxValue);
        for (int c = 0; c < a; ++c) q[c] = std::min(levels, q[c] * levels / q[a]);
      }
      for (int c = 0; c < image.channels; ++c) {
        const std::size_t i = first + c;
        if (bits == 16) {
          row[2 * i] = static_cast<std::uint8_t>(q[c] >> 8);
          row[2 * i + 1] = static_cast<std::uint8_t>(q[c] & 0xff);
        } else {
          row[i] = static_cast<std::uint8_t>(q[c]);
        }
      }
    }
    filterRow(row.data(), y > 0 ? prev.data() : nullptr, rowBytes, bpp, filtered);
    std::swap(row, prev);
  }

  uLongf packedSize = compressBound(static_cast<uLong>(filtered.size()));
  std::vector<std::uint8_t> packed(packedSize);
  if (compress2(packed.data(), &packedSize, filtered.data(), static_cast<uLong>(filtered.size()),
                Z_DEFAULT_COMPRESSION) != Z_OK) {
    return makeError(ErrorCode::kInternal, path + ": zlib could not compress the image");
  }
  packed.resize(packedSize);

  static constexpr std::uint8_t kSignature[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  static constexpr std::uint8_t kColourType[] = {0, 0, 4, 2, 6};
  std::vector<std::uint8_t> file(std::begin(kSignature), std::end(kSignature));
  std::vector<std::uint8_t> header;
  putU32(header, static_cast<std::uint32_t>(image.width));
  putU32(header, static_cast<std::uint32_t>(image.height));
  header.insert(header.end(),
                {static_cast<std::uint8_t>(bits), kColourType[image.channels], 0, 0, 0});
  appendChunk(file, "IHDR", header.data(), header.size());
  constexpr std::size_t kMaxChunk = std::size_t{1} << 20;
  for (std::size_t at = 0; at < packed.size(); at += kMaxChunk)
    appendChunk(file, "IDAT", packed.data() + at, std::min(kMaxChunk, packed.size() - at));
  appendChunk(file, "IEND", nullptr, 0);

  std::unique_ptr<std::FILE, FileCloser> out(std::fopen(path.c_str(), "wb"));
  if (!out) return ioError(path, std::string("cannot write image: ") + std::strerror(errno));
  if (std::fwrite(file.data(), 1, file.size(), out.get()) != file.size())
    return ioError(path, "cannot write image: write failed (disk full?)");
  if (std::fclose(out.release()) != 0) return ioError(path, "cannot finish image: close failed");
  return {};
}

}  // namespace dc::volume
