#!/usr/bin/env bash
# Restarts that survive damage: `--restart auto` continues from the newest checkpoint that reads
# whole, warning about every newer one that does not (bytes changed inside a dataset's data, a
# truncated file, a file without /Checkpoint), and ends in the same state as a run that was never
# damaged; `--restart FILE` of a damaged file fails with exit 74 naming it and the dataset; a
# directory whose checkpoints are all damaged is an error, not a fresh start; the checksums do not
# depend on the rank count nor on the file's layout; output.keep_checkpoints = 2 leaves the 2
# newest. 1 and 2 ranks.
source "$(dirname "$0")/lib.sh"
every=(--set output.checkpoint_every=1000.0)
first=(--set run.t_end=4000.0) # checkpoints 0..3 at 1000..4000 s (steps 10..40)
full=(--set run.t_end=6000.0)

# flip FILE DATASET: changes 8 bytes in the middle of DATASET's data (a contiguous dataset).
flip() {
  local file=$1 dataset=$2 offset size k position byte
  offset=$(h5dump -p -H -d "$dataset" "$file" | sed -n 's/^ *OFFSET \([0-9]*\).*/\1/p' | head -1)
  size=$(h5dump -p -H -d "$dataset" "$file" | sed -n 's/^ *SIZE \([0-9]*\).*/\1/p' | head -1)
  [ -n "$offset" ] && [ -n "$size" ] || { fail "no data offset for $dataset in $file"; return; }
  for k in 0 1 2 3 4 5 6 7; do
    position=$((offset + size / 2 + k))
    byte=$(od -An -tu1 -j "$position" -N1 "$file" | tr -d ' ')
    printf "\\$(printf '%03o' $((byte ^ 0x5a)))" | dd of="$file" bs=1 seek="$position" conv=notrunc 2> /dev/null
  done
}
# checksum FILE DATASET: the dataset's Checksum attribute as h5dump prints it.
checksum() { h5dump -a "$2/Checksum" "$1" | sed -n 's/^ *(0): //p'; }
final() { ls "$1"/snapshot_*.h5 | sort | tail -1; }

rp 2 run "$tiny" "${every[@]}" "${full[@]}" --output "$work/straight" > "$work/straight.log" 2>&1 ||
  fail "uninterrupted run"
reference=$(final "$work/straight")
[ "$(ls "$work/straight"/checkpoint_*.h5 | wc -l)" = 6 ] ||
  fail "keep_checkpoints = 0 (default) should keep all 6 checkpoints: $(ls "$work/straight")"
rp 1 run "$tiny" "${every[@]}" "${first[@]}" --output "$work/first" > "$work/first.log" 2>&1 ||
  fail "first part"

# The same state written from 1 and from 2 ranks carries the same checksums.
same=0
for set in Coordinates Velocities Spins Masses Radii ParticleIDs CanonicalMomentumY; do
  a=$(checksum "$work/first/checkpoint_00003.h5" "/PartType1/$set")
  b=$(checksum "$work/straight/checkpoint_00003.h5" "/PartType1/$set")
  if [ -n "$a" ] && [ "$a" = "$b" ]; then same=$((same + 1)); else fail "$set: checksum $a on 1 rank, $b on 2"; fi
done
[ "$same" = 7 ] && pass "step 40 written on 1 and on 2 ranks: the same 7 /PartType1 checksums"

# restart CASE NP EXPECTED_CHECKPOINT DAMAGED...: --restart auto after damage; the warnings must
# name each damaged file, the run must continue from EXPECTED and end as the uninterrupted run.
restart() {
  local name=$1 np=$2 expected=$3 dir="$work/$1" damaged
  shift 3
  rp "$np" run "$tiny" "${every[@]}" "${full[@]}" --output "$dir" --restart auto > "$dir.log" 2>&1 ||
    { fail "$name: restart failed: $(cat "$dir.log")"; return; }
  for damaged in "$@"; do
    grep -q "warning: --restart auto: .*'$dir/$damaged'.*damaged\|warning: --restart auto: '$dir/$damaged' is not a checkpoint" "$dir.log" ||
      fail "$name: no warning about $damaged: $(head -3 "$dir.log")"
  done
  [ "$(grep -c '^warning: --restart auto' "$dir.log")" = "$#" ] ||
    fail "$name: $(grep -c '^warning: --restart auto' "$dir.log") warnings, expected $#"
  grep -q "from checkpoint $dir/$expected (step" "$dir.log" ||
    { fail "$name: did not continue from $expected: $(grep 'from' "$dir.log")"; return; }
  same_particles "$reference" "$(final "$dir")" "$name: continued from $expected ($np ranks)"
}

cp -r "$work/first" "$work/flipped"
flip "$work/flipped/checkpoint_00003.h5" /PartType1/Coordinates
cmp -s "$work/first/checkpoint_00003.h5" "$work/flipped/checkpoint_00003.h5" && fail "flip changed nothing"
restart flipped 2 checkpoint_00002.h5 checkpoint_00003.h5
grep -q "dataset '/PartType1/Coordinates' does not match its checksum" "$work/flipped.log" ||
  fail "flipped: the warning does not name the dataset: $(head -1 "$work/flipped.log")"

cp -r "$work/first" "$work/truncated"
truncate -s $(($(stat -c %s "$work/truncated/checkpoint_00003.h5") / 2)) "$work/truncated/checkpoint_00003.h5"
flip "$work/truncated/checkpoint_00002.h5" /PartType1/Velocities
restart truncated 1 checkpoint_00001.h5 checkpoint_00003.h5 checkpoint_00002.h5
grep -q "checkpoint_00003.h5' is damaged: HDF5 cannot open it (truncated file" "$work/truncated.log" ||
  fail "truncated: the warning does not say truncated: $(head -1 "$work/truncated.log")"

