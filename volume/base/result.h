// One error type for everything a user or the environment can cause.
#pragma once

#include <expected>
#include <string>
#include <string_view>

namespace dc {

// Whose fault it is decides the exit status: input and usage errors exit 2, the rest 1.
enum class ErrorCode {
  kBadInput,  // a file or value the user gave is malformed or out of range
  kBadUsage,  // the command line is wrong
  kIo,        // the environment: a file cannot be opened, written, a disk is full
  kGl,        // no GL context, missing extension, no stereo framebuffer
  kDatabase,  // SQLite refused
  kInternal,  // a bug or an unexpected library failure
};

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;  // one sentence, no trailing newline
  std::string file;     // input file, when there is one
  int line = 0;         // 1-based line in that file, 0 when not applicable

  // "file:line: message" (or "file: message", or just the message).
  [[nodiscard]] std::string str() const;
  [[nodiscard]] int exitStatus() const;
};

template <class T>
using Result = std::expected<T, Error>;

// Shorthands that read well at the call site: return badInput(path, "truncated data");
[[nodiscard]] std::unexpected<Error> badInput(std::string_view file, std::string_view message,
                                              int line = 0);
[[nodiscard]] std::unexpected<Error> badUsage(std::string_view message);
[[nodiscard]] std::unexpected<Error> ioError(std::string_view file, std::string_view message);
[[nodiscard]] std::unexpected<Error> makeError(ErrorCode code, std::string_view message);

}  // namespace dc
