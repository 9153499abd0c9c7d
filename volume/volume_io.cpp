#include "volume_io.h"

#include <charconv>
#include <filesystem>

#include "phantom.h"
#include "strings.h"

namespace dc {
namespace {

bool parseInt(std::string_view s, std::int64_t& out) {
  auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && p == s.data() + s.size();
}

}  // namespace

std::optional<Result<Volume>> openPhantom(std::string_view source) {
  constexpr std::string_view kPrefix = "phantom:";
  if (!source.starts_with(kPrefix)) return std::nullopt;
  std::string_view rest = source.substr(kPrefix.size());
  std::string_view name = rest.substr(0, rest.find(':'));
  std::string_view size = rest.size() > name.size() ? rest.substr(name.size() + 1) : "128";
  Dims dims{};
  int n = 0;
  std::size_t start = 0;
  while (n < 3 && start <= size.size()) {
    std::size_t end = size.find('x', start);
    if (end == std::string_view::npos) end = size.size();
    if (!parseInt(size.substr(start, end - start), dims[n])) {
      return badInput(source, "phantom size must be N or NXxNYxNZ with integers");
    }
    ++n;
    start = end + 1;
  }
  if (start <= size.size() || (n != 1 && n != 3)) {
    return badInput(source, "phantom size must be N or NXxNYxNZ with integers");
  }
  if (n == 1) dims[1] = dims[2] = dims[0];
  for (auto d : dims) {
    if (d <= 0 || d > 4096) return badInput(source, "phantom dimensions must be in 1..4096");
  }
  if (name == "head") {
    auto ph = makeHeadPhantom(dims);
    if (!ph) return std::unexpected(ph.error());
    return std::move(ph->volume);
  }
  return badInput(source, "unknown phantom \"" + std::string(name) + "\" (expected head)");
}

Result<Volume> openVolume(std::string_view source, const LoadOptions& options) {
  if (auto ph = openPhantom(source)) return std::move(*ph);
  return readVolumeFile(std::string(source), options);
}

Result<Volume> readVolumeFile(const std::string& path, const LoadOptions&) {
  if (!std::filesystem::exists(path)) return badInput(path, "file does not exist");
  return badInput(path, "unrecognised volume format");
}

}  // namespace dc
