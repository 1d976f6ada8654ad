#!/usr/bin/env bash
# scripts/bench/gravity_vs_commit.sh BASE_BIN_DIR [STATE] [ROUNDS] — one self-gravity force
# evaluation of an older build (BASE_BIN_DIR/bench_gravity) against this one, side by side on one
# core (1 rank, OMP_NUM_THREADS=1), alternating, ROUNDS times (default 3), on a saved state
# (default: the late-run state of scripts/bench/late_state.sh) and on bench_gravity's random A-ring start.
# The old build's row is its theta 0.5 hexadecapole (`bench_gravity order`); this build's are
# those of `bench_gravity compare`. Prints per binary ms per evaluation, interactions per
# particle, rms error; the speed ratio of the fastest new row whose rms error is no worse than the
# old one's (per round and the median); and the walk's interaction rate as a fraction of the
# kernels' peak (bench_gravity_kernels, the kernels each row uses).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
base=${1:?usage: gravity_vs_commit.sh BASE_BIN_DIR [STATE] [ROUNDS]}
state=${2:-$(bash "$root/scripts/bench/late_state.sh")}
rounds=${3:-3}
new=$root/build/release/bin
source "$root/scripts/bench/side_by_side.sh"
side_by_side_require gravity_vs_commit "$state" "$base/bench_gravity" "$new/bench_gravity" \
  "$new/bench_gravity_kernels"
side_by_side_start

echo "## kernel peaks (bench_gravity_kernels, one core)"
"$new/bench_gravity_kernels" --benchmark_min_time=0.3 --benchmark_format=csv 2> /dev/null |
  grep '^"BM_' > "$work/kernels.csv"
cut -d, -f1,7 "$work/kernels.csv" | tr -d '"' | sed 's/,/  items\/s = /'

evaluate() {
  local r=$1 who=$2
  if [ "$who" = base ]; then
    "$base/bench_gravity" order "${args[@]}" > "$work/$scene.base.$r"
  else
    "$new/bench_gravity" compare "${args[@]}" > "$work/$scene.new.$r"
  fi
}
for scene in late start; do
  args=(); [ "$scene" = late ] && args=("$state")
  side_by_side_rounds "$rounds" evaluate
done

python3 - "$work" "$rounds" << 'EOF'
import csv, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
peak = {}
for row in csv.reader(open(f"{work}/kernels.csv")):
    peak[row[0]] = float(row[6])  # items_per_second
kernels = {  # the kernels a row's knob uses: particle-particle, particle-cell
    "double": ("BM_ParticleParticle/512", "BM_ParticleCell<4>"),
    "float": ("BM_FloatParticleParticle/512", "BM_FloatParticleCell<4>"),
}
def rows(path):
    out = []
    for line in open(path):
        f = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(f) == 10 and f[1].replace(".", "").isdigit():
            tree, exchange, walk = (float(x) for x in f[9].split("/"))
            out.append(dict(knob=f[0], theta=float(f[1]), order=int(f[4]), ms=float(f[5]),
                            pp=float(f[6]), pc=float(f[7]), rms=float(f[8]), walk=walk))
    return out
def header(path):
    return open(path).readline().strip()
for scene in ("late", "start"):
    print(f"\n## {header(f'{work}/{scene}.base.1')}")
    ratios = {}
    print("| round | binary | setting | ms per evaluation | PP + PC per particle | rms rel. error "
          "| walk ms | walk rate / kernel peak |")
    print("|---|---|---|---|---|---|---|---|")
    for r in range(1, rounds + 1):
        b = [x for x in rows(f"{work}/{scene}.base.{r}") if x["theta"] == 0.5 and x["order"] == 4][0]
        n = int(header(f"{work}/{scene}.base.{r}").split("N = ")[1].split(",")[0])
        def efficiency(x, kind):
            pp, pc = kernels[kind]
            ideal = n * (x["pp"] / peak[pp] + x["pc"] / peak[pc])
            return ideal / (x["walk"] * 1e-3)
        print(f"| {r} | base | theta 0.50 double | {b['ms']:.1f} | {b['pp']:.0f} + {b['pc']:.0f} "
              f"| {b['rms']:.2e} | {b['walk']:.0f} | {efficiency(b, 'double'):.0%} (double kernels) |")
        for x in rows(f"{work}/{scene}.new.{r}"):
            kind = "float" if x["knob"].startswith("float") else "double"
            print(f"| {r} | new | {x['knob']} theta {x['theta']:.2f} | {x['ms']:.1f} "
                  f"| {x['pp']:.0f} + {x['pc']:.0f} | {x['rms']:.2e} | {x['walk']:.0f} "
                  f"| {efficiency(x, kind):.0%} ({kind} kernels) |")
            if x["rms"] <= b["rms"] * 1.0000001:
                key = f"{x['knob']} theta {x['theta']:.2f}"
                ratios.setdefault(key, []).append(b["ms"] / x["ms"])
    print()
    for knob, rs in ratios.items():
        print(f"{scene}: speed ratio base / new [{knob}] at equal-or-better rms error: "
              + ", ".join(f"{q:.2f}" for q in rs) + f"  (median {statistics.median(rs):.2f}x)")
    if ratios:
        best = max(ratios, key=lambda k: statistics.median(ratios[k]))
        print(f"{scene}: BEST {best}: median {statistics.median(ratios[best]):.2f}x")
EOF
