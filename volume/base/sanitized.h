// Whether this build runs under AddressSanitizer (the sanitizer preset, with UBSan), where
// unoptimised, instrumented code runs 10–20× slower. Tests that sweep many like cases check a
// spread-out subset there that still runs every code path; the release tests sweep them all.
#pragma once

namespace dc {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

}  // namespace dc
