// Reading a volume file's bytes straight into their destination: plain or gzip/zlib streams,
// byte swapping in place. No intermediate copy of the voxel data is ever made.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "volume/base/input_file.h"  // fileSize, readTextFile: every reader's checked open
#include "volume/base/result.h"

namespace dc::volume {

enum class Endian : std::uint8_t { kLittle, kBig };
enum class Encoding : std::uint8_t { kRaw, kGzip };  // kGzip inflates gzip or zlib streams

[[nodiscard]] Endian nativeEndian();
// Reverses each `width`-byte word of `bytes`.
void reverseBytes(std::span<std::byte> bytes, std::size_t width);
// Reverses each `width`-byte word of `bytes` when `from` is not the machine's order.
void toNativeEndian(std::span<std::byte> bytes, std::size_t width, Endian from);

// Deflate expands at most ~1032:1; a header asking for more than this from `compressed`
// bytes is wrong, and we say so before allocating.
[[nodiscard]] std::uint64_t maxInflatedBytes(std::uint64_t compressed);

// The first min(file size, maxBytes) bytes of a file: where a text header (NRRD, MetaImage)
// is looked for before its end is known.
[[nodiscard]] Result<std::string> readFileHead(const std::string& path, std::uint64_t maxBytes);
// The data file a header names: absolute, or relative to the header's folder. `what` names the
// header's field in the error when no such file exists.
[[nodiscard]] Result<std::string> resolveDataFile(const std::string& headerPath,
                                                  const std::string& name, const std::string& what);

// A forward-only reader of one file; with kGzip it inflates as it goes.
class ByteStream {
 public:
  ByteStream(ByteStream&&) noexcept;
  ByteStream& operator=(ByteStream&&) noexcept;
  ~ByteStream();

  // Opens path at byte `offset` of the file; the error names the file.
  [[nodiscard]] static Result<ByteStream> open(const std::string& path, Encoding encoding,
                                               std::uint64_t offset = 0);

  // Fills dst completely or fails with "truncated" (plain) / "corrupt or truncated gzip".
  // `what` names the part being read in the message ("voxel data", "header").
  [[nodiscard]] Result<void> readExact(std::span<std::byte> dst, std::string_view what);
  // Reads up to dst.size() bytes; returns how many (0 at the end).
  [[nodiscard]] Result<std::size_t> readSome(std::span<std::byte> dst);
  [[nodiscard]] Result<void> skip(std::uint64_t n, std::string_view what);
  // Fails when data remain: the file holds more than its header describes.
  [[nodiscard]] Result<void> expectEnd();

  [[nodiscard]] std::uint64_t position() const { return position_; }  // decoded bytes read
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  struct Inflater;
  ByteStream() = default;
  Result<std::size_t> readPlain(std::span<std::byte> dst);
  Result<std::size_t> readInflated(std::span<std::byte> dst);

  std::string path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<Inflater> inflater_;
  std::uint64_t position_ = 0;
};

// Before allocating: fails unless the file can hold `bytes` of data from `offset` (plain: the
// sizes must agree exactly; gzip: within deflate's largest expansion ratio).
[[nodiscard]] Result<void> checkDataSize(const std::string& path, std::uint64_t offset,
                                         Encoding encoding, std::uint64_t bytes);

// Reads `dst.size()` bytes of voxel data from path at `offset` with `encoding`, requiring
// that the data end exactly where the file (or the gzip stream) ends, and swaps to native
// order. `width` is the bytes per voxel.
[[nodiscard]] Result<void> readVoxelData(const std::string& path, std::uint64_t offset,
                                         Encoding encoding, Endian endian, std::size_t width,
                                         std::span<std::byte> dst);

}  // namespace dc::volume
