#!/usr/bin/env bash
# scripts/format.sh — apply .clang-format to every tracked C++ file (test.sh checks it).
set -euo pipefail
cd "$(dirname "$0")/.."
git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' | xargs clang-format -i
