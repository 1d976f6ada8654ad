#!/usr/bin/env bash
# The command line contract: validate, params (and the committed docs/parameters.md is current),
# --dry-run writes nothing, info, orbits = 0 writes only the initial snapshot, the XDMF sidecar
# lists every snapshot, and the progress line carries the fields of
# docs/command_line.md.
source "$(dirname "$0")/lib.sh"

if rp 0 params --markdown | diff -q - "$RINGPATCH_SOURCE_DIR/docs/parameters.md" > /dev/null; then
  pass "docs/parameters.md is current"
else
  fail "docs/parameters.md is stale: regenerate with 'ringpatch params --markdown > docs/parameters.md'"
fi
rp 0 params | grep -q "^patch.ly" || fail "params lists patch.ly"

out=$(rp 0 validate "$tiny" --set run.orbits=2)
echo "$out" | grep -q '^orbits = 2.0 .*--set run.orbits' && pass "validate shows the override and its origin" ||
  fail "validate output: $out"
echo "$out" | grep -q "tiny.toml:6" && pass "validate shows file:line origins" || fail "validate: no file:line origin"
echo "$out" | grep -q "2149 particles" && pass "validate derives the particle count" || fail "validate: no particle count"

rp 0 run "$tiny" --dry-run --output "$work/dry" > "$work/dry.log" 2>&1 || fail "dry run"
[ ! -e "$work/dry" ] && pass "--dry-run writes nothing" || fail "--dry-run created $work/dry"

rp 0 run "$tiny" --set run.orbits=0 --output "$work/zero" > /dev/null 2>&1 || fail "orbits = 0"
[ "$(ls "$work/zero" | grep -c '\.h5$')" = 1 ] && [ -f "$work/zero/snapshot_00000.h5" ] &&
  pass "run.orbits = 0 writes only snapshot_00000.h5" || fail "orbits = 0 wrote: $(ls "$work/zero")"

rp 2 run "$tiny" --set run.orbits=0.5 --set output.snapshot_every=5000.0 --set output.checkpoint_every=10000.0 --set output.log_every=50 \
  --output "$work/series" > "$work/series.log" 2>&1 || fail "series run"
snapshots=$(ls "$work/series" | grep -c '^snapshot_.*\.h5$')
listed=$(grep -c '<Grid Name="snapshot_' "$work/series/snapshots.xmf")
[ "$snapshots" -ge 6 ] && [ "$snapshots" = "$listed" ] && pass "snapshots.xmf lists all $listed snapshots" ||
  fail "$snapshots snapshots, $listed in snapshots.xmf"
# 0.5 orbit = 25733 s: checkpoints at 10000 s, 20000 s and the end.
checkpoints=$(ls "$work/series" | grep -c '^checkpoint_.*\.h5$')
[ "$checkpoints" = 3 ] && pass "output.checkpoint_every wrote 3 checkpoints" || fail "$checkpoints checkpoints, expected 3"
line=$(grep -m1 '^step ' "$work/series.log")
echo "$line" | grep -Eq '^step [0-9]+/[0-9]+  t [0-9.]+ orb  dt [0-9.]+ s  coll [0-9]+  agg [0-9]+  [0-9.]+ ms/step  [0-9.e+]+ p-steps/s  ETA [0-9:]+$' &&
  pass "progress line: $line" || fail "progress line format: $line"
grep -q "particle-steps/s" "$work/series.log" && pass "summary line" || fail "no summary"
info=$(rp 0 info "$work/series/snapshot_00001.h5")
echo "$info" | grep -q "2149 particles" && pass "info: $info" || fail "info: $info"
finish
