#!/usr/bin/env bash
# `ringpatch convert`: a snapshot with aggregates written as a pkdgrav ss file and read
# back gives the same particles (double precision: to a few ulp of the unit conversion; reduced
# floats: to float precision, positions, masses and radii only) and the same aggregate membership;
# the read-back file starts a run with the same aggregates; a damaged ss file is refused by name.
source "$(dirname "$0")/lib.sh"
scene="$RINGPATCH_SOURCE_DIR/params/fig2_1.toml"
rp 0 run "$scene" --set run.orbits=0.05 --output "$work/run" > "$work/run.log" 2>&1 ||
  { fail "run"; cat "$work/run.log"; }
last=$(ls "$work"/run/snapshot_*.h5 | sort | tail -1)
rp 0 convert "$last" "$work/a.ss" > /dev/null && rp 0 convert "$work/a.ss" "$work/back.h5" --params "$scene" > /dev/null ||
  fail "convert h5 -> ss -> h5"
size=$(stat -c %s "$work/a.ss")
[ "$size" = $((16 + 200 * 96)) ] && pass "standard ss file: 16 + 200 x 96 bytes" || fail "ss size $size"
for set in Coordinates Velocities Masses Radii Spins; do
  h5diff -p 1e-14 "$last" "$work/back.h5" "/PartType1/$set" "/PartType1/$set" > /dev/null &&
    pass "$set back to 1e-14" || fail "$set differs: $(h5diff -p 1e-14 "$last" "$work/back.h5" "/PartType1/$set" "/PartType1/$set" | head -3)"
done
h5diff "$last" "$work/back.h5" /PartType1/AggregateIDs /PartType1/AggregateIDs > /dev/null &&
  pass "aggregate membership back exactly" || fail "AggregateIDs differ"
rp 0 convert "$last" "$work/r.ss" --reduced > /dev/null && rp 0 convert "$work/r.ss" "$work/r.h5" --params "$scene" > /dev/null ||
  fail "reduced convert"
for set in Coordinates Masses Radii; do
  h5diff -p 1e-6 "$last" "$work/r.h5" "/PartType1/$set" "/PartType1/$set" > /dev/null &&
    pass "reduced: $set back to float precision" || fail "reduced $set differs"
done
bodies=$(h5dump -H -d /Aggregates/AggregateIDs "$last" | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\) ).*/\1/p')
rp 0 run "$scene" --set initial.source=file --set "initial.file=$work/back.h5" --set run.orbits=0 \
  --output "$work/again" > "$work/again.log" 2>&1 || { fail "run from the converted file"; cat "$work/again.log"; }
again=$(h5dump -H -d /Aggregates/AggregateIDs "$work/again/snapshot_00000.h5" | sed -n 's/.*DATASPACE  SIMPLE { ( \([0-9]*\) ).*/\1/p')
[ -n "$bodies" ] && [ "$bodies" = "$again" ] && pass "a run from the converted file has the same $bodies aggregates" ||
  fail "aggregates: $bodies before, ${again:-none} after"
head -c 1000 "$work/a.ss" > "$work/cut.ss"
rp 0 convert "$work/cut.ss" "$work/cut.h5" > "$work/cut.log" 2>&1
code=$?
[ $code = 66 ] && grep -q "cut.ss': the header promises 200 standard records" "$work/cut.log" && [ ! -e "$work/cut.h5" ] &&
  pass "a truncated ss file: exit 66, named, nothing written" || { fail "truncated: exit $code"; cat "$work/cut.log"; }
finish
