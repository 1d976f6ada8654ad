#!/usr/bin/env bash
# scripts/validation/keeler_gap.sh — the check of moonlets in gaps (ctest label
# `validation`; a few minutes on one core): params/keeler_gap.toml (a Daphnis-like moonlet as an
# external perturber in a 40 km gap, 150,000 test particles, random wrap) for 8 orbits, and its
# eccentric variant (e = 3.3e-5); `ringpatch analyze --gap` measures the gap edges, half-width
# and the edge-wave wavelengths, compared with lambda = 3 pi Delta a (Perrine (2011) eq. (5.1));
# the figure of the circular run goes to OUT/keeler_gap.png. Wall times in OUT/wall_times.txt.
# Environment: OUT (out/validation/keeler_gap), PYTHON (.venv/bin/python), RINGPATCH_EXE.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
out=${OUT:-out/validation/keeler_gap}
python=${PYTHON:-.venv/bin/python}
if [ -z "${RINGPATCH_EXE:-}" ]; then
  bash scripts/build.sh release > /dev/null
  RINGPATCH_EXE=$root/build/release/bin/ringpatch
fi
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
mkdir -p "$out"
: > "$out/wall_times.txt"
for variant in circular eccentric; do
  extra=()
  [ $variant = eccentric ] && extra=(--set perturber.eccentricity=3.3e-5)
  echo "== $variant moonlet"
  start=$(date +%s)
  "$RINGPATCH_EXE" run params/keeler_gap.toml --output "$out/$variant" "${extra[@]}" | grep -E "^(done|random wrap)"
  "$RINGPATCH_EXE" analyze "$out/$variant"/snapshot_0000[4-8].h5 --gap --bodies none --rays 1000 \
    --equilibrium-start 4 --out "$out/${variant}_gap.csv" | grep -E "^(gap_half_width|edge_wavelength)"
  echo "$variant: run and analysis $(($(date +%s) - start)) s" | tee -a "$out/wall_times.txt"
done
"$python" - "$out" << 'PY'
import sys
from pathlib import Path
from ringpatch import plots
out = Path(sys.argv[1])
png = plots.plot_gap(out / "circular" / "snapshot_00008.h5", out / "circular_gap.h5", out / "keeler_gap.png")
for variant in ("circular", "eccentric"):
    a = plots.read_analysis(out / f"{variant}_gap.h5")["averages"]
    w, inner, outer, theory = (a[k] for k in ("gap_half_width", "edge_wavelength_inner",
                                               "edge_wavelength_outer", "edge_wavelength_theory"))
    print(f"{variant}: half-width {w[0] / 1e3:.2f} +- {w[1] / 1e3:.2f} km; edge waves inner "
          f"{inner[0] / 1e3:.0f} +- {inner[1] / 1e3:.0f} km, outer {outer[0] / 1e3:.0f} +- "
          f"{outer[1] / 1e3:.0f} km; 3 pi Delta a = {theory[0] / 1e3:.0f} km "
          f"(orbits 4-8, {int(w[2])} snapshots)")
print(f"figure: {png}")
PY
cat "$out/wall_times.txt"
