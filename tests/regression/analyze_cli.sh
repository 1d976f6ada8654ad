#!/usr/bin/env bash
# `ringpatch analyze` from the command line (issue 6): one row per snapshot with the DESIGN.md
# columns, the same table on 1 and 2 ranks (snapshots shared out; the .h5 twin's bodies, local
# optical depth histograms and wake maps too), the time averages with --equilibrium-start, and a
# missing snapshot or a bad option refused without writing anything.
source "$(dirname "$0")/lib.sh"
scene="$RINGPATCH_SOURCE_DIR/params/fig2_1.toml"
rp 0 run "$scene" --set run.orbits=0.05 --set output.snapshot_every=515.0 --output "$work/run" \
  > "$work/run.log" 2>&1 || { fail "run"; cat "$work/run.log"; }
snaps=("$work"/run/snapshot_*.h5)
rp 0 analyze "${snaps[@]}" --out "$work/one.csv" --equilibrium-start 0.02 --rays 20000 \
  > "$work/one.log" 2>&1 || { fail "analyze on 1 rank"; cat "$work/one.log"; }
rp 2 analyze "${snaps[@]}" --out "$work/two.csv" --rays 20000 > "$work/two.log" 2>&1 ||
  { fail "analyze on 2 ranks"; cat "$work/two.log"; }
rp 0 analyze "${snaps[@]}" --out "$work/maps1.csv" --rays 2000 --maps > /dev/null 2>&1 &&
  rp 2 analyze "${snaps[@]}" --out "$work/maps2.csv" --rays 2000 --maps > /dev/null 2>&1 ||
  fail "analyze --maps on 1 and 2 ranks"
same=1
for d in /Bodies/Radius /Bodies/Time /GravitationalBodies/Members /Analysis/TauDynHistogram \
  /Wakes/PowerSpectrum /Wakes/Autocorrelation; do
  h5diff "$work/maps1.h5" "$work/maps2.h5" "$d" > /dev/null 2>&1 || { same=0; echo "  differs: $d"; }
done
[ $same = 1 ] && pass "bodies, tau histograms and wake maps the same on 1 and 2 ranks" ||
  fail "the .h5 twins of 1 and 2 ranks differ"
header=$(head -1 "$work/one.csv")
contract="time,orbits,n_particles,free_percent,n_aggregates,r_max,alpha,alpha_err,tau_phys,tau_dyn,scale_height,sigma_x,sigma_y,sigma_z,filling_factor,toomre_q"
[[ $header == "$contract"* ]] && pass "columns of the DESIGN.md contract" || fail "header: $header"
rows=$(($(wc -l < "$work/one.csv") - 1))
[ "$rows" = "${#snaps[@]}" ] && pass "$rows rows for ${#snaps[@]} snapshots" || fail "$rows rows for ${#snaps[@]} snapshots"
cmp -s "$work/one.csv" "$work/two.csv" && pass "the same table on 1 and 2 ranks" ||
  { fail "1 and 2 ranks differ"; diff "$work/one.csv" "$work/two.csv" | head -4; }
grep -q "^free_percent," "$work/one_averages.csv" && grep -q "time averages from orbit 0.02" "$work/one.log" &&
  pass "time averages written and printed" || fail "no averages"
h5dump -d /Analysis/free_percent "$work/one.h5" > /dev/null 2>&1 && h5dump -a /Analysis/Averages/alpha "$work/one.h5" > /dev/null 2>&1 &&
  pass "the .h5 twin has the columns and averages" || fail "no /Analysis in one.h5"
# Aggregates appear within 0.05 orbit in this scene: the last row counts some.
last_aggregates=$(tail -1 "$work/one.csv" | cut -d, -f5)
awk -v n="$last_aggregates" 'BEGIN {exit !(n > 0)}' && pass "$last_aggregates aggregates in the last row" ||
  fail "no aggregates in the last row ($last_aggregates)"
rp 0 analyze "${snaps[0]}" "$work/none.h5" --out "$work/bad.csv" > "$work/bad.log" 2>&1
code=$?
[ $code = 66 ] && grep -q "none.h5' does not exist" "$work/bad.log" && [ ! -e "$work/bad.csv" ] &&
  pass "a missing snapshot: exit 66, nothing written" || { fail "missing snapshot: exit $code"; cat "$work/bad.log"; }
rp 0 analyze "${snaps[0]}" --out "$work/bad2.csv" --bodies some > "$work/bad2.log" 2>&1
code=$?
[ $code = 64 ] && grep -q "expected all, aggregates or none" "$work/bad2.log" && [ ! -e "$work/bad2.csv" ] &&
  pass "--bodies some: exit 64, nothing written" || { fail "--bodies some: exit $code"; cat "$work/bad2.log"; }
finish
