#!/usr/bin/env bash
# Tests .ci/check-layers on small trees of its own: an upward include (and study/data reaching
# rendering code) must fail naming the file and line; a tree that keeps the layering must pass.
set -euo pipefail
check="$(cd "$(dirname "$0")/.." && pwd)/.ci/check-layers"
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tree"/{volume/base,volume/gl,xray,viewer/gl,study/data,study/run,tests}
touch "$tree"/volume/base/result.h "$tree"/volume/volume.h "$tree"/volume/gl/renderer.h \
      "$tree"/xray/geometry.h "$tree"/viewer/window.h "$tree"/viewer/gl/context.h \
      "$tree"/study/data/store.h "$tree"/study/run/runner.h
printf '#include "volume/base/result.h"\n#include "volume/volume.h"\n' > "$tree"/xray/geometry.cpp
printf '#include "volume/volume.h"\n#include "volume/gl/renderer.h"\n' > "$tree"/viewer/gl/context.cpp
printf '#include <vector>\n#include "volume/base/result.h"\n#include "store.h"\n' \
       > "$tree"/study/data/store.cpp
printf '#include "viewer/window.h"\n#include "study/data/store.h"\n#include "glad/gl.h"\n' \
       > "$tree"/study/run/runner.cpp
printf '#include "study/run/runner.h"\n#include "viewer/gl/context.h"\n' > "$tree"/tests/cli_test.cpp

"$check" "$tree" > "$tree/out" 2>&1 || fail "a correct tree was rejected: $(cat "$tree/out")"

# An upward include: xray reaching into the viewer, on line 2.
printf '#include "volume/volume.h"\n#include "viewer/window.h"\n' > "$tree"/xray/geometry.cpp
if "$check" "$tree" > "$tree/out" 2>&1; then fail "xray including viewer/window.h passed"; fi
grep -q '^xray/geometry.cpp:2: .*"viewer/window.h"' "$tree/out" ||
  fail "the violation is not named: $(cat "$tree/out")"
[ "$(grep -c '^[a-z/_]*\.[a-z]*:[0-9]*:' "$tree/out")" = 1 ] || fail "more than one line named"
printf '#include "volume/volume.h"\n' > "$tree"/xray/geometry.cpp

# A relative include counts as the file it names: volume/ reaching ../xray/.
printf '#include "../xray/geometry.h"\n' > "$tree"/volume/volume.cpp
if "$check" "$tree" > "$tree/out" 2>&1; then fail "volume including ../xray passed"; fi
grep -q '^volume/volume.cpp:1: ' "$tree/out" || fail "relative include not named: $(cat "$tree/out")"
rm "$tree"/volume/volume.cpp

# study/data may not include rendering code, not even the lowest layer above base.
printf '#include "volume/base/result.h"\n\n#include "volume/volume.h"\n' > "$tree"/study/data/store.h
if "$check" "$tree" > "$tree/out" 2>&1; then fail "study/data including volume/volume.h passed"; fi
grep -q '^study/data/store.h:3: .*"volume/volume.h"' "$tree/out" ||
  fail "the study/data violation is not named: $(cat "$tree/out")"
echo "check-layers: all cases behave"
