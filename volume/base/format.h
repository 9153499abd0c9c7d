// printf-style formatting into std::string (GCC 12's libstdc++ has no <format>).
#pragma once

#include <string>

namespace dc {

[[nodiscard]] std::string strf(const char* fmt, ...) __attribute__((format(printf, 1, 2)));

}  // namespace dc
