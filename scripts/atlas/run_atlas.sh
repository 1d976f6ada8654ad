#!/usr/bin/env bash
# scripts/atlas/run_atlas.sh — the speed-accuracy atlas (ctest label
# `validation`). From one A-ring state with aggregates (made here and cached in $OUT/equilibrated.h5)
# it runs short continuations that change one knob at a time:
#   run.dt                         0.5 1 2 5 10 20 50 s      (reference 0.5 s)
#   gravity.theta                  0.25 0.35 0.5 0.7 1.0     (reference 0.25)
#   patch.replicas                 0 1 2 3                   (reference 3)
#   aggregates.prediction x refine quadratic/quartic, refine_contacts on/off (reference quartic, on)
#   aggregates.rotation_tolerance  1e-6 1e-8 1e-10 1e-12     (reference 1e-12)
#   collisions.overlap             repel backstep adjust     (reference repel: none is exact)
# and measures, for each: wall time per orbit, collisions per particle per orbit, the overlap census
# of the progress lines, and the science outcomes of `ringpatch analyze` over the continuation's
# snapshots (free %, aggregates, R_max, alpha, tau_phys, h, sigma_x; mean and 1 sigma), plus the
# rms force error of every theta against direct summation on the same state (bench_gravity). Then
# scripts/atlas/atlas_report.py writes the atlas section of docs/tradeoffs.md and
# docs/figures/atlas_tradeoffs.png, and states the recommended defaults with the rule that chose them.
#
# Scene: params/a_ring_aggregates.toml (fiducial A ring, merge 0.5 / frag 1 v_esc, 100 Pa) on a
# patch of SCALE x its sides (default 0.5: 1 x 2.5 lambda_crit, about 4,700 particles), run for
# EQUIL_ORBITS orbits (default 1) to make the state; continuations of SPAN seconds (default
# 10,000 s, 0.19 orbit; a multiple of every dt) with a snapshot every SPAN / 5. JOBS runs at a
# time (default 2, one core each: every row is measured under the same load). Resumable: finished
# rows are kept in $OUT/rows_span$SPAN. Environment: OUT (out/atlas), SCALE, EQUIL_ORBITS, SPAN, JOBS,
# PYTHON (.venv/bin/python, made by scripts/setup.sh), FIGURES (docs/figures), TRADEOFFS
# (docs/tradeoffs.md); STATE_ONLY=1 makes (or finds) the state, prints its path and stops (other
# scripts continue from the same state: scripts/validation/heating.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
bash scripts/build.sh release > /dev/null
exe=$root/build/release/bin/ringpatch
python=${PYTHON:-.venv/bin/python}
out=${OUT:-out/atlas}
scale=${SCALE:-0.5}
equil_orbits=${EQUIL_ORBITS:-1.0}
span=${SPAN:-10000}
jobs=${JOBS:-2}
rows_dir=$out/rows_span$span  # rows of another span are other rows
mkdir -p "$rows_dir"
started=$(date +%s)
scene=(params/a_ring_aggregates.toml
  --set "patch.lx=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 176.8 * s}')"
  --set "patch.ly=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 442.0 * s}')")

# 1. The state: the scene run for EQUIL_ORBITS orbits from its random start (cached, keyed by
# scale and length).
state=$out/equilibrated.h5
key="scale=$scale orbits=$equil_orbits"
if [ ! -f "$state" ] || [ "$(cat "$out/equilibrated.key" 2> /dev/null)" != "$key" ]; then
  echo "== state: ${scene[*]:1} for $equil_orbits orbits"
  rm -rf "$out/equilibrate"
  t0=$(date +%s)
  OMP_NUM_THREADS=2 "$exe" run "${scene[@]}" --set "run.orbits=$equil_orbits" \
    --set output.snapshot_every=0 --set output.checkpoint_every=0 --set output.log_every=1000 \
    --output "$out/equilibrate" | grep -E "^(done|collisions|aggregates)"
  last=$(ls "$out"/equilibrate/snapshot_*.h5 | tail -1)
  cp "$last" "$state.tmp" && mv "$state.tmp" "$state"
  echo "$key" > "$out/equilibrated.key"
  echo "state made in $(($(date +%s) - t0)) s: $state"
fi
if [ "${STATE_ONLY:-0}" = 1 ]; then
  echo "$state"
  exit 0
