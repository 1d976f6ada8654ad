#!/usr/bin/env bash
# scripts/sweep/run_suite.sh: a suite of params/suites/perrine2011.csv runs every row
# with its columns (here the polydisperse merge-limit suite, a few steps each, two at a time);
# finished runs are skipped when it runs again, a run killed before its end continues from its
# checkpoint, and an unknown suite is refused. scripts/sweep/slurm_array.sh writes a job array of
# the suite whose task, signalled before its time limit, stops the run cleanly and requeues itself
# (srun and scontrol are stubs here).
source "$(dirname "$0")/lib.sh"
suite="$RINGPATCH_SOURCE_DIR/scripts/sweep/run_suite.sh"
short=(-- --set run.orbits=0.003 --set gravity.enabled=false --set output.checkpoint_every=40.0)
bash "$suite" A-M1-poly --out "$work/s" --jobs 2 "${short[@]}" > "$work/first.log" 2>&1 ||
  { fail "run_suite A-M1-poly"; cat "$work/first.log"; }
finished=$(ls "$work"/s/*/done 2> /dev/null | wc -l)
[ "$finished" = 7 ] && pass "7 runs of A-M1-poly finished" || fail "expected 7 finished runs, found $finished"
grep -q "scale small: patch 353.6 x 883.9 m -> 88.4 x 221.0 m" "$work/first.log" &&
  pass "--scale small says what it changed" || fail "no scale note in the log"
# Row A-M1-poly-4 of Table 3.1: merge 0.175 v_esc, frag 1, 100 Pa, radii 0.8-1.2 m.
param() { h5dump -a "/RunParameters/$1" "$work/s/A-M1-poly-4/checkpoint_00000.h5" | sed -n 's/ *(0): //p' | tr -d '"'; }
[ "$(param aggregates.merge_limit)" = 0.175 ] && [ "$(param initial.radius_min)" = 0.8 ] &&
  [ "$(param aggregates.frag_limit)" = 1 ] && pass "A-M1-poly-4 has the row's parameters" ||
  fail "A-M1-poly-4 parameters: merge $(param aggregates.merge_limit), radius_min $(param initial.radius_min)"
# The dissertation's model by default: fixed-speed limits, every contact decided, no splits.
[ "$(param aggregates.model)" = perrine2011 ] && [ "$(param aggregates.limit_units)" = v_esc_fiducial ] &&
  [ "$(param aggregates.remainder)" = one_body ] && pass "the suite runs aggregates.model = perrine2011" ||
  fail "A-M1-poly-4 model $(param aggregates.model), limit_units $(param aggregates.limit_units)"
bash "$suite" A-M1-poly --out "$work/s" "${short[@]}" > "$work/again.log" 2>&1
[ "$(grep -c 'finished already, skipped' "$work/again.log")" = 7 ] && pass "a second call skips all 7" ||
  { fail "second call did not skip"; cat "$work/again.log"; }
# A-F-poly-3 is the same simulation as A-M1-poly-6 (same_as): linked to it, not run again.
bash "$suite" A-F-poly-3 --out "$work/s" "${short[@]}" > "$work/dup.log" 2>&1
[ "$(readlink "$work/s/A-F-poly-3")" = A-M1-poly-6 ] && grep -q "A-M1-poly-6: finished already" "$work/dup.log" &&
  pass "A-F-poly-3 = A-M1-poly-6 runs once" || { fail "duplicate rows"; cat "$work/dup.log"; }
# A run stopped before its end (the wall-clock limit: exit 75) continues from its checkpoint.
bash "$suite" A-M1-poly-2 --out "$work/r" "${short[@]}" --set run.max_wall_seconds=1e-6 > "$work/stop.log" 2>&1
code=$?
[ $code = 75 ] && [ ! -e "$work/r/A-M1-poly-2/done" ] && grep -q "run again to continue" "$work/stop.log" &&
  pass "a stopped run reports exit 75" || { fail "stop: exit $code"; cat "$work/stop.log"; }
bash "$suite" A-M1-poly-2 --out "$work/r" "${short[@]}" > "$work/resume.log" 2>&1
grep -q "from checkpoint .*(step 1)" "$work/r/A-M1-poly-2/run.log" && [ -e "$work/r/A-M1-poly-2/done" ] &&
  pass "and finishes from its checkpoint when run again" || { fail "resume"; cat "$work/r/A-M1-poly-2/run.log"; }
bash "$suite" Z-none --out "$work/z" > "$work/none.log" 2>&1
code=$?
[ $code = 64 ] && grep -q "no run 'Z-none'" "$work/none.log" && pass "unknown suite refused (exit 64)" ||
  fail "unknown suite: exit $code"

# The SLURM array: one task per row; USR1 (SLURM's warning before the limit) stops and requeues.
mkdir -p "$work/bin"
printf '#!/usr/bin/env bash\nshift\nexec "$@"\n' > "$work/bin/srun"  # drops --ntasks=N
printf '#!/usr/bin/env bash\necho "$@" > %q\n' "$work/requeued" > "$work/bin/scontrol"
chmod +x "$work/bin/srun" "$work/bin/scontrol"
bash "$RINGPATCH_SOURCE_DIR/scripts/sweep/slurm_array.sh" A-M1-poly --scale small --out "$work/a" \
  -- --set run.orbits=0.3 --set gravity.enabled=false --set output.checkpoint_every=200.0 > "$work/a.sbatch"
bash -n "$work/a.sbatch" && grep -q "^#SBATCH --array=0-6$" "$work/a.sbatch" &&
  pass "slurm_array.sh writes a 7-task array" || fail "slurm script: $(head -5 "$work/a.sbatch")"
PATH="$work/bin:$PATH" SLURM_ARRAY_JOB_ID=41 SLURM_ARRAY_TASK_ID=3 bash "$work/a.sbatch" > "$work/task.log" 2>&1 &
task=$!
for _ in $(seq 100); do [ -e "$work/a/A-M1-poly-4/checkpoint_00001.h5" ] && break; sleep 0.1; done
kill -USR1 $task
wait $task
code=$?
[ $code = 75 ] && grep -q "^requeue 41_3$" "$work/requeued" 2> /dev/null && [ ! -e "$work/a/A-M1-poly-4/done" ] &&
  pass "a signalled task stops its run (exit 75) and requeues itself" ||
  { fail "signalled task: exit $code"; cat "$work/task.log"; }
PATH="$work/bin:$PATH" SLURM_ARRAY_JOB_ID=41 SLURM_ARRAY_TASK_ID=3 bash "$work/a.sbatch" > "$work/task2.log" 2>&1
[ -e "$work/a/A-M1-poly-4/done" ] && grep -q "from checkpoint" "$work/a/A-M1-poly-4/run.log" &&
  pass "the requeued task finishes from the checkpoint" || { fail "requeued task"; cat "$work/task2.log"; }
finish
