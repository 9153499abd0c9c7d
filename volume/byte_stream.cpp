#include "volume/byte_stream.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <limits>
#include <utility>
#include <vector>

#include <zlib.h>

#include "volume/base/format.h"
#include "volume/base/progress.h"

namespace dc::volume {

namespace {
// Reads of 4 or more MiB go in pieces with a progress line, of at least a MiB each and at most
// kProgressSteps of them.
constexpr std::size_t kProgressChunk = std::size_t{1} << 20;
constexpr std::size_t kProgressSteps = 20;
}  // namespace

Endian nativeEndian() {
  return std::endian::native == std::endian::little ? Endian::kLittle : Endian::kBig;
}

void toNativeEndian(std::span<std::byte> bytes, std::size_t width, Endian from) {
  if (from != nativeEndian()) reverseBytes(bytes, width);
}

void reverseBytes(std::span<std::byte> bytes, std::size_t width) {
  if (width < 2) return;
  std::byte* p = bytes.data();
  const std::size_t n = bytes.size() / width;
  if (width == 2) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      v = __builtin_bswap16(v);
      std::memcpy(p + 2 * i, &v, 2);
    }
  } else if (width == 4) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint32_t v;
      std::memcpy(&v, p + 4 * i, 4);
      v = __builtin_bswap32(v);
      std::memcpy(p + 4 * i, &v, 4);
    }
  } else {
    for (std::size_t i = 0; i < n; ++i) std::reverse(p + width * i, p + width * (i + 1));
  }
}

std::uint64_t maxInflatedBytes(std::uint64_t compressed) {
  constexpr std::uint64_t kRatio = 1032;
  if (compressed > std::numeric_limits<std::uint64_t>::max() / kRatio - 1) {
    return std::numeric_limits<std::uint64_t>::max();
  }
  return compressed * kRatio + 1024;
}

Result<std::string> readFileHead(const std::string& path, std::uint64_t maxBytes) {
  auto size = fileSize(path);
  if (!size) return std::unexpected(size.error());
  auto stream = ByteStream::open(path, Encoding::kRaw);
  if (!stream) return std::unexpected(stream.error());
  std::string head(std::min(*size, maxBytes), '\0');
  auto got = stream->readSome(std::as_writable_bytes(std::span(head)));
  if (!got) return std::unexpected(got.error());
  head.resize(*got);
  return head;
}

Result<std::string> resolveDataFile(const std::string& headerPath, const std::string& name,
                                    const std::string& what) {
  const std::filesystem::path p(name);
  const std::string data =
      p.is_absolute() ? p.string() : (std::filesystem::path(headerPath).parent_path() / p).string();
  std::error_code ec;
  const auto st = std::filesystem::status(data, ec);
  if (ec || !std::filesystem::exists(st))
    return badInput(headerPath, what + " " + name + " does not exist");
  if (!std::filesystem::is_regular_file(st))
    return badInput(headerPath, what + " " + name +
                                    " is not a regular file (a folder, device, FIFO or socket)");
  return data;
}

struct ByteStream::Inflater {
  z_stream z{};
  std::vector<unsigned char> in = std::vector<unsigned char>(256 * 1024);
  bool fileDone = false;
  bool streamDone = false;
  Inflater() { inflateInit2(&z, 15 + 32); }  // 15 + 32: accept gzip and zlib headers
  ~Inflater() { inflateEnd(&z); }
};

ByteStream::ByteStream(ByteStream&& o) noexcept
    : path_(std::move(o.path_)),
      file_(std::exchange(o.file_, nullptr)),
      inflater_(std::move(o.inflater_)),
      position_(o.position_) {}

ByteStream& ByteStream::operator=(ByteStream&& o) noexcept {
  if (this != &o) {
    if (file_) std::fclose(file_);
    path_ = std::move(o.path_);
    file_ = std::exchange(o.file_, nullptr);
    inflater_ = std::move(o.inflater_);
    position_ = o.position_;
  }
  return *this;
}

ByteStream::~ByteStream() {
  if (file_) std::fclose(file_);
}

Result<ByteStream> ByteStream::open(const std::string& path, Encoding encoding,
                                    std::uint64_t offset) {
  auto size = fileSize(path);
  if (!size) return std::unexpected(size.error());
  ByteStream s;
  s.path_ = path;
  auto file = openInputFile(path);
  if (!file) return std::unexpected(file.error());
  s.file_ = file->release();
  if (offset > *size) {
    return badInput(path, strf("data should start at byte %llu but the file has only %llu",
                               (unsigned long long)offset, (unsigned long long)*size));
  }
  if (offset > 0 && fseeko(s.file_, static_cast<off_t>(offset), SEEK_SET) != 0) {
    return ioError(path, "cannot seek to the data");
  }
  if (encoding == Encoding::kGzip) s.inflater_ = std::make_unique<Inflater>();
  return s;
}

Result<std::size_t> ByteStream::readPlain(std::span<std::byte> dst) {
  const std::size_t n = std::fread(dst.data(), 1, dst.size(), file_);
  if (n < dst.size() && std::ferror(file_)) {
    return ioError(path_, std::string("read failed: ") + std::strerror(errno));
  }
  return n;
}

