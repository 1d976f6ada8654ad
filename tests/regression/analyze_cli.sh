#!/usr/bin/env bash
# `ringpatch analyze` from the command line: one row per snapshot with the contract's
# columns (docs/analysis_tables.md), the same table on 1 and 2 ranks (snapshots shared out; the .h5 twin's bodies, local
# optical depth histograms and wake maps too), the time averages with --equilibrium-start, and a
# missing snapshot or a bad option refused without writing anything; one snapshot shared by 2
# ranks gives the row of one.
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
[[ $header == "$contract"* ]] && pass "columns of the contract (docs/analysis_tables.md)" || fail "header: $header"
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
# One snapshot shared by 2 ranks (--split particles, each reads and measures its part): the row
# of the whole snapshot read on one rank, to rounding (sums in another order), and the same bodies.
last="${snaps[${#snaps[@]}-1]}"
rp 0 analyze "$last" --out "$work/whole.csv" --rays 20000 > /dev/null 2>&1 &&
  rp 2 analyze "$last" --out "$work/split.csv" --rays 20000 --split particles > /dev/null 2>&1 ||
  fail "analyze --split particles"
if awk -F, 'NR == FNR {for (k = 1; k <= NF; ++k) a[FNR, k] = $k; next}
  {for (k = 1; k <= NF; ++k) {
     x = a[FNR, k]; y = $k
     if (x == y) continue
     d = x - y; if (d < 0) d = -d; s = x < 0 ? -x : x
     if (d > 1e-9 * (s > 1 ? s : 1)) {print "  column " k ": " x " vs " y; bad = 1}}}
  END {exit bad}' "$work/whole.csv" "$work/split.csv" &&
  h5diff "$work/whole.h5" "$work/split.h5" /GravitationalBodies/Members > /dev/null 2>&1 &&
  h5diff "$work/whole.h5" "$work/split.h5" /Analysis/TauDynHistogram > /dev/null 2>&1; then
  pass "one snapshot shared by 2 ranks: the row (to 1e-9) and touching groups of 1 rank"
else
  fail "one snapshot on 2 ranks with --split particles differs from 1 rank"
fi
rp 2 analyze "$last" --split rows --out "$work/bad3.csv" > "$work/bad3.log" 2>&1
code=$?
[ $code = 64 ] && grep -q "expected snapshots, particles or auto" "$work/bad3.log" && [ ! -e "$work/bad3.csv" ] &&
  pass "--split rows: exit 64, nothing written" || { fail "--split rows: exit $code"; cat "$work/bad3.log"; }
rp 0 analyze "${snaps[0]}" "$work/none.h5" --out "$work/bad.csv" > "$work/bad.log" 2>&1
code=$?
[ $code = 66 ] && grep -q "none.h5' does not exist" "$work/bad.log" && [ ! -e "$work/bad.csv" ] &&
  pass "a missing snapshot: exit 66, nothing written" || { fail "missing snapshot: exit $code"; cat "$work/bad.log"; }
rp 0 analyze "${snaps[0]}" --out "$work/bad2.csv" --bodies some > "$work/bad2.log" 2>&1
code=$?
[ $code = 64 ] && grep -q "expected all, aggregates or none" "$work/bad2.log" && [ ! -e "$work/bad2.csv" ] &&
  pass "--bodies some: exit 64, nothing written" || { fail "--bodies some: exit $code"; cat "$work/bad2.log"; }
finish
