#!/usr/bin/env bash
# scripts/demo.sh — a first look at ringpatch: setup if needed, Release build, then a small
# Saturn A-ring patch (params/demo.toml) on 2 MPI ranks with snapshots in out/demo/ and a
# face-on picture of the last one (out/demo/face_on.png).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bash scripts/setup.sh
bash scripts/build.sh release > build-release.log 2>&1 || { tail -40 build-release.log; exit 1; }
rm -f build-release.log
echo "demo: built build/release/bin/ringpatch"
rm -rf out/demo
mpirun -np 2 build/release/bin/ringpatch run params/demo.toml --output out/demo
last=$(ls out/demo/snapshot_*.h5 | sort | tail -1)
.venv/bin/python -m ringpatch face-on "$last" out/demo/face_on.png
.venv/bin/python -m ringpatch summary out/demo | tail -3
echo "demo: $(ls out/demo/snapshot_*.h5 | wc -l) snapshots in out/demo/, picture of the last one: out/demo/face_on.png"
echo "demo: open out/demo/snapshots.xmf in ParaView, or see docs/notebooks/quickstart.ipynb"
