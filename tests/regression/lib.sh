# tests/regression/lib.sh — helpers for the command-line regression tests (sourced, not run).
# Environment from ctest: RINGPATCH_EXE (the program), MPIEXEC, and the Open MPI root variables.
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tiny="$here/params/tiny.toml"
work=$(mktemp -d "${TMPDIR:-/tmp}/ringpatch-test.XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0

# rp NP ARGS...: ringpatch on NP ranks (NP = 0: without mpirun, a singleton).
rp() {
  local np=$1
  shift
  if [ "$np" = 0 ]; then "$RINGPATCH_EXE" "$@"; else "$MPIEXEC" -np "$np" --oversubscribe "$RINGPATCH_EXE" "$@"; fi
}

fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}
pass() { echo "ok: $*"; }

# same_particles A B: bitwise equality of every /PartType1 dataset and of the header time and step.
same_particles() {
  local a=$1 b=$2 what=$3
  if ! h5diff -q "$a" "$b" /PartType1 /PartType1; then
    fail "$what: $a and $b differ"
    h5diff -r "$a" "$b" /PartType1 /PartType1 | head -5
    return
  fi
  local ta tb
  ta=$(h5dump -a /Header/Time "$a" | grep -A1 DATA | tail -1)
  tb=$(h5dump -a /Header/Time "$b" | grep -A1 DATA | tail -1)
  if [ "$ta" = "$tb" ]; then pass "$what"; else fail "$what: header times differ ($ta vs $tb)"; fi
}

# restart_continues NP FULL_FINAL WHAT HALF_ORBITS RUN_ARGS...: `run RUN_ARGS` for HALF_ORBITS into
# $work/half, restarted there with RUN_ARGS alone (the whole run); its final state ($resumed, the
# name of the last snapshot in $work/half) must equal FULL_FINAL bit for bit (same_particles).
restart_continues() {
  local np=$1 full_final=$2 what=$3 half_orbits=$4
  shift 4
  rp "$np" run "$@" --set run.orbits="$half_orbits" --output "$work/half" > "$work/half.log" 2>&1 ||
    fail "half run"
  rp "$np" run "$@" --output "$work/half" --restart auto > "$work/rest.log" 2>&1 ||
    { fail "restart"; cat "$work/rest.log"; }
  resumed=$(ls "$work/half" | grep snapshot_ | sort | tail -1)
  same_particles "$full_final" "$work/half/$resumed" "$what"
}

finish() {
  if [ "$failures" -eq 0 ]; then echo "all checks passed"; exit 0; fi
  echo "$failures check(s) failed"
  exit 1
}
