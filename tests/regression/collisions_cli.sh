#!/usr/bin/env bash
# Collisions from the command line: the same final state on 1, 2 and 3 ranks (every pair is
# computed canonically, so cross-rank and periodic-image collisions round alike), a restart that
# continues bit for bit, the overlap census in the progress line and in /Collisions of every
# snapshot, and the collision log tables.
source "$(dirname "$0")/lib.sh"
coll=(--set collisions.enabled=true --set run.orbits=0.3 --set output.log_every=50
  --set output.collision_log=true --set output.snapshot_every=2500.0)
for np in 1 2 3; do
  rp "$np" run "$tiny" "${coll[@]}" --output "$work/np$np" > "$work/np$np.log" 2>&1 ||
    { fail "collisions on $np ranks"; cat "$work/np$np.log"; }
done
last=$(ls "$work/np1" | grep snapshot_ | sort | tail -1)
for np in 2 3; do same_particles "$work/np1/$last" "$work/np$np/$last" "collisions: np=1 vs np=$np"; done

# The progress line carries the census, the summary the module's figures.
grep -q "overlaps 0 (deepest" "$work/np2.log" && pass "census in the progress line" ||
  fail "no overlap census in the progress line"
total=$(sed -n 's/^collisions: \([0-9]*\) in.*/\1/p' "$work/np2.log")
[ -n "$total" ] && [ "$total" -gt 0 ] && pass "$total collisions on 2 ranks" || fail "no collisions resolved"

# /Collisions in the snapshots; the logs hold every collision exactly once.
h5dump -a /Collisions/OverlapCount "$work/np2/$last" > /dev/null 2>&1 && pass "census in the snapshot" ||
  fail "no /Collisions group in $last"
logged=0
for f in "$work"/np2/collision_log_*.h5; do
  n=$(h5dump -a /Collisions/Count "$f" | grep -A1 DATA | tail -1 | sed 's/.*://' | tr -dc 0-9)
  logged=$((logged + n))
done
[ "$logged" = "$total" ] && pass "collision logs hold $logged = $total events" ||
  fail "collision logs hold $logged events, the run resolved $total"
for np in 1 3; do
  t1=$(sed -n 's/^collisions: \([0-9]*\) in.*/\1/p' "$work/np$np.log")
  [ "$t1" = "$total" ] && pass "np=$np resolved the same $total collisions" ||
    fail "np=$np resolved $t1 collisions, np=2 $total"
done

# Half the run, a restart, the other half: bitwise the run in one go.
restart_continues 2 "$work/np2/$last" "collisions: restart continues bit for bit" 0.15 \
  "$tiny" "${coll[@]}"
finish
