#!/usr/bin/env bash
# Aggregates from the command line: a run whose particles stick and break writes
# /Aggregates and AggregateIDs; the same run on 1, 2 and 3 ranks ends in the same bits (bodies
# whose members sit on several ranks included); half a run + restart continues bit for bit
# (particles and bodies); a snapshot read back as initial conditions reproduces the aggregates
# exactly; contradictory limits are refused with a clear message.
source "$(dirname "$0")/lib.sh"
scene="$RINGPATCH_SOURCE_DIR/params/fig2_1.toml"
args=(--set run.orbits=0.1 --set output.snapshot_every=1029.0 --set output.log_every=500)
rp 0 run "$scene" "${args[@]}" --output "$work/full" > "$work/full.log" 2>&1 ||
  { fail "aggregates run"; cat "$work/full.log"; }
last=$(ls "$work/full" | grep snapshot_ | sort | tail -1)
bodies=$(h5dump -H -d /Aggregates/AggregateIDs "$work/full/$last" | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\) ).*/\1/p')
[ -n "$bodies" ] && [ "$bodies" -gt 5 ] && pass "$bodies aggregates in $last" ||
  fail "expected aggregates in $last, found '${bodies:-none}'"
grep -q "^aggregates: .* merges" "$work/full.log" && pass "aggregate summary printed" ||
  fail "no aggregate summary"
h5dump -a /Collisions/FrozenOverlapCount "$work/full/$last" > /dev/null 2>&1 &&
  pass "frozen overlaps counted in /Collisions" || fail "no FrozenOverlapCount in $last"

# Half the run, a restart, the other half: bitwise the run in one go, bodies included.
restart_continues 0 "$work/full/$last" "aggregates: restart continues bit for bit" 0.05 \
  "$scene" "${args[@]}"
h5diff -q "$work/full/$last" "$work/half/$resumed" /Aggregates /Aggregates &&
  pass "aggregates: /Aggregates after the restart equal" || fail "aggregates: /Aggregates differ after restart"

# A snapshot as initial conditions: the same bodies, bit for bit.
rp 0 run "$scene" --set initial.source=file --set "initial.file=$work/full/$last" \
  --set run.orbits=0 --output "$work/again" > "$work/again.log" 2>&1 ||
  { fail "snapshot as initial file"; cat "$work/again.log"; }
h5diff -q "$work/full/$last" "$work/again/snapshot_00000.h5" /Aggregates /Aggregates &&
  pass "a snapshot read back reproduces its aggregates exactly" ||
  { fail "aggregates read back differ"; h5diff -r "$work/full/$last" "$work/again/snapshot_00000.h5" /Aggregates /Aggregates | head -5; }
h5diff -q "$work/full/$last" "$work/again/snapshot_00000.h5" /PartType1/AggregateIDs /PartType1/AggregateIDs &&
  pass "and its AggregateIDs" || fail "AggregateIDs read back differ"

# Several ranks: the same bits (no self-gravity here, so nothing depends on the rank count).
for np in 2 3; do
  rp "$np" run "$scene" "${args[@]}" --output "$work/np$np" > "$work/np$np.log" 2>&1 ||
    { fail "aggregates on $np ranks"; cat "$work/np$np.log"; }
  same_particles "$work/full/$last" "$work/np$np/$last" "aggregates: np=1 vs np=$np"
  h5diff -q "$work/full/$last" "$work/np$np/$last" /Aggregates /Aggregates &&
    pass "aggregates: /Aggregates np=1 vs np=$np" || fail "aggregates: /Aggregates differ on $np ranks"
done

# Refusal: frag_limit below merge_limit.
rp 0 run "$scene" --set aggregates.frag_limit=0.1 --output "$work/bad" > "$work/bad.log" 2>&1
code=$?
[ "$code" = 78 ] && grep -q "frag_limit = 0.100000 is below aggregates.merge_limit" "$work/bad.log" &&
  pass "frag_limit < merge_limit refused (exit 78)" || { fail "frag < merge: exit $code"; cat "$work/bad.log"; }
[ ! -e "$work/bad" ] && pass "nothing written for a refused run" || fail "a refused run left $work/bad"
finish
