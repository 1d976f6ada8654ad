#!/usr/bin/env bash
# Non-interacting physics gives bitwise identical particle states on 1, 2 and 3 ranks,
# and the random initial conditions do not depend on the rank count.
source "$(dirname "$0")/lib.sh"
for np in 1 2 3; do
  rp "$np" run "$tiny" --set run.orbits=1.5 --output "$work/np$np" > "$work/np$np.log" 2>&1 ||
    { fail "run on $np ranks"; cat "$work/np$np.log"; }
done
last=$(ls "$work/np1" | grep snapshot_ | sort | tail -1)
[ "$last" != "snapshot_00000.h5" ] || fail "the run wrote no final snapshot"
grep -q "steps of" "$work/np1.log" || fail "no summary line"
for np in 2 3; do
  same_particles "$work/np1/snapshot_00000.h5" "$work/np$np/snapshot_00000.h5" "initial state np=1 vs np=$np"
  same_particles "$work/np1/$last" "$work/np$np/$last" "final state np=1 vs np=$np"
done
# The final state really moved: it differs from the initial one.
if h5diff -q "$work/np1/snapshot_00000.h5" "$work/np1/$last" /PartType1/Coordinates /PartType1/Coordinates; then
  fail "final coordinates equal the initial ones"
fi
finish
