#!/usr/bin/env bash
# Rigid aggregates on 1-4 ranks without self-gravity: bodies across domain cuts, across the
# sheared radial boundary, longer than half the patch, holding every particle, with ranks left
# empty, merging and liberating across ranks; the final states must be the same bits on every
# rank count, isolated bodies must stay rigid on Hill's epicycles, and a restart on 2 ranks
# continues bit for bit. Scenes and physics checks: aggregate_scenes.py (needs numpy and h5py).
source "$(dirname "$0")/lib.sh"
params="$here/params/aggregates_ranks.toml"
scenes="$here/aggregate_scenes.py"
py=${RINGPATCH_PYTHON:-$RINGPATCH_SOURCE_DIR/.venv/bin/python}
[ -x "$py" ] || py=python3
if ! "$py" -c "import h5py, numpy" 2> /dev/null; then
  fail "no Python with h5py and numpy ($py); set RINGPATCH_PYTHON"
  finish
fi
ranks=(1 2 3 4)

# run_ranks NP DIR ARGS...: `run` on NP ranks (mpirun even for 1) into DIR; a hang is a failure.
run_ranks() {
  local np=$1 dir=$2
  shift 2
  timeout -k 10 120 "$MPIEXEC" -np "$np" --oversubscribe "$RINGPATCH_EXE" run "$params" "$@" \
    --output "$dir" > "$dir.log" 2>&1
}

# same_aggregates A B WHAT: the same bodies bit for bit (every /Aggregates value and each body's
# members), rows matched by AggregateIDs: their order is not part of the file format.
same_aggregates() {
  local a=$1 b=$2 what=$3
  if "$py" "$scenes" same_bodies "$a" "$b"; then
    h5diff -q "$a" "$b" /Aggregates /Aggregates > /dev/null 2>&1 && pass "$what" ||
      pass "$what (the same bodies in another row order)"
  else
    fail "$what: bodies differ"
  fi
}

# scene CASE NAME: the scene's initial file, its run on every rank count, the rank distribution
# (ORB cuts of the final checkpoint, particles at the start and at the end), and the final
# snapshot of every rank count against np=1, /PartType1 and /Aggregates bit for bit.
scene() {
  local case=$1 name=$2 np
  "$py" "$scenes" write "$name" "$work/$name.h5" || { fail "$case: writing the scene"; return; }
  mkdir -p "$work/$name"
  for np in "${ranks[@]}"; do
    run_ranks "$np" "$work/$name/np$np" --set "initial.file=$work/$name.h5"
    code=$?
    if [ "$code" != 0 ]; then
      fail "$case np=$np: the run failed (exit $code; 124 is the 120 s timeout: a hang)"
      tail -20 "$work/$name/np$np.log"
      continue
    fi
    echo "$case np=$np start (final cuts): $("$py" "$scenes" ranks "$work/$name/np$np/checkpoint_00000.h5" "$work/$name.h5")"
    echo "$case np=$np end:                $("$py" "$scenes" ranks "$work/$name/np$np/checkpoint_00000.h5")"
  done
  last=$(ls "$work/$name/np1" 2> /dev/null | grep snapshot_ | sort | tail -1)
  [ -n "$last" ] && [ "$last" != snapshot_00000.h5 ] || { fail "$case: np=1 wrote no final snapshot"; return; }
  for np in "${ranks[@]:1}"; do
    [ -e "$work/$name/np$np/$last" ] || { fail "$case np=$np: no $last"; continue; }
    same_particles "$work/$name/np1/$last" "$work/$name/np$np/$last" "$case: /PartType1 np=1 vs np=$np"
    same_aggregates "$work/$name/np1/$last" "$work/$name/np$np/$last" "$case: /Aggregates np=1 vs np=$np"
  done
}

# physics CASE NAME: rigidity, Hill's epicycle, P_y and spin of the scene's bodies (every rank).
physics() {
  local case=$1 name=$2 np
  for np in "${ranks[@]}"; do
    [ -e "$work/$name/np$np/$last" ] || continue
    "$py" "$scenes" check "$name" "$work/$name.h5" "$work/$name/np$np/$last" &&
      pass "$case np=$np: isolated body rigid, on its epicycle, P_y and spin kept" ||
      fail "$case np=$np: physics of the isolated body"
  done
}

# summary_counts LOG: "MERGES LIBERATIONS" from the run's aggregates summary line.
summary_counts() {
  sed -n 's/^aggregates: .*; \([0-9]*\) merges, \([0-9]*\) liberations by impact.*/\1 \2/p' "$1"
}

scene "1 straddling a cut" straddle_cut
physics "1 straddling a cut" straddle_cut
scene "2 across x = lx/2 and a cut" radial_boundary
physics "2 across x = lx/2 and a cut" radial_boundary
scene "3 longer than ly/2" long_body
physics "3 longer than ly/2" long_body
scene "4 one body of all" one_body
physics "4 one body of all" one_body

# 5: three particles on up to four ranks; the free one sticks to the pair.
scene "5 empty rank" empty_rank
for np in "${ranks[@]}"; do
  log="$work/empty_rank/np$np.log"
  [ -e "$work/empty_rank/np$np/$last" ] || continue
  read -r merges liberations <<< "$(summary_counts "$log")"
  [ "${merges:-0}" = 1 ] && [ "${liberations:-x}" = 0 ] && pass "5 empty rank np=$np: 1 merge" ||
    fail "5 empty rank np=$np: expected 1 merge and 0 liberations, got '${merges:-} ${liberations:-}'"
  "$py" "$scenes" momentum "$work/empty_rank.h5" "$work/empty_rank/np$np/$last" &&
    pass "5 empty rank np=$np: total P_y conserved through the merge" ||
    fail "5 empty rank np=$np: total P_y"
done
counts=$("$py" "$scenes" ranks "$work/empty_rank/np4/checkpoint_00000.h5" 2> /dev/null)
[[ "$counts" =~ ^particles\ per\ rank\ ([0-9]+\ )*0[\ \;] ]] && pass "5 empty rank: np=4 leaves a rank empty" ||
  fail "5 empty rank: no empty rank on np=4 ($counts)"

# 6: bodies across ranks merging with each other and with particles, and losing members.
scene "6 merges and liberations" events
for np in "${ranks[@]}"; do
  log="$work/events/np$np.log"
  [ -e "$work/events/np$np/$last" ] || continue
  read -r merges liberations <<< "$(summary_counts "$log")"
  [ "${merges:-0}" -gt 0 ] && [ "${liberations:-0}" -gt 0 ] &&
    pass "6 np=$np: $merges merges, $liberations liberations" ||
    fail "6 np=$np: expected merges and liberations, got '${merges:-} ${liberations:-}'"
done

# 7: half the run of scene 6 on 2 ranks, a restart, the other half: the run in one go.
if [ -e "$work/events/np2/$last" ]; then
  orbits=$(sed -n 's/^orbits *= *\([0-9.e-]*\).*/\1/p' "$params")
  half=$(awk -v o="$orbits" 'BEGIN { print o / 2 }')
  restart_continues 2 "$work/events/np2/$last" \
    "7 restart on 2 ranks: /PartType1 continues bit for bit" "$half" "$params" \
    --set "initial.file=$work/events.h5"
  same_aggregates "$work/events/np2/$last" "$work/half/$resumed" \
    "7 restart on 2 ranks: /Aggregates continue bit for bit"
else
  fail "7 restart: no full run of scene 6 on 2 ranks to compare with"
fi
finish
