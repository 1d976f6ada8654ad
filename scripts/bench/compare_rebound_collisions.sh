#!/usr/bin/env bash
# scripts/bench/compare_rebound_collisions.sh — builds ringpatch, makes the benchmark's own virtual
# environment (build/bench-venv: rebound, numpy, h5py; not the project's .venv) and runs
# compare_rebound_collisions.py with the given arguments. REBOUND is GPL-3 and is only installed
# here, never vendored.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
log=$(mktemp)
if ! bash scripts/build.sh release > "$log" 2>&1; then
  tail -n 30 "$log" >&2
  echo "compare_rebound_collisions.sh: the release build failed (log: $log)" >&2
  exit 1
fi
rm -f "$log"
if ! build/bench-venv/bin/python -c "import rebound, numpy, h5py" 2> /dev/null; then
  python3 -m venv build/bench-venv
  build/bench-venv/bin/pip install -q rebound numpy h5py
fi
build/bench-venv/bin/python scripts/bench/compare_rebound_collisions.py "$@"
