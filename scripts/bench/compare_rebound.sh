#!/usr/bin/env bash
# scripts/bench/compare_rebound.sh — builds ringpatch, makes the benchmark's own virtual
# environment (build/bench-venv: rebound, numpy, h5py; not the project's .venv) and runs
# compare_rebound.py. REBOUND is GPL-3 and is only installed here, never vendored.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bash scripts/build.sh release > /dev/null
if ! build/bench-venv/bin/python -c "import rebound, numpy, h5py" 2> /dev/null; then
  python3 -m venv build/bench-venv
  build/bench-venv/bin/pip install -q rebound numpy h5py
fi
build/bench-venv/bin/python scripts/bench/compare_rebound.py "$@"
