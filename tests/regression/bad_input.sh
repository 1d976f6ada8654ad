#!/usr/bin/env bash
# Bad input gets its exit code and a one-line message naming the problem, and leaves no partial
# output behind (exit codes: docs/command_line.md).
source "$(dirname "$0")/lib.sh"

# expect CODE PATTERN OUTDIR -- ARGS...: ringpatch exits with CODE, prints one line matching
# PATTERN on stderr, and OUTDIR holds no snapshot, checkpoint or temporary file afterwards.
expect() {
  local code=$1 pattern=$2 out=$3
  shift 4
  local got
  rp 0 "$@" > "$work/stdout" 2> "$work/stderr"
  got=$?
  local lines
  lines=$(wc -l < "$work/stderr")
  if [ "$got" != "$code" ]; then
    fail "$* -> exit $got, expected $code: $(cat "$work/stderr")"
  elif [ "$lines" != 1 ] || ! grep -q -- "$pattern" "$work/stderr"; then
    fail "$* -> message '$(cat "$work/stderr")' does not match '$pattern' in one line"
  elif [ -n "$(find "$out" -name '*.h5' -o -name '*.tmp' 2>/dev/null)" ]; then
    fail "$* -> left files in $out: $(ls "$out")"
  else
    pass "exit $code: $(cat "$work/stderr")"
  fi
}

printf '[patch]\nlx = 60.0\nlyy = 3.0\n' > "$work/typo.toml"
expect 78 "typo.toml:3: unknown key 'patch.lyy' (did you mean 'patch.ly'?)" "$work/o1" -- run "$work/typo.toml" --output "$work/o1"
printf '[run]\ndt = "five"\n' > "$work/type.toml"
expect 78 "type.toml:2: key 'run.dt' expects a real number" "$work/o2" -- run "$work/type.toml" --output "$work/o2"
expect 78 "run.dt.*out of range" "$work/o3" -- run "$tiny" --set run.dt=-5 --output "$work/o3"
expect 78 "did you mean 'run.orbits'" "$work/o3" -- run "$tiny" --set run.orbit=2 --output "$work/o3"
expect 66 "initial.file '$work/none.h5' does not exist" "$work/o4" -- \
  run "$tiny" --set initial.source=file --set "initial.file=$work/none.h5" --output "$work/o4"

# A truncated initial-condition file: a real snapshot cut short.
rp 0 run "$tiny" --set run.orbits=0 --output "$work/ic" > /dev/null 2>&1 || fail "making an IC file"
head -c 4000 "$work/ic/snapshot_00000.h5" > "$work/truncated.h5"
expect 66 "truncated" "$work/o5" -- run "$tiny" --set initial.source=file --set "initial.file=$work/truncated.h5" --output "$work/o5"
# An HDF5 file without the required datasets.
h5copy -i "$work/ic/snapshot_00000.h5" -o "$work/partial.h5" -s /Header -d /Header
expect 66 "missing group '/PartType1'" "$work/o6" -- run "$tiny" --set initial.source=file --set "initial.file=$work/partial.h5" --output "$work/o6"

# An output directory that cannot be created (root ignores permission bits; a file in the way works).
touch "$work/a_file"
expect 74 "cannot create output directory" "$work/a_file" -- run "$tiny" --set run.orbits=0.01 --output "$work/a_file/out"
# Bad restarts and command lines.
expect 66 "checkpoint '$work/nothing.h5' does not exist" "$work/o7" -- run "$tiny" --output "$work/o7" --restart "$work/nothing.h5"
expect 66 "is not a checkpoint" "$work/o8" -- run "$tiny" --output "$work/o8" --restart "$work/ic/snapshot_00000.h5"
expect 66 "parameter file '$work/missing.toml' does not exist" "$work/o9" -- run "$work/missing.toml"
expect 64 "usage error" "$work/o9" -- run "$tiny" --frobnicate
expect 64 "usage error" "$work/o9" --

# A failed write never replaces a good file: block the temporary name and rerun into the directory.
cp "$work/ic/snapshot_00000.h5" "$work/good_copy.h5"
mkdir -p "$work/ic/snapshot_00000.h5.tmp/blocker"
rp 0 run "$tiny" --set run.orbits=0 --output "$work/ic" > /dev/null 2> "$work/stderr"
code=$?
if [ "$code" = 74 ] && cmp -s "$work/ic/snapshot_00000.h5" "$work/good_copy.h5"; then
  pass "exit 74 and the good snapshot survives: $(cat "$work/stderr")"
else
  fail "blocked write gave exit $code ($(cat "$work/stderr")) or damaged the old snapshot"
fi
rm -rf "$work/ic/snapshot_00000.h5.tmp"

# The good IC file is still intact after all of this, and a failed rerun did not replace it.
rp 0 info "$work/ic/snapshot_00000.h5" > /dev/null || fail "the IC file was damaged"
finish
