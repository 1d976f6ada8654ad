#!/usr/bin/env bash
# scripts/build.sh [PRESET] — configure and build with a CMake preset (default: release).
# Warnings are errors here (RINGPATCH_WERROR=ON), as in CI.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
preset=${1:-release}
cd "$root"
RINGPATCH_WERROR=${RINGPATCH_WERROR:-ON} cmake --preset "$preset" > "build-$preset.configure.log" 2>&1 ||
  { cat "build-$preset.configure.log"; exit 1; }
rm -f "build-$preset.configure.log"
cmake --build --preset "$preset" -j "$(nproc)"
