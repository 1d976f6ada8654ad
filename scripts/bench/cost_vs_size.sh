#!/usr/bin/env bash
# scripts/bench/cost_vs_size.sh [N ...] — cost versus size on the fiducial A-ring patch
# (params/a_ring.toml: gravity theta 0.5 with one replica ring, Borderies collisions, cohesive
# aggregates; Sigma = 500 kg/m^2, R = 1 m), the patch's sides scaled by sqrt(N / 74,615) so that
# the surface density stays the fiducial one (docs/scaling.md). For each N (default 10^4,
# 3*10^4, 10^5, 3*10^5, 10^6) on 1 and 2 ranks, STEPS steps (default 10) from the random initial
# state, with aggregates (the fiducial scene) and without (MODULES="with without" by default):
# particle-steps/s and ms/step of the whole step (the done: line), the collision module's ghosts
# per step, the essential trees gravity sent per step (both: all ranks together), and the largest
# resident set of a rank (GNU time). Then least-squares fits of
# time per step = a + b N log2 N and of memory = m0 + m1 N per case, and the largest N that 24 GiB
# holds at m1 per particle. Prints markdown rows for docs/scaling.md; label `validation`.
# FIT_ONLY=TABLE.md prints only the fits of a table this script printed before.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
fit() {  # fit TABLE.md: the fits of a table printed above (FIT_ONLY=TABLE.md runs only this)
  echo
  echo "Fits (least squares over the sizes, time in relative residuals: t per step = a + b N log2 N; memory per rank = m0 + m1 N / ranks):"
  awk -F'|' '
    $2 ~ /^ *[0-9]+ *$/ {
      n = $2 + 0; np = $3 + 0; agg = $4; gsub(/ /, "", agg); key = agg " " np
      t = n / ($6 + 0); x = n * log(n) / log(2); m = $(NF - 1) * 1048576; y = n / np
      if (!(key in K)) order[++cases] = key
      w = 1 / (t * t)  # relative residuals: every size counts alike
      k = ++K[key]; W[key] += w; SX[key] += w * x; ST[key] += w * t; SXX[key] += w * x * x; SXT[key] += w * x * t
      SY[key] += y; SM[key] += m; SYY[key] += y * y; SYM[key] += y * m
      X[key, k] = x; T[key, k] = t; NP[key] = np
    }
    END {
      for (c = 1; c <= cases; c++) {
        key = order[c]; k = K[key]; if (k < 2) continue
        b = (W[key] * SXT[key] - SX[key] * ST[key]) / (W[key] * SXX[key] - SX[key] * SX[key]); a = (ST[key] - b * SX[key]) / W[key]
        m1 = (k * SYM[key] - SY[key] * SM[key]) / (k * SYY[key] - SY[key] * SY[key]); m0 = (SM[key] - m1 * SY[key]) / k
        worst = 0
        for (i = 1; i <= k; i++) { r = (a + b * X[key, i]) / T[key, i] - 1; if (r < 0) r = -r; if (r > worst) worst = r }
        split(key, f, " ")
        printf "  %s aggregates, %d rank(s): t = %.3g s + %.3g ns x N log2 N (largest misfit %.0f%%); memory %.0f MiB + %.0f bytes per particle held; 24 GiB holds N = %.2g\n",
          f[1], NP[key], a, 1e9 * b, 100 * worst, m0 / 1048576, m1, (24 * 1073741824 - m0 * NP[key]) / m1
      }
    }' "$1"
}
if [ -n "${FIT_ONLY:-}" ]; then
  fit "$FIT_ONLY"
  exit 0
fi
bash scripts/build.sh release > /dev/null
exe=$root/build/release/bin/ringpatch
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(10000 30000 100000 300000 1000000)
steps=${STEPS:-10}
modules=${MODULES:-"with without"}
ranks_list=${RANKS:-"1 2"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
table=$work/table.md
printf '| N | ranks | aggregates | patch (m) | particle-steps/s | s/step | ghosts/step | essential trees kB/step | max RSS per rank (MiB) |\n'
printf '|---:|---:|---|---|---:|---:|---:|---:|---:|\n'
for n in "${sizes[@]}"; do
  scale=$(awk -v n="$n" 'BEGIN {printf "%.6f", sqrt(n / 74615.0)}')
  lx=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 353.6 * s}')
  ly=$(awk -v s="$scale" 'BEGIN {printf "%.3f", 883.9 * s}')
  for agg in $modules; do
    enabled=true
    [ "$agg" = without ] && enabled=false
    for np in $ranks_list; do
      out=$work/run_${n}_${agg}_$np
      launch=()
      [ "$np" -gt 1 ] && launch=(mpirun -np "$np")
      rm -f "$work"/rss.*
      # Each rank's largest resident set, in a file of its own (rank from Open MPI's environment).
      "${launch[@]}" bash -c '/usr/bin/time -f "%M" -o "$0.${OMPI_COMM_WORLD_RANK:-0}" "$@"' \
        "$work/rss" "$exe" run params/a_ring.toml \
        --set patch.lx="$lx" --set patch.ly="$ly" --set aggregates.enabled=$enabled \
        --set run.t_end="$(awk -v s="$steps" 'BEGIN {print 5 * s}')" \
        --set output.snapshot_every=0 --set output.checkpoint_every=0 --set output.log_every=1000000 \
        --output "$out" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
      particles=$(sed -n 's/^done: [0-9]* steps of \([0-9]*\) particles.*/\1/p' "$work/log")
      rate=$(sed -n 's/.*: \([0-9.e+]*\) particle-steps\/s.*/\1/p' "$work/log" | tail -1)
      ghosts=$(sed -n 's/.* and \([0-9.e+]*\) ghosts per step.*/\1/p' "$work/log")
      trees=$(sed -n 's/.*; \([0-9.e+]*\) kB of essential trees.*/\1/p' "$work/log")
      rss=$(cat "$work"/rss.* | awk '{if ($1 > m) m = $1} END {printf "%.1f", m / 1024}')
      awk -v n="$particles" -v np="$np" -v agg="$agg" -v lx="$lx" -v ly="$ly" -v rate="$rate" \
        -v g="${ghosts:-0}" -v kb="${trees:-0}" -v rss="$rss" 'BEGIN {
          printf "| %d | %d | %s | %s x %s | %.3e | %.3f | %.0f | %.0f | %s |\n", n, np, agg, lx, ly, rate, n / rate, g, kb, rss
        }' | tee -a "$table"
      rm -rf "$out"
    done
  done
done
fit "$table"
