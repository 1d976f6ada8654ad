#!/usr/bin/env bash
# scripts/demo.sh — a first look at ringpatch: setup if needed, Release build, then a small Saturn
# A-ring patch with self-gravity, collisions and cohesive aggregates (params/demo.toml), its
# analysis (out/demo/analysis.csv), the population of its last snapshot and a face-on picture of
# it (out/demo/face_on.png).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bash scripts/setup.sh
bash scripts/build.sh release > build-release.log 2>&1 || { tail -40 build-release.log; exit 1; }
rm -f build-release.log
echo "demo: built build/release/bin/ringpatch"
rm -rf out/demo
# One rank with two OpenMP threads: gravity, most of the step, is threaded, while with aggregates
# every MPI rank repeats the collision drift, so on 2 cores this beats mpirun -np 2 (measured).
OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} build/release/bin/ringpatch run params/demo.toml --output out/demo
build/release/bin/ringpatch analyze out/demo/snapshot_*.h5 --out out/demo/analysis.csv
last=$(ls out/demo/snapshot_*.h5 | sort | tail -1)
.venv/bin/python -m ringpatch face-on "$last" out/demo/face_on.png
echo "demo: $(ls out/demo/snapshot_*.h5 | wc -l) snapshots in out/demo/ (ParaView: out/demo/snapshots.xmf;" \
  "Python: docs/notebooks/quickstart.ipynb)"
# The population per snapshot, from analyze's table (columns found by name; docs/analysis_tables.md).
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i
                   print "demo:   orbits   free %  aggregates  R_max (m)"; next }
         { printf "demo: %8.3f %8.1f %11d %10.2f\n", $col["orbits"], $col["free_percent"],
                  $col["n_aggregates"], $col["r_max"]
           line = sprintf("demo: population at %.2f orbits: %.1f%% free, %d aggregates, R_max = %.2f m",
                          $col["orbits"], $col["free_percent"], $col["n_aggregates"], $col["r_max"]) }
         END { print line }' out/demo/analysis.csv
echo "demo: picture of the last snapshot: out/demo/face_on.png"