# A newest file without /Checkpoint (a snapshot under a checkpoint's name) is passed over too.
cp -r "$work/first" "$work/snapshot"
cp "$(final "$work/first")" "$work/snapshot/checkpoint_00004.h5"
restart snapshot 2 checkpoint_00003.h5 checkpoint_00004.h5

# The restart from the whole checkpoint itself gives the same state (--restart FILE).
cp -r "$work/first" "$work/explicit"
rp 1 run "$tiny" "${every[@]}" "${full[@]}" --output "$work/explicit" \
  --restart "$work/explicit/checkpoint_00002.h5" > /dev/null 2>&1 || fail "explicit restart from checkpoint_00002"
same_particles "$(final "$work/flipped")" "$(final "$work/explicit")" "auto after damage = --restart checkpoint_00002.h5"

# The checksums are over values, not bytes: a checkpoint repacked with gzip (chunked, compressed)
# still verifies and continues the same.
h5repack -m 1 -f GZIP=1 "$work/first/checkpoint_00002.h5" "$work/repacked.h5" || fail "h5repack"
h5dump -p -H -d /PartType1/Coordinates "$work/repacked.h5" | grep -q DEFLATE || fail "repack did not compress"
rp 2 run "$tiny" "${every[@]}" "${full[@]}" --output "$work/repacked" --restart "$work/repacked.h5" \
  > "$work/repacked.log" 2>&1 || fail "restart from the repacked checkpoint: $(cat "$work/repacked.log")"
same_particles "$(final "$work/explicit")" "$(final "$work/repacked")" "a gzip-repacked checkpoint verifies and continues the same"

# --restart FILE of a damaged file: exit 74, one line naming the file and the dataset, no output.
cp "$work/first/checkpoint_00003.h5" "$work/damaged.h5"
flip "$work/damaged.h5" /PartType1/Spins
for np in 1 2; do
  out="$work/explicit_damaged$np"
  rp "$np" run "$tiny" "${full[@]}" --output "$out" --restart "$work/damaged.h5" > "$out.log" 2> "$out.err"
  code=$?
  if [ "$code" = 74 ] && grep -q "checkpoint '$work/damaged.h5' is damaged: dataset '/PartType1/Spins'" "$out.err" &&
    [ ! -e "$out" ]; then
    pass "--restart damaged.h5 on $np rank(s): exit 74, $(grep -m1 damaged "$out.err")"
  else
    fail "--restart damaged.h5 on $np rank(s): exit $code, $(cat "$out.err"), output: $(ls "$out" 2>&1)"
  fi
done

# Every checkpoint damaged: an error (exit 74), nothing written, rather than a fresh start.
cp -r "$work/first" "$work/all_damaged"
for f in "$work/all_damaged"/checkpoint_*.h5; do truncate -s 1000 "$f"; done
before=$(ls -l --time-style=full-iso "$work/all_damaged" | md5sum)
rp 2 run "$tiny" "${every[@]}" "${full[@]}" --output "$work/all_damaged" --restart auto > "$work/all_damaged.log" 2>&1
code=$?
if [ "$code" = 74 ] && grep -q "none of the 4 checkpoints in '$work/all_damaged' reads whole" "$work/all_damaged.log" &&
  [ "$(grep -c '^warning: --restart auto' "$work/all_damaged.log")" = 4 ] &&
  [ "$(ls -l --time-style=full-iso "$work/all_damaged" | md5sum)" = "$before" ]; then
  pass "all checkpoints damaged: exit 74 after 4 warnings, the directory untouched"
else
  fail "all checkpoints damaged: exit $code: $(cat "$work/all_damaged.log")"
fi
# No checkpoint at all: --restart auto starts afresh.
rp 1 run "$tiny" "${first[@]}" --output "$work/empty" --restart auto > "$work/empty.log" 2>&1 &&
  grep -q "from random" "$work/empty.log" && pass "no checkpoint: --restart auto starts afresh" ||
  fail "no checkpoint: $(cat "$work/empty.log")"

# output.keep_checkpoints = 2: the 2 newest remain, through a restart too.
keep=(--set output.keep_checkpoints=2)
rp 2 run "$tiny" "${every[@]}" "${keep[@]}" "${full[@]}" --output "$work/keep" > "$work/keep.log" 2>&1 ||
  fail "keep_checkpoints run"
left=$(cd "$work/keep" && echo checkpoint_*.h5)
[ "$left" = "checkpoint_00004.h5 checkpoint_00005.h5" ] && pass "keep_checkpoints = 2: $left" ||
  fail "keep_checkpoints = 2 left: $left"
same_particles "$reference" "$(final "$work/keep")" "keep_checkpoints = 2 changes no result"
rp 1 run "$tiny" "${every[@]}" "${keep[@]}" "${first[@]}" --output "$work/keep_restart" > /dev/null 2>&1 ||
  fail "keep_checkpoints first part"
left=$(cd "$work/keep_restart" && echo checkpoint_*.h5)
[ "$left" = "checkpoint_00002.h5 checkpoint_00003.h5" ] || fail "keep_checkpoints first part left: $left"
rp 2 run "$tiny" "${every[@]}" "${keep[@]}" "${full[@]}" --output "$work/keep_restart" --restart auto > /dev/null 2>&1 ||
  fail "keep_checkpoints restart"
left=$(cd "$work/keep_restart" && echo checkpoint_*.h5)
[ "$left" = "checkpoint_00004.h5 checkpoint_00005.h5" ] && pass "keep_checkpoints = 2 after a restart: $left" ||
  fail "keep_checkpoints = 2 after a restart left: $left"
finish
