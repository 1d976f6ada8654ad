#!/usr/bin/env bash
# scripts/sweep/slurm_array.sh SUITE [--scale small|paper] [--out DIR] [--time H:MM:SS]
#                              [--ranks N] [-- RINGPATCH-ARGS] > SUITE.sbatch
#
# Writes (to stdout) a SLURM job-array script for a suite of params/suites/perrine2011.csv: one
# array task per run, each calling scripts/sweep/run_suite.sh for its row (so runs are resumable
# the same way). SLURM sends SIGUSR1 five minutes before the time limit; the task then drops a
# STOP file into its run folder, ringpatch writes a checkpoint and exits 75, and the task requeues
# itself (scontrol requeue) to continue from there. Submit with `sbatch SUITE.sbatch`.
# Defaults: --scale paper, --out out/suites (relative to the submit folder), --time 24:00:00,
# --ranks 1 (MPI ranks per run, launched with srun).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
usage() { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit "${1:-0}"; }
[ $# -ge 1 ] || usage 64
case $1 in -h|--help) usage 0 ;; esac
suite=$1
shift
scale=paper out="" time_limit=24:00:00 ranks=1 extra=()
while [ $# -gt 0 ]; do
  case $1 in
    --scale) scale=${2:?}; shift 2 ;;
    --out) out=${2:?}; shift 2 ;;
    --time) time_limit=${2:?}; shift 2 ;;
    --ranks) ranks=${2:?}; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "slurm_array.sh: unknown argument '$1' (expected --scale, --out, --time, --ranks or --)" >&2; exit 64 ;;
  esac
done
[[ $ranks =~ ^[1-9][0-9]*$ ]] || { echo "slurm_array.sh: --ranks '$ranks': expected a positive number" >&2; exit 64; }
csv=${RINGPATCH_SUITES:-$root/params/suites/perrine2011.csv}
out=${out:-out/suites}
# One task per distinct simulation (rows that are the same simulation share the first's run).
mapfile -t indices < <(awk -F, -v want="$suite" '/^#/ {next}
  !header { for (k = 1; k <= NF; k++) col[$k] = k; header = 1; next }
  (want == "all" || $col["index"] == want || $col["suite"] == want) && !seen[$col["same_as"]]++ {
    print $col["same_as"] }' "$csv")
[ ${#indices[@]} -gt 0 ] || { echo "slurm_array.sh: no run '$suite' in $csv" >&2; exit 64; }
cat <<SCRIPT
#!/usr/bin/env bash
# SLURM job array for suite $suite (${#indices[@]} runs, --scale $scale), written by
# scripts/sweep/slurm_array.sh on $(date -u +%Y-%m-%d). Submit: sbatch $(printf %q "$suite").sbatch
#SBATCH --job-name=ringpatch-$suite
#SBATCH --array=0-$((${#indices[@]} - 1))
#SBATCH --ntasks=$ranks
#SBATCH --time=$time_limit
#SBATCH --signal=B:USR1@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=$out/slurm-%A_%a.out
set -uo pipefail
runs=(${indices[*]})
index=\${runs[\$SLURM_ARRAY_TASK_ID]}
out=$(printf %q "$out")
mkdir -p "\$out/\$index"
# Five minutes before the limit: ask ringpatch to stop cleanly (checkpoint, exit 75).
trap 'touch "\$out/\$index/STOP"' USR1
export RINGPATCH_LAUNCH="srun --ntasks=$ranks"
bash $(printf %q "$root/scripts/sweep/run_suite.sh") "\$index" --scale $scale --out "\$out" \\
  -- ${extra[*]+$(printf '%q ' "${extra[@]}")} &
task=\$!
# wait returns early when the signal arrives: wait again for the run to finish stopping.
wait \$task
status=\$?
while kill -0 \$task 2> /dev/null; do
  wait \$task
  status=\$?
done
rm -f "\$out/\$index/STOP"
if [ \$status -eq 75 ]; then
  echo "\$index: stopped at the time limit; requeueing to continue from its checkpoint"
  scontrol requeue "\${SLURM_ARRAY_JOB_ID}_\${SLURM_ARRAY_TASK_ID}"
fi
exit \$status
SCRIPT
