#include "volume/base/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "volume/base/format.h"

namespace dc {
namespace {

constexpr const char* kNotRegular = "is not a regular file (a device, FIFO or socket)";

}  // namespace

Result<std::uint64_t> fileSize(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return badInput(path, "file does not exist");
  if (std::filesystem::is_directory(st)) return badInput(path, "is a folder, not a file");
  // A device (/dev/zero), FIFO or socket has no size to check and may never end or block.
  if (!std::filesystem::is_regular_file(st)) return badInput(path, kNotRegular);
  const auto n = std::filesystem::file_size(path, ec);
  if (ec) return ioError(path, "cannot read the file size: " + ec.message());
  return static_cast<std::uint64_t>(n);
}

Result<InputFile> openInputFile(const std::string& path) {
  if (auto size = fileSize(path); !size) return std::unexpected(size.error());
  // Non-blocking, so that a FIFO put in the file's place after the check cannot hold the open.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return ioError(path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return badInput(path, kNotRegular);
  }
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    ::close(fd);
    return ioError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  InputFile f(::fdopen(fd, "rb"));
  if (!f) {
    ::close(fd);
    return ioError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  return f;
}

Result<std::string> readTextFile(const std::string& path, std::uint64_t maxBytes) {
  auto size = fileSize(path);
  if (!size) return std::unexpected(size.error());
  if (*size > maxBytes) {
    return badInput(path, strf("is %llu bytes, more than the %llu this kind of file may hold",
                               (unsigned long long)*size, (unsigned long long)maxBytes));
  }
  auto f = openInputFile(path);
  if (!f) return std::unexpected(f.error());
  std::string text(*size, '\0');
  const std::size_t n = std::fread(text.data(), 1, text.size(), f->get());
  if (n < text.size() && std::ferror(f->get()))
    return ioError(path, std::string("read failed: ") + std::strerror(errno));
  // A file that shrank while being read is read as it now is.
  text.resize(n);
  return text;
}

}  // namespace dc
