# scripts/bench/side_by_side.sh — sourced by the *_vs_commit.sh benchmarks: the checks of their
# executables and state, one core and a scratch directory, and the alternation of the two binaries
# over the rounds.

# side_by_side_require SCRIPT STATE EXE... — exits 2 naming a missing executable or an unreadable
# state file.
side_by_side_require() {
  local script=$1 state=$2 exe
  shift 2
  for exe in "$@"; do
    [ -x "$exe" ] || { echo "$script: no executable $exe (build it first)" >&2; exit 2; }
  done
  [ -r "$state" ] || { echo "$script: cannot read state $state" >&2; exit 2; }
}

# side_by_side_start — one core (OMP_NUM_THREADS=1) and a scratch directory $work, removed on exit.
side_by_side_start() {
  export OMP_NUM_THREADS=1
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
}

# side_by_side_rounds ROUNDS RUN — calls RUN ROUND base|new for both binaries in every round, base
# first in odd rounds and new first in even ones, so that a change of load hits both alike.
side_by_side_rounds() {
  local rounds=$1 run=$2 round who order
  for round in $(seq 1 "$rounds"); do
    if [ $((round % 2)) = 1 ]; then order="base new"; else order="new base"; fi
    for who in $order; do
      "$run" "$round" "$who"
    done
  done
}
