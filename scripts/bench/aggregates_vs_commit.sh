#!/usr/bin/env bash
# scripts/bench/aggregates_vs_commit.sh BASE_BIN_DIR [STATE] [STEPS] — the collision and aggregate
# machinery of this tree against another build (BASE_BIN_DIR/ringpatch), side by side: the A ring
# with aggregates continued STEPS steps (20) from STATE without self-gravity, on one core and one
# rank, the two binaries alternately for ROUNDS rounds (3; which goes first alternates); one row per
# run, the medians, the ratio. MODEL=perrine2011 runs the dissertation's aggregate model
# (aggregates.model; default: the parameter file's).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
base_dir=${1:?usage: scripts/bench/aggregates_vs_commit.sh BASE_BIN_DIR [STATE.h5] [STEPS]}
state=${2:-$(bash "$root/scripts/bench/late_state.sh")}
steps=${3:-20}
rounds=${ROUNDS:-3}
new_exe=${NEW_EXE:-$root/build/release/bin/ringpatch}
model_set=()
[ -n "${MODEL:-}" ] && model_set=(--set "aggregates.model=$MODEL")
base_exe=$base_dir/ringpatch
source "$root/scripts/bench/side_by_side.sh"
side_by_side_require aggregates_vs_commit "$state" "$base_exe" "$new_exe"
side_by_side_start
dt=5.0
t0=$(h5dump -a /Header/Time "$state" | sed -n 's/ *(0): //p')
t_end=$(awk -v s="$steps" -v dt=$dt -v t0="$t0" 'BEGIN {printf "%.6f", t0 + s * dt}')

# One run; prints: label collision-ms/step aggregate-hooks-ms/step whole-step-ms merges
# liberations jammed misses revisions mean-overlaps
run_one() {
  local label=$1 exe=$2
  "$exe" run "$root/params/a_ring_aggregates.toml" --set initial.source=file \
    --set "initial.file=$state" --set "run.t_end=$t_end" --set gravity.enabled=false \
    --set output.snapshot_every=0 --set output.checkpoint_every=0 --set output.log_every=1 \
    "${model_set[@]}" --output "$work/run" > "$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
  awk -v label="$label" -v steps="$steps" '
    /^step/ {for (i = 1; i <= NF; i++) if ($i == "overlaps") {o += $(i+1); n++}}
    /^done:/ {for (i = 1; i <= NF; i++) if ($i == "wall:") wall = $(i-2)}
    /^collisions:/ {for (i = 1; i <= NF; i++) if ($i == "ms/step") cms = $(i-1)}
    /^aggregates:/ {
      for (i = 1; i <= NF; i++) {
        if ($i == "merges,") merges = $(i-1)
        if ($i == "liberations") lib = $(i-1)
        if ($i == "revisions,") rev = $(i-2)
        if ($i == "missed,") miss = $(i-3)
        if ($i == "jammed") jam = $(i-1)
        if ($i == "ms/step") ams = $(i-1)
      }
    }
    END {printf "%s %s %s %.1f %s %s %s %s %s %.2f\n", label, cms, ams, 1e3 * wall / steps,
                merges, lib, jam, miss, rev, (n ? o / n : 0)}' "$work/log"
  rm -rf "$work/run"
}

echo "state $state (t0 $t0 s), $steps steps of dt $dt s, gravity off, 1 rank, OMP_NUM_THREADS=1${MODEL:+, aggregates.model=$MODEL}"
echo "base $base_exe"
echo "new  $new_exe"
printf '%-6s %5s %12s %12s %10s %7s %7s %7s %6s %6s %8s\n' binary round "coll ms/st" "agg ms/st" \
  "step ms" merges libers jammed missed revis "mean ov"
: > "$work/rows"
print_run() {
  local round=$1 which=$2 exe=$base_exe row
  [ "$which" = new ] && exe=$new_exe
  row=$(run_one "$which" "$exe")
  echo "$row" >> "$work/rows"
  set -- $row
  printf '%-6s %5s %12s %12s %10s %7s %7s %7s %6s %6s %8s\n' "$1" "$round" "$2" "$3" "$4" "$5" \
    "$6" "$7" "$8" "$9" "${10}"
}
side_by_side_rounds "$rounds" print_run
# Medians over the rounds, and the ratio base / new of the collision + aggregate machinery.
awk '
  function median(list, count,   i, j, t, a) {
    for (i = 1; i <= count; i++) a[i] = list[i]
    for (i = 1; i <= count; i++) for (j = i + 1; j <= count; j++) if (a[j] < a[i]) {t = a[i]; a[i] = a[j]; a[j] = t}
    return count % 2 ? a[(count + 1) / 2] : 0.5 * (a[count / 2] + a[count / 2 + 1])
  }
  {n[$1]++; c[$1, n[$1]] = $2; m[$1, n[$1]] = $2 + $3; s[$1, n[$1]] = $4}
  END {
    for (b in n) {
      for (i = 1; i <= n[b]; i++) {x[i] = c[b, i]; y[i] = m[b, i]; z[i] = s[b, i]}
      mc[b] = median(x, n[b]); mm[b] = median(y, n[b]); ms[b] = median(z, n[b])
      printf "median %-4s collision module %9.1f ms/step, collision + aggregate hooks %9.1f ms/step, whole step %9.1f ms\n", b, mc[b], mm[b], ms[b]
    }
    if (mc["new"] > 0)
      printf "ratio base/new: collision module %.2f x, collision + aggregate hooks %.2f x, whole step %.2f x\n", mc["base"] / mc["new"], mm["base"] / mm["new"], ms["base"] / ms["new"]
  }' "$work/rows"
