#!/usr/bin/env bash
# scripts/bench/collisions.sh — speed of the collision module on the fiducial A-ring patch
# (tests/benchmarks/bench_collisions.cpp): time-step, search-margin and patch-size sweeps on 1 and
# 2 ranks. Prints ms/step and particle-steps/s of the module and of the whole step, collisions,
# candidate pairs, ghosts, re-done drifts and the overlap census (the accuracy bought).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
bash scripts/build.sh release > /dev/null
bench=build/release/bin/bench_collisions
for sweep in dt margin size moonlet; do
  "$bench" --sweep "$sweep" --steps "${STEPS:-10}"
  mpirun -np 2 "$bench" --sweep "$sweep" --steps "${STEPS:-10}"
done
