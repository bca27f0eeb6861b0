#!/usr/bin/env bash
# Runs a study on a Slurm cluster: an sbatch job array of N tasks, each
# `mii-sweep STUDY --shard K/N --resume` writing a part, then a job that
# depends on the array and merges the parts with `mii merge` into the
# outputs of the whole study (byte-identical to a single run).
#
# Usage: scripts/slurm/mii-sweep-array.sh [--wait] [--sbatch "OPTIONS"] STUDY N OUT
#   STUDY   the study file (`builtin:default` for the built-in study); a
#           relative path is read from the folder you submit from
#   N       number of shards (array tasks)
#   OUT     the merged output folder; the parts go to OUT.parts/part-K and
#           the Slurm logs to OUT.parts/logs
#   --wait  return when the merge job has finished, with its exit status
#   --sbatch "OPTIONS"  extra sbatch options for every job, e.g.
#           "--partition=long --time=04:00:00 --cpus-per-task=8"
# Environment: MII_BIN_DIR, the folder of the mii and mii-sweep binaries
# (default: found on PATH). Each task runs on the CPUs Slurm gave it
# (--threads $SLURM_CPUS_PER_TASK, 1 when --cpus-per-task is not given);
# the results do not depend on the thread count.
#
# A task that is killed (time limit, preemption, requeue) and started again
# continues from its checkpoints (--resume). The merge job runs when every
# task has ended (afterany) and refuses a missing or incomplete part,
# naming it; rerun that task with
#   sbatch --array=K ... (or mii-sweep STUDY --shard K/N --resume --out OUT.parts/part-K)
# then `mii merge OUT.parts/part-* --out OUT`.
set -euo pipefail

wait=0
extra=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --wait) wait=1; shift ;;
    --sbatch) extra="$2"; shift 2 ;;
    -h|--help) sed -n '2,26p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
[[ $# -eq 3 ]] || { sed -n '2,26p' "$0" >&2; exit 2; }
study=$1 n=$2 out=$3
[[ "$n" =~ ^[1-9][0-9]*$ ]] || { echo "mii-sweep-array: N must be a positive whole number, not '$n'" >&2; exit 2; }

if [[ -n "${MII_BIN_DIR:-}" ]]; then
  sweep="$MII_BIN_DIR/mii-sweep" mii="$MII_BIN_DIR/mii"
else
  sweep=$(command -v mii-sweep) || { echo "mii-sweep-array: mii-sweep not on PATH (set MII_BIN_DIR)" >&2; exit 2; }
  mii=$(command -v mii) || { echo "mii-sweep-array: mii not on PATH (set MII_BIN_DIR)" >&2; exit 2; }
fi
study_arg=()
[[ "$study" == "builtin:default" ]] || study_arg=("$study")
[[ "$study" == "builtin:default" || -f "$study" ]] || { echo "mii-sweep-array: $study: no such study file" >&2; exit 2; }

parts="$out.parts"
mkdir -p "$parts/logs"
# Shell-quoted words, each followed by a space (for --wrap command lines).
q() { printf '%q ' "$@"; }
q1() { printf '%q' "$1"; }

# The study's size is checked before anything is queued.
"$sweep" "${study_arg[@]}" --shard "1/$n" --dry-run >/dev/null

# shellcheck disable=SC2086
array=$(sbatch --parsable $extra --job-name=mii-sweep --array="1-$n" \
  --output="$parts/logs/part-%a.log" \
  --wrap "exec $(q "$sweep" "${study_arg[@]}") --shard \${SLURM_ARRAY_TASK_ID}/$n --threads \${SLURM_CPUS_PER_TASK:-1} --resume --out $(q1 "$parts")/part-\${SLURM_ARRAY_TASK_ID}")
array=${array%%;*}
part_dirs=""
for k in $(seq 1 "$n"); do part_dirs+="$(q "$parts/part-$k")"; done
wait_opt=()
[[ $wait -eq 1 ]] && wait_opt=(--wait)
# shellcheck disable=SC2086
merge=$(sbatch --parsable "${wait_opt[@]}" $extra --job-name=mii-merge \
  --dependency="afterany:$array" --kill-on-invalid-dep=yes \
  --output="$parts/logs/merge.log" \
  --wrap "exec $(q "$mii") merge $part_dirs --out $(q "$out") --force") && status=0 || status=$?
merge=${merge%%;*}
echo "mii-sweep-array: array job $array ($n tasks), merge job $merge; logs in $parts/logs"
if [[ $wait -eq 1 ]]; then
  [[ $status -eq 0 ]] || { echo "mii-sweep-array: the merge job failed: see $parts/logs/merge.log" >&2; exit "$status"; }
  echo "mii-sweep-array: merged outputs in $out"
fi