Result<std::size_t> ByteStream::readInflated(std::span<std::byte> dst) {
  Inflater& f = *inflater_;
  std::size_t done = 0;
  // Refills the input buffer; a full buffer leaves fileDone false even when it held the last
  // bytes (compressed data of an exact multiple of the buffer size), which the next read finds.
  auto refill = [&]() -> Result<void> {
    const std::size_t n = std::fread(f.in.data(), 1, f.in.size(), file_);
    if (n < f.in.size()) {
      if (std::ferror(file_)) return ioError(path_, "read failed");
      f.fileDone = true;
    }
    f.z.next_in = f.in.data();
    f.z.avail_in = static_cast<uInt>(n);
    return {};
  };
  while (done < dst.size() && !f.streamDone) {
    if (f.z.avail_in == 0 && !f.fileDone) {
      if (auto r = refill(); !r) return std::unexpected(r.error());
    }
    const std::size_t want = std::min<std::size_t>(dst.size() - done, 1u << 30);
    f.z.next_out = reinterpret_cast<Bytef*>(dst.data() + done);
    f.z.avail_out = static_cast<uInt>(want);
    const int rc = inflate(&f.z, Z_NO_FLUSH);
    done += want - f.z.avail_out;
    if (rc == Z_STREAM_END) {
      // A further gzip member (concatenated files) continues the data; the member may have
      // ended exactly at the end of the buffer, so look for more input before deciding.
      if (f.z.avail_in == 0 && !f.fileDone) {
        if (auto r = refill(); !r) return std::unexpected(r.error());
      }
      if (f.z.avail_in == 0 && f.fileDone) {
        f.streamDone = true;
      } else if (inflateReset(&f.z) != Z_OK) {
        return badInput(path_, "corrupt gzip data");
      }
    } else if (rc == Z_BUF_ERROR && f.z.avail_in == 0 && f.fileDone) {
      return badInput(path_, "gzip data end in the middle of the stream (truncated)");
    } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
      return badInput(path_, std::string("corrupt gzip data: ") + (f.z.msg ? f.z.msg : "error"));
    }
  }
  return done;
}

Result<std::size_t> ByteStream::readSome(std::span<std::byte> dst) {
  auto n = inflater_ ? readInflated(dst) : readPlain(dst);
  if (n) position_ += *n;
  return n;
}

Result<void> ByteStream::readExact(std::span<std::byte> dst, std::string_view what) {
  const std::uint64_t start = position_;
  Result<std::size_t> n = 0;
  if (dst.size() < kProgressChunk * 4) {
    n = readSome(dst);
  } else {
    // Large reads (a big CT, inflated from gzip) go in pieces with a progress line once the
    // read has taken a second: "read CT.nii.gz: 6/20 (12 of 40 MiB) (1.2 s, about 2.8 s left)".
    // At most kProgressSteps steps (lines, off a terminal) of at least kProgressChunk each.
    const std::size_t piece =
        std::max(kProgressChunk, (dst.size() + kProgressSteps - 1) / kProgressSteps);
    const std::size_t pieces = (dst.size() + piece - 1) / piece;
    Progress progress("read " + std::filesystem::path(path_).filename().string(),
                      static_cast<int>(pieces), loadProgress());
    progress.showAfter(1.0);
    std::size_t got = 0;
    for (std::size_t c = 0; c < pieces; ++c) {
      const std::size_t want = std::min(piece, dst.size() - got);
      auto part = readSome(dst.subspan(got, want));
      if (!part) return std::unexpected(part.error());
      got += *part;
      if (*part < want) break;
      progress.step(strf("(%zu of %zu MiB)", got >> 20, dst.size() >> 20));
    }
    n = got;
  }
  if (!n) return std::unexpected(n.error());
  if (*n < dst.size()) {
    return badInput(path_, strf("truncated: %.*s needs %llu bytes from byte %llu but only %llu "
                                "are there",
                                (int)what.size(), what.data(), (unsigned long long)dst.size(),
                                (unsigned long long)start, (unsigned long long)*n));
  }
  return {};
}

Result<void> ByteStream::skip(std::uint64_t n, std::string_view what) {
  std::byte buf[64 * 1024];
  while (n > 0) {
    const std::size_t want = std::min<std::uint64_t>(n, sizeof buf);
    auto r = readExact(std::span(buf, want), what);
    if (!r) return r;
    n -= want;
  }
  return {};
}

Result<void> ByteStream::expectEnd() {
  std::byte extra[4096];
  std::uint64_t more = 0;
  for (;;) {
    auto n = readSome(extra);
    if (!n) return std::unexpected(n.error());
    if (*n == 0) break;
    more += *n;
    if (more > (64u << 20)) break;  // enough to say it is wrong; do not read gigabytes
  }
  if (more > 0) {
    return badInput(path_, strf("%s%llu bytes more data than the header describes",
                                more > (64u << 20) ? "over " : "", (unsigned long long)more));
  }
  return {};
}

Result<void> checkDataSize(const std::string& path, std::uint64_t offset, Encoding encoding,
                           std::uint64_t bytes) {
  auto size = fileSize(path);
  if (!size) return std::unexpected(size.error());
  const std::uint64_t have = *size > offset ? *size - offset : 0;
  if (encoding == Encoding::kRaw && have != bytes) {
    return badInput(path, strf("%s: the header describes %llu bytes of data after byte %llu, "
                               "the file holds %llu",
                               have < bytes ? "truncated" : "size disagrees with the header",
                               (unsigned long long)bytes, (unsigned long long)offset,
                               (unsigned long long)have));
  }
  if (encoding == Encoding::kGzip && bytes > maxInflatedBytes(have)) {
    return badInput(path, strf("%llu bytes of gzip data cannot hold the %llu bytes the header "
                               "describes",
                               (unsigned long long)have, (unsigned long long)bytes));
  }
  return {};
}

Result<void> readVoxelData(const std::string& path, std::uint64_t offset, Encoding encoding,
                           Endian endian, std::size_t width, std::span<std::byte> dst) {
  auto s = ByteStream::open(path, encoding, offset);
  if (!s) return std::unexpected(s.error());
  auto r = s->readExact(dst, "voxel data");
  if (!r) return r;
  r = s->expectEnd();
  if (!r) return r;
  toNativeEndian(dst, width, endian);
  return {};
}

}  // namespace dc::volume
