#!/usr/bin/env bash
# scripts/bench/late_state.sh — prints the path of the benchmarks' late-run state: checkpoint 57
# (2.85 orbits) of the fiducial 2 x 5 lambda_crit A-ring run with aggregates (18,656 particles,
# 335 bodies), as committed in 5b4b45f; taken out of the history once into build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=$root/build/late_2.85_orbits.h5
if [ ! -s "$out" ]; then
  commit=5b4b45f
  path=$(git -C "$root" ls-tree -r --name-only "$commit" | grep 'checkpoint_00057\.h5$') || {
    echo "late_state.sh: commit $commit is not in this clone (a shallow clone?); pass a state file" >&2
    exit 2
  }
  mkdir -p "$root/build"
  git -C "$root" show "$commit:$path" > "$out.tmp" && mv "$out.tmp" "$out"
fi
echo "$out"
