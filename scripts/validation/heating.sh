#!/usr/bin/env bash
# scripts/validation/heating.sh — who heats the fiducial A ring with aggregates (ctest
# label `validation`, ~10 minutes on 2 cores). From the atlas's A-ring state with aggregates
# (scripts/atlas/run_atlas.sh makes and caches it: params/a_ring_aggregates.toml at half its
# sides, 1 orbit) three continuations of SPAN seconds (default 10,000 s, 0.19 orbit):
#   as is | aggregates.enabled = false (every bond dissolved, the same particles) |
#   gravity.enabled = false (self-gravity off, the bodies kept),
# each through `ringpatch analyze` (the random kinetic energy E = (sx^2 + sy^2 + sz^2)/2 and its
# trend dE/E per orbit, as the atlas computes it) and `python -m ringpatch stirring` (dispersion of
# the bodies rather than the particles, the members' motion about their centres of mass, the
# largest body's escape speed). If the heating stays without the bonds and goes without gravity,
# it is gravitational stirring by the massive bodies the bonds gathered (Perrine (2011) §4.8: h
# grows with R_max), not the bonds' own doing or the aggregates' rotation read as dispersion.
# STATE=FILE starts from another state instead (a snapshot or checkpoint of the fiducial scene:
# the late states of scripts/validation/aggregates.sh, with SCALE=1 for its full patch).
# Each case's energy ledger (the end of its log: what each kind of collision event did to the
# random kinetic energy, and what happened between events) is printed after the table.
# Environment: OUT (out/validation/heating), ATLAS_OUT (out/atlas, where the state is cached),
# STATE, SCALE (the patch's sides over the fiducial 176.8 x 442 m; 0.5, the atlas's), SPAN
# (10000), PYTHON (.venv/bin/python).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
python=${PYTHON:-.venv/bin/python}
out=${OUT:-out/validation/heating}
span=${SPAN:-10000}
mkdir -p "$out"
export PYTHONPATH="$root/scripts/python:$root/scripts/atlas${PYTHONPATH:+:$PYTHONPATH}"
scale=${SCALE:-0.5}
if [ -n "${STATE:-}" ]; then
  state=$STATE
  bash scripts/build.sh release > /dev/null
else
  state=$(STATE_ONLY=1 SCALE="$scale" OUT="${ATLAS_OUT:-out/atlas}" bash scripts/atlas/run_atlas.sh | tail -1)
fi
exe=build/release/bin/ringpatch
start_time=$(h5dump -a /Header/Time "$state" | sed -n 's/ *(0): //p')
echo "== state $state (t = $start_time s); continuations of $span s"
cases=("as_is|" "bonds_off|aggregates.enabled=false" "gravity_off|gravity.enabled=false")
continue_case() {  # continue_case "name|settings"
  IFS='|' read -r name settings <<< "$1"
  local dir=$out/$name sets=()
  for s in $settings; do sets+=(--set "$s"); done
  rm -rf "$dir" && mkdir -p "$dir"
  "$exe" run params/a_ring_aggregates.toml \
    --set "patch.lx=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 176.8 * s}')" \
    --set "patch.ly=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 442.0 * s}')" \
    --set initial.source=file --set "initial.file=$state" \
    --set "run.t_end=$(awk -v t="$start_time" -v s="$span" 'BEGIN {printf "%.6f", t + s}')" \
    --set "output.snapshot_every=$(awk -v s="$span" 'BEGIN {print s / 5}')" \
    --set output.checkpoint_every=0 "${sets[@]}" --output "$dir/run" > "$dir/log" 2>&1 ||
    { echo "case $name failed:"; tail -5 "$dir/log"; return 1; }
  "$exe" analyze "$dir"/run/snapshot_*.h5 --out "$dir/analysis.csv" --rays 20000 --bodies none > /dev/null
}
pids=()
for c in "${cases[@]}"; do
  continue_case "$c" &
  pids+=($!)
done
failed=0
for p in "${pids[@]}"; do wait "$p" || failed=1; done
[ "$failed" = 0 ] || exit 1
"$python" - "$out" "${cases[@]}" << 'PY'
import csv
import sys
from pathlib import Path

import atlas_report
from ringpatch import load, stirring
from ringpatch.series import snapshot_paths

out = Path(sys.argv[1])
print("| case | dE/E per orbit | sigma_x start -> end (mm/s) | end, mass-weighted = bodies (+) members about COM | "
      "largest body: members, R (m), v_esc (mm/s) | sigma_x / v_esc |")
print("|---|---|---|---|---|---|")
for case in sys.argv[2:]:
    name = case.split("|")[0]
    with open(out / name / "analysis.csv", newline="") as f:
        table = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    later = [r for r in table if r["time"] > min(r["time"] for r in table)]  # as the atlas: not the state
    paths = [p for _, p in snapshot_paths(out / name / "run")]
    first, last = stirring(load(paths[0])), stirring(load(paths[-1]))
    print(f"| {name} | {atlas_report.energy_trend(later):+.2f} | {1e3 * first['sigma_x']:.2f} -> "
          f"{1e3 * last['sigma_x']:.2f} | {1e3 * last['sigma_mass_x']:.2f} = {1e3 * last['bodies_sigma_x']:.2f} (+) "
          f"{1e3 * last['internal_rms_x']:.2f} | {last['largest_members']}, {last['largest_radius']:.1f}, "
          f"{1e3 * last['largest_escape_speed']:.2f} | {last['sigma_x_over_escape']:.2f} |")
PY
for c in "${cases[@]}"; do
  name=${c%%|*}
  echo "== $name"
  sed -n '/^energy ledger:/,/^  run:/p' "$out/$name/log"
done