fi
start_time=$(h5dump -a /Header/Time "$state" | sed -n 's/ *(0): //p')

# 2. The rows: name | knob | value | settings. Rows with the default settings are one run.
rows=(
  "default|all|default|"
  "dt_0.5|dt|0.5|run.dt=0.5" "dt_1|dt|1|run.dt=1" "dt_2|dt|2|run.dt=2" "dt_10|dt|10|run.dt=10"
  "dt_20|dt|20|run.dt=20" "dt_50|dt|50|run.dt=50"
  "theta_0.25|theta|0.25|gravity.theta=0.25" "theta_0.35|theta|0.35|gravity.theta=0.35"
  "theta_0.7|theta|0.7|gravity.theta=0.7" "theta_1.0|theta|1.0|gravity.theta=1.0"
  "replicas_0|replicas|0|patch.replicas=0" "replicas_2|replicas|2|patch.replicas=2"
  "replicas_3|replicas|3|patch.replicas=3"
  "quartic|prediction|quartic, refine|aggregates.prediction=quartic"
  "no_refine|prediction|quadratic, no refine|aggregates.refine_contacts=false"
  "quartic_no_refine|prediction|quartic, no refine|aggregates.prediction=quartic aggregates.refine_contacts=false"
  "rk_1e-6|rk_tolerance|1e-6|aggregates.rotation_tolerance=1e-6"
  "rk_1e-8|rk_tolerance|1e-8|aggregates.rotation_tolerance=1e-8"
  "rk_1e-12|rk_tolerance|1e-12|aggregates.rotation_tolerance=1e-12"
  "backstep|overlap|backstep|collisions.overlap=backstep"
  "adjust|overlap|adjust|collisions.overlap=adjust"
)
run_row() {  # run_row "name|knob|value|settings"
  IFS='|' read -r name knob value settings <<< "$1"
  local dir=$rows_dir/$name
  [ -f "$dir/analysis.csv" ] && return 0
  rm -rf "$dir" && mkdir -p "$dir"
  local sets=()
  for s in $settings; do sets+=(--set "$s"); done
  local t0
  t0=$(date +%s.%N)
  if ! "$exe" run "${scene[@]}" --set initial.source=file --set "initial.file=$state" \
    --set "run.t_end=$(awk -v t="$start_time" -v s="$span" 'BEGIN {printf "%.6f", t + s}')" \
    --set "output.snapshot_every=$(awk -v s="$span" 'BEGIN {print s / 5}')" \
    --set output.checkpoint_every=0 --set output.log_every=1 "${sets[@]}" \
    --output "$dir/run" > "$dir/log" 2>&1; then
    echo "row $name failed:" && tail -5 "$dir/log" && return 1
  fi
  awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN {printf "%.3f\n", b - a}' > "$dir/wall_seconds"
  "$exe" analyze "$dir"/run/snapshot_*.h5 --out "$dir/analysis.tmp.csv" --rays 20000 \
    --bodies none > /dev/null
  mv "$dir/analysis.tmp.csv" "$dir/analysis.csv"
  # Keep the log and the table; the snapshots are the bulk.
  rm -rf "$dir/run"
  echo "row $name: $(cat "$dir/wall_seconds") s"
}
echo "== ${#rows[@]} continuations of $span s from t = $start_time s, $jobs at a time"
running=0
for r in "${rows[@]}"; do
  run_row "$r" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
printf '%s\n' "${rows[@]}" > "$rows_dir/rows.txt"

# 3. Force errors of the opening angles on the state itself (direct sums of 2000 particles).
if [ ! -f "$out/force_errors.md" ]; then
  build/release/bin/bench_gravity theta "$state" > "$out/force_errors.tmp" &&
    mv "$out/force_errors.tmp" "$out/force_errors.md"
fi

# 4. Tables, figure, recommendations.
"$python" scripts/atlas/atlas_report.py "$rows_dir" --force-errors "$out/force_errors.md" --span "$span" \
  --figures "${FIGURES:-docs/figures}" --tradeoffs "${TRADEOFFS:-docs/tradeoffs.md}" \
  --command "scripts/atlas/run_atlas.sh (SCALE=$scale EQUIL_ORBITS=$equil_orbits SPAN=$span JOBS=$jobs)" \
  --wall "$(($(date +%s) - started))"
