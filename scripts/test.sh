#!/usr/bin/env bash
# scripts/test.sh — the whole default test suite, as CI runs it:
#   setup if needed; clang-format check; Release build (warnings are errors); ctest with labels
#   unit, physics, mpi, regression (not `validation`); the Python tests; the unit and physics
#   tests again under AddressSanitizer + UndefinedBehaviorSanitizer (skip with RINGPATCH_SKIP_ASAN=1).
# Exits non-zero on any failure.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
status=0
step() { echo; echo "=== $*"; }

step "setup"
bash scripts/setup.sh || exit 1

step "clang-format"
if git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror 2> format.log; then
  echo "all C++ sources formatted"
else
  head -20 format.log
  echo "run: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i"
  status=1
fi
rm -f format.log

step "build (release, warnings are errors)"
bash scripts/build.sh release || exit 1

step "ctest: unit, physics, mpi, regression"
ctest --test-dir build/release -L 'unit|physics|mpi|regression' -LE validation -j 2 --output-on-failure || status=1

step "python tests"
RINGPATCH_EXE="$root/build/release/bin/ringpatch" .venv/bin/python -m pytest -q scripts/python/tests || status=1

if [ "${RINGPATCH_SKIP_ASAN:-0}" != 1 ]; then
  step "unit and physics tests under ASan + UBSan"
  # Open MPI's own allocations are not ours to judge: leak checking off, everything else on.
  if bash scripts/build.sh asan; then
    ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
      ctest --test-dir build/asan -L 'unit|physics' -j 2 --output-on-failure || status=1
  else
    status=1
  fi
fi

echo
if [ "$status" = 0 ]; then echo "test.sh: all suites passed"; else echo "test.sh: FAILURES (see above)"; fi
exit "$status"
