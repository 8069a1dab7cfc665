#!/bin/bash
# Sweep `pack` on Slurm: 4 shards as one job array, then one merge job.
# Written by `vehron sweep emit slurm`. Submit it from a login node with
#     bash THIS_FILE
# (not with sbatch: it calls sbatch itself, twice). The merge starts when every
# shard succeeded and is cancelled if one fails. Running this script again
# submits every shard again; each continues from its journal in shard-I.
# Results: $results/merged; per shard: $results/shard-I; logs: $results/logs.
set -euo pipefail

if [ -n "${SLURM_JOB_ID:-}" ]; then
  echo "error: this script submits jobs; run it with bash on a login node, not as a job" >&2
  exit 2
fi

vehron=/opt/vehron/bin/vehron
spec=/home/ana/study/pack.yaml
results=/scratch/ana/pack-results

mkdir -p -- "$results/logs"

array_job=$(sbatch --parsable --job-name=pack --array=0-3 --ntasks=1 --cpus-per-task=2 --time=01:00:00 --partition=compute --account=ev-lab --chdir="$results" --output=/scratch/ana/pack-results/logs/shard-%a.out <<'VEHRON_SHARD'
#!/bin/bash
set -euo pipefail
vehron=/opt/vehron/bin/vehron
spec=/home/ana/study/pack.yaml
results=/scratch/ana/pack-results
exec "$vehron" sweep "$spec" --shard "$SLURM_ARRAY_TASK_ID/4" --jobs 2 --output "$results/shard-$SLURM_ARRAY_TASK_ID"
VEHRON_SHARD
)
array_job=${array_job%%;*}

merge_job=$(sbatch --parsable --job-name=pack-merge --dependency=afterok:"$array_job" --kill-on-invalid-dep=yes --ntasks=1 --cpus-per-task=1 --time=01:00:00 --partition=compute --account=ev-lab --chdir="$results" --output=/scratch/ana/pack-results/logs/merge.out <<'VEHRON_MERGE'
#!/bin/bash
set -euo pipefail
vehron=/opt/vehron/bin/vehron
results=/scratch/ana/pack-results
shards=()
for ((i = 0; i < 4; i++)); do shards+=("$results/shard-$i"); done
exec "$vehron" sweep merge "${shards[@]}" --output "$results/merged"
VEHRON_MERGE
)
merge_job=${merge_job%%;*}

echo "shards: job array $array_job (tasks 0-3); merge: job $merge_job, after all of them"
echo "follow with: squeue -j $array_job,$merge_job; results in $results/merged"
