#!/usr/bin/env bash
# A run of 2n steps equals n steps + checkpoint + restart + n steps, bit for bit, with np=1 and
# np=2, and a restart may change the rank count.
source "$(dirname "$0")/lib.sh"
n=257
half="run.t_end=$((n * 100)).0"
full="run.t_end=$((2 * n * 100)).0"
rp 1 run "$tiny" --set "$full" --output "$work/straight" > "$work/straight.log" 2>&1 || fail "straight run"
reference=$(ls "$work/straight"/snapshot_*.h5 | sort | tail -1)
for case in "1 1" "2 2" "2 1" "1 3"; do
  set -- $case
  dir="$work/split_$1_$2"
  rp "$1" run "$tiny" --set "$half" --output "$dir" > "$dir.log" 2>&1 || fail "first half on $1 ranks"
  [ -f "$dir/checkpoint_00000.h5" ] || fail "no checkpoint after the first half ($1 ranks)"
  rp "$2" run "$tiny" --set "$full" --output "$dir" --restart auto > "$dir.restart.log" 2>&1 ||
    { fail "restart on $2 ranks"; cat "$dir.restart.log"; }
  grep -q "from checkpoint" "$dir.restart.log" || fail "restart did not use the checkpoint"
  final=$(ls "$dir"/snapshot_*.h5 | sort | tail -1)
  same_particles "$reference" "$final" "2n steps vs n (np=$1) + restart + n (np=$2)"
done
# With self-gravity the tree is built in particle-id order and a restart on the same rank count
# adopts the checkpoint's domain cuts: still bit for bit, on 1 and on 2 ranks (48 steps, so the
# cost-balance checks at steps 16, 32 and 48 happen on both sides of the checkpoint).
gravity=(--set gravity.enabled=true --set patch.replicas=1)
for np in 1 2; do
  rp "$np" run "$tiny" "${gravity[@]}" --set run.t_end=4800.0 --output "$work/g_straight$np" > /dev/null 2>&1 ||
    fail "gravity run ($np ranks)"
  rp "$np" run "$tiny" "${gravity[@]}" --set run.t_end=2500.0 --output "$work/g_split$np" > /dev/null 2>&1 ||
    fail "gravity first part ($np ranks)"
  rp "$np" run "$tiny" "${gravity[@]}" --set run.t_end=4800.0 --output "$work/g_split$np" --restart auto > /dev/null 2>&1 ||
    fail "gravity restart ($np ranks)"
  same_particles "$(ls "$work"/g_straight$np/snapshot_*.h5 | sort | tail -1)" \
    "$(ls "$work"/g_split$np/snapshot_*.h5 | sort | tail -1)" "self-gravity: 48 steps vs 25 + restart + 23 (np=$np)"
done

# With aggregates (Fig. 2.1's scene: 200 particles that stick, spin and break, here with
# self-gravity): the bodies travel in the checkpoint's /Aggregates group and the members are placed
# from them every step, so the restart continues the bodies and their members bit for bit (the
# C++ test Aggregates.RunFromTheStateOfAnyStepContinuesBitForBit does so for one body across the
# radial boundary; this is the command-line path, on 1 and 2 ranks). It checks the file round
# trip of the bodies; the round-off fault of members placed across a boundary that the C++ test
# found does not show here (this case passes on the code before that fix too).
bodies=("$here/../../params/fig2_1.toml" --set gravity.enabled=true --set output.snapshot_every=8000.0)
for np in 1 2; do
  rp "$np" run "${bodies[@]}" --set run.t_end=8000.0 --output "$work/a_straight$np" > /dev/null 2>&1 ||
    fail "aggregates run ($np ranks)"
  rp "$np" run "${bodies[@]}" --set run.t_end=4000.0 --output "$work/a_split$np" > /dev/null 2>&1 ||
    fail "aggregates first part ($np ranks)"
  rp "$np" run "${bodies[@]}" --set run.t_end=8000.0 --output "$work/a_split$np" --restart auto \
    > "$work/a_split$np.restart.log" 2>&1 || fail "aggregates restart ($np ranks)"
  a=$(ls "$work"/a_straight$np/snapshot_*.h5 | sort | tail -1)
  b=$(ls "$work"/a_split$np/snapshot_*.h5 | sort | tail -1)
  same_particles "$a" "$b" "aggregates: 1600 steps vs 800 + restart + 800 (np=$np)"
  bonded=$(h5dump -d /Aggregates/NumMembers "$a" | sed -n 's/^ *([0-9]*): //p' | tr -d ' ' | tr ',' '\n' |
    awk '{n += $1} END {print n + 0}')
  [ "$bonded" -gt 20 ] || fail "aggregates: only $bonded particles bonded at the end (np=$np)"
  if h5diff -q "$a" "$b" /Aggregates /Aggregates; then
    pass "aggregates: /Aggregates equal after the restart ($bonded particles bonded, np=$np)"
  else
    fail "aggregates: /Aggregates differ after the restart (np=$np)"
  fi
done

# An explicit checkpoint path works too.
dir="$work/explicit"
rp 1 run "$tiny" --set "$half" --output "$dir" > /dev/null 2>&1
rp 1 run "$tiny" --set "$full" --output "$dir" --restart "$dir/checkpoint_00000.h5" > /dev/null 2>&1 ||
  fail "restart from an explicit checkpoint"
same_particles "$reference" "$(ls "$dir"/snapshot_*.h5 | sort | tail -1)" "restart from an explicit path"

# A cadence shortened at the restart holds from the restart on: a first half that would checkpoint
# only after 1e9 s, continued with a checkpoint every 1000 s (10 steps) over n steps.
dir="$work/cadence"
rp 1 run "$tiny" --set "$half" --set output.checkpoint_every=1e9 --output "$dir" > /dev/null 2>&1 ||
  fail "cadence: first half"
before=$(ls "$dir"/checkpoint_*.h5 | wc -l)
rp 1 run "$tiny" --set "$full" --set output.checkpoint_every=1000.0 --output "$dir" --restart auto \
  > /dev/null 2>&1 || fail "cadence: restart"
new=$(($(ls "$dir"/checkpoint_*.h5 | wc -l) - before))
if [ "$new" -ge $((n / 10)) ]; then
  pass "checkpoint_every shortened at the restart: $new checkpoints in the $n steps after it"
else
  fail "checkpoint_every shortened at the restart: $new checkpoints in the $n steps after it, expected $((n / 10))"
fi
finish
