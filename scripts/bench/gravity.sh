#!/usr/bin/env bash
# scripts/bench/gravity.sh [SWEEP] [ROUNDS] — speed and accuracy of self-gravity on the fiducial
# 75,000-particle A-ring patch (bench_gravity SWEEP = theta | order | bucket | replicas | all, on
# np = 1 and np = 2, 1 thread each), then the scaling of the run defaults (float kernels, bucket
# 48, theta 0.5): 1 rank x 1 thread, 2 ranks x 1 thread, 1 rank x 2 threads, alternating, ROUNDS
# times (default 2), with the speed-ups. SWEEP = scaling runs only the scaling rows.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
sweep=${1:-all}
rounds=${2:-2}
bash scripts/build.sh release > /dev/null
bench=build/release/bin/bench_gravity
if [ "$sweep" != scaling ]; then
  echo "## single core (np = 1, OMP_NUM_THREADS = 1)"
  OMP_NUM_THREADS=1 "$bench" "$sweep"
  echo
  echo "## np = 2 (OMP_NUM_THREADS = 1 per rank)"
  OMP_NUM_THREADS=1 mpirun -np 2 -x OMP_NUM_THREADS "$bench" "$sweep"
  echo
fi

# Runs `bench_gravity scaling` under the given launcher, prints its row labelled $label and
# leaves the ms per force evaluation (column 7) in $ms.
scaling_row() {
  local line
  line=$("$@" "$bench" scaling | grep '^| scaling | [0-9]')
  echo "${line/| scaling |/| $label |}"
  ms=$(echo "$line" | awk -F'|' '{ gsub(/ /, "", $7); print $7 }')
}
echo "## scaling: float kernels, bucket 48, theta 0.5 (the run defaults), $rounds rounds"
echo "| configuration | theta | replicas | bucket | order | ms per force evaluation | particle-particle / particle | particle-cell / particle | rms rel. force error | tree / exchange / walk ms |"
echo "|---|---|---|---|---|---|---|---|---|---|"
ratios=()
for round in $(seq "$rounds"); do
  label="1 rank x 1 thread" scaling_row env OMP_NUM_THREADS=1
  serial=$ms
  label="2 ranks x 1 thread" scaling_row env OMP_NUM_THREADS=1 mpirun -np 2 -x OMP_NUM_THREADS
  ranks=$ms
  label="1 rank x 2 threads" scaling_row env OMP_NUM_THREADS=2
  threads=$ms
  ratios+=("round $round: 2 ranks $(awk -v a="$serial" -v b="$ranks" 'BEGIN { printf "%.2f", a / b }')x, 2 threads $(awk -v a="$serial" -v b="$threads" 'BEGIN { printf "%.2f", a / b }')x")
done
echo
echo "speed-up over 1 rank x 1 thread:"
printf '  %s\n' "${ratios[@]}"
