#!/usr/bin/env bash
# scripts/sweep/run_suite.sh SUITE [--scale small|paper] [--jobs N] [--out DIR]
#                            [--model perrine2011|ringpatch] [-- RINGPATCH-ARGS]
#
# Runs every row of params/suites/perrine2011.csv (Perrine (2011) Tables 3.1-3.4) whose suite or
# index is SUITE ("A-M1-mono", "B-F-mono-3", or "all"): the ring's fiducial scene
# (params/a_ring.toml for A and a-mono rows, params/b_ring.toml for B rows) with the row's columns
# set on top. Each run writes OUT/INDEX (default OUT = out/suites, shared by all suites, so that
# rows which are the same simulation, e.g. A-M1-mono-7 = A-F-mono-3 = A-Sig-mono-5, run once: the
# later ones are links to the first).
#   --scale paper  the tables' runs: 4 x 10 critical wavelengths, 15 (A) / 24 (B) orbits;
#   --scale small  (default) a patch of a quarter of each side (1 x 2.5 lambda_crit, 1/16 of the
#                  particles) for 1 orbit, so that a whole suite finishes on a laptop; it prints
#                  what it changed. Populations there are not equilibrated: a preview, not a result.
#   --jobs N       runs N at once (each one process; RINGPATCH_LAUNCH="mpirun -np 2" to go wider).
#   --model M      aggregates.model of every run: perrine2011 (default: the dissertation's choices,
#                  limits M and F fixed speeds in units of the 1 m particle's 0.53 mm/s escape
#                  speed) or ringpatch (this code's: each pair's own escape speed, docs/physics.md).
# Resumable: a finished run (OUT/INDEX/done) is skipped; a killed or stopped one continues from
# its last checkpoint (--restart auto). Arguments after "--" go to every `ringpatch run`.
# Exit status: 0 when every run finished, 75 when some stopped (run again to continue), 1 else.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }
[ $# -ge 1 ] || usage 64
case $1 in -h|--help) usage 0 ;; esac
suite=$1
shift
scale=small jobs=1 out="" model=perrine2011 extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --scale) scale=${2:?--scale needs small or paper}; shift 2 ;;
    --jobs) jobs=${2:?--jobs needs a number}; shift 2 ;;
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --model) model=${2:?--model needs perrine2011 or ringpatch}; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h|--help) usage 0 ;;
    *) echo "run_suite.sh: unknown argument '$1' (expected --scale, --jobs, --out, --model or --)" >&2; exit 64 ;;
  esac
done
case $scale in small|paper) ;; *) echo "run_suite.sh: --scale '$scale': expected small or paper" >&2; exit 64 ;; esac
case $model in perrine2011|ringpatch) ;; *) echo "run_suite.sh: --model '$model': expected perrine2011 or ringpatch" >&2; exit 64 ;; esac
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "run_suite.sh: --jobs '$jobs': expected a positive number" >&2; exit 64; }
csv=${RINGPATCH_SUITES:-$root/params/suites/perrine2011.csv}
exe=${RINGPATCH_EXE:-$root/build/release/bin/ringpatch}
[ -x "$exe" ] || { echo "run_suite.sh: no ringpatch executable at $exe (scripts/build.sh release, or set RINGPATCH_EXE)" >&2; exit 1; }
out=${out:-out/suites}
mkdir -p "$out"

