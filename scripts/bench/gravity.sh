#!/usr/bin/env bash
# scripts/bench/gravity.sh [SWEEP] — speed and accuracy of self-gravity on the fiducial 75,000-
# particle A-ring patch: time per force evaluation, interactions per particle and rms force error
# against direct summation, for theta, multipole order, bucket size and replicas (SWEEP = theta |
# order | bucket | replicas | all, default all). Runs single-core (1 rank, 1 thread) and np = 2
# (1 thread each) in one invocation, so the ratio is meaningful on a noisy machine.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sweep=${1:-all}
bash scripts/build.sh release > /dev/null
echo "## single core (np = 1, OMP_NUM_THREADS = 1)"
OMP_NUM_THREADS=1 build/release/bin/bench_gravity "$sweep"
echo
echo "## np = 2 (OMP_NUM_THREADS = 1 per rank)"
OMP_NUM_THREADS=1 mpirun -np 2 -x OMP_NUM_THREADS build/release/bin/bench_gravity "$sweep"
echo
echo "## np = 1 with 2 OpenMP threads"
OMP_NUM_THREADS=2 build/release/bin/bench_gravity theta
