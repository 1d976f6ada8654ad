#!/usr/bin/env bash
# SIGTERM, SIGUSR1 (through mpirun), a STOP file and run.max_wall_seconds each make every rank
# write a checkpoint at the same step and exit 75; `--restart auto` then finishes the run with the
# same final state as an uninterrupted one.
source "$(dirname "$0")/lib.sh"
long=(--set run.dt=1.0 --set run.t_end=80000.0 --set output.log_every=100000)
rp 0 run "$tiny" "${long[@]}" --output "$work/reference" > "$work/reference.log" 2>&1 || fail "reference run"
reference=$(ls "$work/reference"/snapshot_*.h5 | sort | tail -1)

# stopped NAME NP TRIGGER: starts a run, triggers a stop, checks exit 75 + checkpoint, resumes.
stopped() {
  local name=$1 np=$2 trigger=$3 dir="$work/$1"
  shift 3
  # Started directly (not through the rp function) so that $! is the program or mpirun itself.
  if [ "$np" = 0 ]; then
    "$RINGPATCH_EXE" run "$tiny" "${long[@]}" "$@" --output "$dir" > "$dir.log" 2>&1 &
  else
    "$MPIEXEC" -np "$np" "$RINGPATCH_EXE" run "$tiny" "${long[@]}" "$@" --output "$dir" > "$dir.log" 2>&1 &
  fi
  local pid=$!
  sleep 1
  case "$trigger" in
    TERM|USR1) kill -"$trigger" "$pid" ;;
    STOP) touch "$dir/STOP" ;;
    wall) ;;
  esac
  wait "$pid"
  local code=$?
  if [ "$code" != 75 ]; then fail "$name: exit $code, expected 75"; cat "$dir.log"; return; fi
  ls "$dir"/checkpoint_*.h5 > /dev/null 2>&1 || { fail "$name: no checkpoint"; return; }
  grep -q "continue with --restart auto" "$dir.log" || fail "$name: no stop message"
  [ ! -e "$dir/STOP" ] || fail "$name: the STOP file was left in place"
  rp "$np" run "$tiny" "${long[@]}" --output "$dir" --restart auto > "$dir.resume.log" 2>&1 ||
    { fail "$name: resume"; cat "$dir.resume.log"; return; }
  same_particles "$reference" "$(ls "$dir"/snapshot_*.h5 | sort | tail -1)" "$name: stop + resume = uninterrupted"
}
stopped sigterm 0 TERM
stopped sigusr1 2 USR1
stopped stopfile 2 STOP
stopped wallclock 0 wall --set run.max_wall_seconds=0.5
grep -h "stopped" "$work"/*.log | sed 's/^/  /'
finish
