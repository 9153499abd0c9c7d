#include "volume/base/result.h"

namespace dc {

std::string Error::str() const {
  std::string s;
  if (!file.empty()) {
    s.append(file);
    if (line > 0) s.append(":").append(std::to_string(line));
    s.append(": ");
  }
  s += message;
  return s;
}

int Error::exitStatus() const {
  return (code == ErrorCode::kBadInput || code == ErrorCode::kBadUsage) ? 2 : 1;
}

std::unexpected<Error> badInput(std::string_view file, std::string_view message, int line) {
  return std::unexpected(
      Error{ErrorCode::kBadInput, std::string(message), std::string(file), line});
}

std::unexpected<Error> badUsage(std::string_view message) {
  return std::unexpected(Error{ErrorCode::kBadUsage, std::string(message), {}, 0});
}

std::unexpected<Error> ioError(std::string_view file, std::string_view message) {
  return std::unexpected(Error{ErrorCode::kIo, std::string(message), std::string(file), 0});
}

std::unexpected<Error> makeError(ErrorCode code, std::string_view message) {
  return std::unexpected(Error{code, std::string(message), {}, 0});
}

}  // namespace dc
