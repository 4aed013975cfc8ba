#!/usr/bin/env bash
# One MPI job over a whole archive: sessions are split across ranks by frame count, each
# rank writes its own part archive, rank 0 merges them into OUTPUT/archive.h5.
#
#   sbatch --export=ALL,CONFIG=configs/my.yaml,OUTPUT=/scratch/$USER/vocab scripts/slurm/motionvocab-mpi.sbatch
#
# Checkpoint before the time limit: Slurm sends SIGTERM 120 s before it (--signal); the run
# stops at its next safe point (between stages), commits what is finished and exits 143.
# Requeue (or resubmit) the same job: every finished stage is skipped by its stamp.
#SBATCH --job-name=motionvocab
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=8
#SBATCH --mem=16G
#SBATCH --time=02:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --requeue
#SBATCH --output=motionvocab-%j.log
set -euo pipefail
: "${CONFIG:?set CONFIG to the experiment config}"
: "${OUTPUT:?set OUTPUT to the output directory (shared file system)}"
MOTIONVOCAB=${MOTIONVOCAB:-build/motionvocab}

# Forward the checkpoint signal to the ranks (the batch shell receives it with B:).
trap 'kill -TERM "$pid" 2>/dev/null' TERM
srun --kill-on-bad-exit=0 "$MOTIONVOCAB" --log-file "$OUTPUT/motionvocab-$SLURM_JOB_ID.log" run "$CONFIG" \
  --output "$OUTPUT" --threads "$SLURM_CPUS_PER_TASK" --progress lines --progress-interval 60 &
pid=$!
status=0
wait "$pid" || status=$?
# Interrupted by the time limit: wait for the ranks to commit, then requeue to resume.
if [ "$status" -eq 143 ]; then wait "$pid" || true; scontrol requeue "$SLURM_JOB_ID"; fi
exit "$status"
