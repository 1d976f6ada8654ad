#!/usr/bin/env bash
# scripts/bench/aggregates.sh STATE.h5 [STEPS] — what the aggregate knobs cost and buy, on the
# fiducial A-ring scene (params/a_ring_aggregates.toml) continued from an evolved state with
# aggregates (a snapshot or checkpoint of scripts/validation/aggregates.sh), STEPS steps each (200):
#   aggregates off / on            whole-step particle-steps per second (the machinery's cost);
#   prediction quadratic / quartic and refine_contacts on / off: ms/step of the collision module,
#     merges, contact revisions, missed predictions, mean overlaps (census of the progress line)
#     and frozen overlaps inside aggregates at the end (the accuracy bought);
#   rotation_tolerance 1e-6 .. 1e-12: ms/step of the aggregate hooks.
# One run after the other on the same machine: compare rows as ratios. ROWS=REGEX runs only the
# rows whose label matches (ROWS='aggregates o' for the machinery's cost alone).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
state=${1:?usage: scripts/bench/aggregates.sh STATE.h5 [STEPS]}
steps=${2:-200}
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
bash scripts/build.sh release > /dev/null
exe=build/release/bin/ringpatch
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dt=5.0
row() {  # row LABEL --set ...
  local label=$1
  shift
  if [ -n "${ROWS:-}" ] && ! [[ $label =~ $ROWS ]]; then return 0; fi
  "$exe" run params/a_ring_aggregates.toml --set initial.source=file --set "initial.file=$state" \
    --set "run.t_end=$(awk -v s="$steps" -v dt=$dt -v t0="$(h5dump -a /Header/Time "$state" | sed -n 's/ *(0): //p')" 'BEGIN {printf "%.6f", t0 + s * dt}')" \
    --set output.snapshot_every=0 --set output.checkpoint_every=0 --set output.log_every=10 \
    "$@" --output "$work/run" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  awk -v label="$label" '
    /^step/ {n++; o += $(NF-5)}
    /^done:/ {for (i = 1; i <= NF; i++) if ($i ~ /particle-steps\/s/) rate = $(i-1); sub(/:$/, "", rate)}
    /^collisions:/ {for (i = 1; i <= NF; i++) if ($i == "ms/step") cms = $(i-1)}
    /^aggregates:/ {line = $0}
    END {
      split(line, f, /[;,] */)
      printf "%-28s %10s p-steps/s  collisions %6s ms/step  mean overlaps %.2f  | %s\n", label, rate, cms, (n ? o / n : 0), line
    }' "$work/log"
  rm -rf "$work/run"
}
echo "state $state, $steps steps per row"
row "aggregates off" --set aggregates.enabled=false
row "aggregates on (defaults)"
row "prediction quartic" --set aggregates.prediction=quartic
row "refine_contacts off" --set aggregates.refine_contacts=false
row "refine off, quartic" --set aggregates.refine_contacts=false --set aggregates.prediction=quartic
for tol in 1e-6 1e-8 1e-12; do row "rotation_tolerance $tol" --set "aggregates.rotation_tolerance=$tol"; done
