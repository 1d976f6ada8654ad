#!/usr/bin/env bash
# scripts/validation/aggregates.sh — the science checks of cohesive aggregates (ctest label
# `validation`; not part of CI: the A-ring run takes about 3 hours on 2 cores otherwise idle — 1
# orbit in 11 minutes, 2 in 42, then 0.6-1.2 s per step as the largest bodies grow; resumable):
#  1. Perrine (2011) Fig. 2.1: 200 particles of 1 m with merging and fragmentation (params/fig2_1);
#  2. the fiducial A-ring run (params/a_ring_aggregates.toml: merge 0.5 v_esc, frag 1 v_esc,
#     100 Pa, Sigma 500 kg/m^2, a = 136,530 km, 2 x 5 critical wavelengths, 3 orbits): free
#     fraction, number of aggregates and largest aggregate versus time, plotted; the dispersion
#     against the largest body's escape speed, plotted; resumable (run it again after a stop);
#  3. the cost of the aggregate machinery: the same scene with and without aggregates
#     (ORBITS_COST orbits each, one after the other), particle-steps per second of both;
#  4. overlaps with and without the refinement of predicted contact times
#     (aggregates.refine_contacts), on the same scene;
#  5. the same scene without aggregates for ORBITS_DISPERSION orbits: velocity dispersion, Toomre
#     Q, h and tau_phys of both runs against time (is the heating the aggregates' or the wakes'?).
# Environment: OUT (default out/validation/aggregates), ORBITS (3), ORBITS_COST (0.1),
# ORBITS_DISPERSION (2), CONTINUE (part 2 from a stored state, see there), PYTHON
# (default .venv/bin/python, made by scripts/setup.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
bash scripts/build.sh release > /dev/null
exe=build/release/bin/ringpatch
python=${PYTHON:-.venv/bin/python}
out=${OUT:-out/validation/aggregates}
mkdir -p "$out"
export PYTHONPATH="$root/scripts/python${PYTHONPATH:+:$PYTHONPATH}"

echo "== 1. Fig. 2.1: 200 particles"
"$exe" run params/fig2_1.toml --output "$out/fig2_1" | tail -3
"$python" -m ringpatch population "$out/fig2_1" --png "$out/fig2_1_population.png" | tail -4
"$python" -m ringpatch face-on "$(ls "$out"/fig2_1/snapshot_*.h5 | tail -1)" "$out/fig2_1_face_on.png"

echo "== 2. fiducial A ring, ${ORBITS:-3} orbits"
# Hours late in the run (the largest bodies grow): a checkpoint every 0.05 orbit, and a run
# interrupted (signal, STOP file, crash) continues from its latest checkpoint when run again.
# CONTINUE=DIR continues a run stored elsewhere (a checkpoint_NNNNN.h5 with population.csv and
# stirring.csv, the tables of the snapshots before it, as docs/figures/data/a_ring_aggregates_3_orbits held
# them until that run was finished).
earlier_population=() earlier_stirring=()
if [ -n "${CONTINUE:-}" ]; then
  mkdir -p "$out/a_ring"
  ls "$out"/a_ring/checkpoint_*.h5 > /dev/null 2>&1 || cp "$CONTINUE"/checkpoint_*.h5 "$out/a_ring/"
  earlier_population=(--earlier "$CONTINUE/population.csv")
  earlier_stirring=(--earlier "$CONTINUE/stirring.csv")
fi
resume=()
ls "$out"/a_ring/checkpoint_*.h5 > /dev/null 2>&1 && resume=(--restart auto)
"$exe" run params/a_ring_aggregates.toml --output "$out/a_ring" --set "run.orbits=${ORBITS:-3}" \
  --set output.checkpoint_every=2574 "${resume[@]}" | grep -E "^(step .*000/|done|collisions|aggregates)"
"$python" -m ringpatch population "$out/a_ring" "${earlier_population[@]}" \
  --csv "$out/a_ring_population.csv" --png "$out/a_ring_population.png"
# Who heats the ring: the dispersions against the largest body's escape speed (heating.sh).
"$python" -m ringpatch stirring "$out"/a_ring/snapshot_*.h5 "${earlier_stirring[@]}" \
  --csv "$out/a_ring_stirring.csv" --png "$out/a_ring_stirring.png" | tail -4

echo "== 3. cost with and without aggregates (${ORBITS_COST:-0.1} orbits each)"
for enabled in true false; do
  echo "aggregates.enabled = $enabled"
  "$exe" run params/a_ring_aggregates.toml --output "$out/cost_$enabled" \
    --set "run.orbits=${ORBITS_COST:-0.1}" --set "aggregates.enabled=$enabled" \
    --set output.snapshot_every=0 | grep -E "^(done|collisions|aggregates)"
done

echo "== 4. overlaps with and without contact refinement (${ORBITS_COST:-0.1} orbits each)"
for refine in true false; do
  echo "aggregates.refine_contacts = $refine"
  "$exe" run params/a_ring_aggregates.toml --output "$out/refine_$refine" \
    --set "run.orbits=${ORBITS_COST:-0.1}" --set "aggregates.refine_contacts=$refine" \
    --set output.snapshot_every=0 --set output.log_every=100 \
    | awk '/^step/ {n++; o += $(NF-5) + 0} /^(done|aggregates)/ {print} END {printf "mean overlaps at the logged steps: %.2f (%d lines)\n", o / n, n}'
done

echo "== 5. the same scene without aggregates, ${ORBITS_DISPERSION:-2} orbits: dispersion and Q"
"$exe" run params/a_ring_aggregates.toml --output "$out/no_aggregates" --set aggregates.enabled=false \
  --set "run.orbits=${ORBITS_DISPERSION:-2}" --set output.snapshot_every=5146.6 | grep -E "^(done|collisions)"
for run in a_ring no_aggregates; do
  "$exe" analyze "$out/$run"/snapshot_*.h5 --bodies none --rays 20000 --out "$out/${run}_structure.csv" > /dev/null
done
"$python" - "$out" << 'PY'
import sys
from pathlib import Path
from ringpatch import plots
out = Path(sys.argv[1])
runs = [out / "a_ring_structure.h5", out / "no_aggregates_structure.h5"]
plots.plot_comparison(runs, ["with aggregates", "without"], out / "dispersion_with_and_without.png",
                      title="fiducial A ring, 2 x 5 lambda_crit")
for path, label in zip(runs, ["with aggregates", "without"]):
    c = plots.read_analysis(path)["columns"]
    for t in (0.5, 1.0, 1.5, 2.0):
        k = abs(c["orbits"] - t).argmin()
        if abs(c["orbits"][k] - t) < 0.03:
            print(f"{label:>16} {c['orbits'][k]:.2f} orbits: sigma_x {1e3 * c['sigma_x'][k]:.2f} mm/s, "
                  f"Q {c['toomre_q'][k]:.2f}, h {c['scale_height'][k]:.2f} m, tau_phys {c['tau_phys'][k]:.3f}")
PY
