#!/usr/bin/env bash
# scripts/validation/suite_small.sh — the end-to-end check of the science workflow
# (ctest label `validation`; not part of CI: about an hour on one core):
#  1. one suite of Perrine (2011) Table 3.1 at --scale small (default A-F-mono: 11 runs of 4,663
#     particles for one orbit on a 1 x 2.5 lambda_crit patch) by scripts/sweep/run_suite.sh;
#  2. collected by scripts/sweep/collect.py (ringpatch analyze of every run, averages over the
#     second half) and plotted against the swept parameter (Figs. 4.3-4.10);
#  3. for the suite's first run: time series (Fig. 3.3), size and density distributions with
#     their fits (Figs. 3.1, 3.2), wakes and local optical depths, face-on (Figs. 4.1, 4.2).
# Wall time of each part goes to OUT/wall_times.txt. Small-scale populations are not
# equilibrated (one orbit): the figures show that the workflow works, not the dissertation's
# numbers.
# Environment: SUITE (A-F-mono), OUT (out/validation/suite_small), JOBS (1), PYTHON
# (.venv/bin/python, made by scripts/setup.sh), RINGPATCH_EXE (build/release/bin/ringpatch, built
# here when not given).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
suite=${SUITE:-A-F-mono}
out=${OUT:-out/validation/suite_small}
python=${PYTHON:-.venv/bin/python}
if [ -z "${RINGPATCH_EXE:-}" ]; then
  bash scripts/build.sh release > /dev/null
  export RINGPATCH_EXE=$root/build/release/bin/ringpatch
fi
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
mkdir -p "$out"
times=$out/wall_times.txt
: > "$times"
timed() {  # timed LABEL COMMAND...: runs it, appends "LABEL: N s" to wall_times.txt
  local label=$1 start status
  shift
  start=$(date +%s)
  set +e
  "$@"
  status=$?
  set -e
  echo "$label: $(($(date +%s) - start)) s" | tee -a "$times"
  return $status
}

echo "== 1. $suite at --scale small"
timed "run_suite $suite --scale small --jobs ${JOBS:-1}" \
  bash scripts/sweep/run_suite.sh "$suite" --scale small --jobs "${JOBS:-1}" --out "$out/runs"
echo "== 2. collected and plotted"
timed "collect" "$python" scripts/sweep/collect.py "$suite" --runs "$out/runs" \
  --out "$out/$suite.csv" --plot "$out/${suite}_suite.png"
echo "== 3. one run up close"
first=$(awk -F, -v s="$suite" '!/^#/ && $0 ~ "," s "," { print $1; exit }' params/suites/perrine2011.csv)
run=$(cd "$out/runs/$first" && pwd -P)
last=$(ls "$run"/snapshot_*.h5 | tail -1)
timed "analyze --maps of the last snapshot" "$RINGPATCH_EXE" analyze "$last" \
  --out "$out/${first}_last.csv" --maps > /dev/null
read -r lx ly < <("$python" -c "import ringpatch as rp, sys; s = rp.load(sys.argv[1]); print(*s.patch_size[:2])" "$last")
timed "figures" "$python" -m ringpatch figures "$run/analysis.h5" "$out/$first"
"$python" -m ringpatch figures "$out/${first}_last.h5" "$out/${first}_last" --wakes --lx "$lx" --ly "$ly" > /dev/null
"$python" -m ringpatch face-on "$last" "$out/${first}_face_on.png" --dpi 80
echo "== the suite (equilibrium averages, second half of each run)"
"$python" - "$out/$suite.csv" << 'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
print("index            merge frag  free%        aggregates   R_max (m)     alpha          tau_phys  h (m)  lambda/lambda_crit")
for r in rows:
    f = lambda k, w=".2f": f"{float(r[k]):{w}} +- {float(r[k + '_sigma']):{w}}"
    print(f"{r['index']:<15} {float(r['merge_limit_vesc']):5.2f} {float(r['frag_limit_vesc']):4.2f}  "
          f"{f('free_percent', '.1f'):<12} {f('n_aggregates', '.0f'):<12} {f('r_max'):<13} {f('alpha'):<14} "
          f"{float(r['tau_phys']):.3f}     {float(r['scale_height']):.2f}   {float(r['wake_wavelength_critical']):.2f}")
PY
echo "figures and tables in $out; wall times:"
cat "$times"
