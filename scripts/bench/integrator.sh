#!/usr/bin/env bash
# scripts/bench/integrator.sh — whole-run throughput of the free-particle Hill integrator:
# 10^6 particles (Perrine 2011 §3.1 random A-ring ICs in a 1294 m x 3236 m patch), STEPS steps of
# dt = 5 s, on 1 and 2 MPI ranks, in one invocation so the ratio is meaningful on a noisy machine.
# Prints particle-steps per second per rank count and the accuracy bought at that dt (epicycle
# phase error per orbit of the leapfrog, 2 pi (Omega dt)^2 / 24, as bench_leapfrog measures).
# The rate is that of the time loop (initial and final output excluded).
# Usage: scripts/bench/integrator.sh [STEPS=200]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
steps=${1:-200}
bash scripts/build.sh release > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dt=5
cat > "$work/million.toml" <<TOML
[patch]
lx = 1294.0
ly = 3236.0
[initial]
surface_density = 500.0
radius = 1.0
density = 500.0
[run]
dt = $dt.0
t_end = $((steps * dt)).0
[output]
log_every = $steps
TOML
exe=build/release/bin/ringpatch
n=$($exe validate "$work/million.toml" | sed -nE 's/.* ([0-9]+) particles$/\1/p')
omega=$($exe validate "$work/million.toml" | sed -nE 's/.*Omega = ([0-9.e+-]+) 1\/s.*/\1/p')
declare -A rate
for np in 1 2; do
  line=$(mpirun -np "$np" "$exe" run "$work/million.toml" --output "$work/np$np" | grep '^done:')
  rate[$np]=$(echo "$line" | sed -E 's/.*: ([0-9.e+]+) particle-steps\/s.*/\1/')
  rm -rf "$work/np$np"
done
awk -v n="$n" -v steps="$steps" -v dt="$dt" -v r1="${rate[1]}" -v r2="${rate[2]}" -v w="$omega" 'BEGIN {
  printf "integrator benchmark: N = %d free particles, %d steps of dt = %g s\n", n, steps, dt
  printf "  np=1: %.3g particle-steps/s\n", r1
  printf "  np=2: %.3g particle-steps/s  (%.2f x np=1)\n", r2, r2 / r1
  printf "  accuracy at this dt: epicycle phase error %.3g rad per orbit (2 pi (Omega dt)^2 / 24)\n",
         8 * atan2(1, 1) * (w * dt)^2 / 24
}'