# The runs of the suite, one line each: "run|base|--set ...|note|aliases". A row that is the same
# simulation as an earlier one (column same_as) is run once, under the first row's index; the
# others become links to it.
rows=$(awk -F, -v want="$suite" -v scale="$scale" -v root="$root" -v model="$model" '
  /^#/ { next }
  !header { for (k = 1; k <= NF; k++) col[$k] = k; header = 1; next }
  want != "all" && $col["index"] != want && $col["suite"] != want { next }
  {
    index_ = $col["index"]; run = $col["same_as"]
    if (run in seen) { aliases[run] = aliases[run] " " index_; next }
    seen[run] = ++n; order[n] = run
    if (run != index_) aliases[run] = aliases[run] " " index_
    base = substr(run, 1, 1) == "B" ? root "/params/b_ring.toml" : root "/params/a_ring.toml"
    lx = $col["lx"]; ly = $col["ly"]; orbits = $col["orbits"]
    note[run] = ""
    if (scale == "small") {
      note[run] = sprintf("scale small: patch %s x %s m -> %.1f x %.1f m (a quarter of each side), %s -> 1 orbits", lx, ly, lx / 4, ly / 4, orbits)
      lx = sprintf("%.2f", lx / 4); ly = sprintf("%.2f", ly / 4); orbits = 1
    }
    sets = "--set scene.orbit_radius=" $col["orbit_radius_km"] "e3 --set patch.lx=" lx " --set patch.ly=" ly \
           " --set initial.surface_density=" $col["surface_density"] " --set run.orbits=" orbits \
           " --set initial.seed=" $col["seed"]
    if ($col["aggregates"] == "true")
      sets = sets " --set aggregates.enabled=true --set aggregates.model=" model \
             " --set aggregates.merge_limit=" $col["merge_limit_vesc"] \
             " --set aggregates.frag_limit=" $col["frag_limit_vesc"] " --set aggregates.strength_tensile=" \
             $col["strength_pa"] " --set aggregates.strength_shear=" $col["strength_pa"]
    else
      sets = sets " --set aggregates.enabled=false"
    if ($col["population"] == "poly")  # Perrine (2011) §3.1: 0.8-1.2 m, alpha = -3
      sets = sets " --set initial.radius_min=0.8 --set initial.radius_max=1.2 --set initial.size_slope=-3"
    line[run] = run "|" base "|" sets
  }
  END {
    if (!n) exit 3
    for (k = 1; k <= n; k++) printf "%s|%s|%s\n", line[order[k]], note[order[k]], aliases[order[k]]
  }' "$csv") || {
  echo "run_suite.sh: no run '$suite' in $csv (a suite such as A-M1-mono, an index such as A-M1-mono-7, or all)" >&2
  exit 64
}

run_one() {  # run_one "index|base|sets|note|aliases"
  local index base sets note aliases alias dir status
  IFS='|' read -r index base sets note aliases <<< "$1"
  dir=$out/$index
  for alias in $aliases; do
    [ -e "$out/$alias" ] || ln -s "$index" "$out/$alias"
    echo "$alias: the same simulation as $index (run once; $out/$alias links to it)"
  done
  if [ -e "$dir/done" ]; then
    echo "$index: finished already, skipped"
    return 0
  fi
  [ -z "$note" ] || echo "$index: $note"
  mkdir -p "$dir"
  # shellcheck disable=SC2086  # $sets is a list of --set words without spaces inside
  set +e
  ${RINGPATCH_LAUNCH:-} "$exe" run "$base" $sets --set "output.dir=$dir" "${extra[@]}" \
    --output "$dir" --restart auto > "$dir/run.log" 2>&1
  status=$?
  set -e
  case $status in
    0) touch "$dir/done"; echo "$index: $(grep -E '^done:' "$dir/run.log" | head -1)" ;;
    75) echo "$index: stopped (exit 75), run again to continue from its checkpoint" ;;
    *) echo "$index: failed (exit $status); last lines of $dir/run.log:"; tail -n 5 "$dir/run.log" | sed 's/^/  /' ;;
  esac
  return $status
}

status=0 stopped=0 running=0
pids=()
while IFS= read -r row; do
  run_one "$row" &
  pids+=($!)
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || { s=$?; [ $s -eq 75 ] && stopped=1 || status=1; }
    running=$((running - 1))
  fi
done <<< "$rows"
while [ "$running" -gt 0 ]; do
  wait -n || { s=$?; [ $s -eq 75 ] && stopped=1 || status=1; }
  running=$((running - 1))
done
[ $status -ne 0 ] && exit 1
[ $stopped -ne 0 ] && exit 75
exit 0
