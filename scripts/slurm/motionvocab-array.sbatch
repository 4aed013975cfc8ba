#!/usr/bin/env bash
# An array job: one task per input directory (e.g. one per subject or capture day), each its
# own run and archive under OUTPUT/<name>/. No MPI needed; tasks are independent.
#
#   ls -d /data/mocap/*/ > inputs.txt
#   sbatch --array=1-$(wc -l < inputs.txt) --export=ALL,CONFIG=configs/my.yaml,OUTPUT=/scratch/$USER/vocab,INPUTS=inputs.txt \
#     scripts/slurm/motionvocab-array.sbatch
#
# Checkpoint: SIGTERM 120 s before the limit stops the task at a safe point; resubmitting the
# same array resumes every unfinished task and skips the finished ones.
#SBATCH --job-name=motionvocab-array
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --mem=8G
#SBATCH --time=01:00:00
#SBATCH --signal=B:TERM@120
#SBATCH --output=motionvocab-%A_%a.log
set -euo pipefail
: "${CONFIG:?set CONFIG}" "${OUTPUT:?set OUTPUT}" "${INPUTS:?set INPUTS (one input path per line)}"
MOTIONVOCAB=${MOTIONVOCAB:-build/motionvocab}
input=$(sed -n "${SLURM_ARRAY_TASK_ID}p" "$INPUTS")
name=$(basename "$input")
trap 'kill -TERM "$pid" 2>/dev/null' TERM
"$MOTIONVOCAB" run "$CONFIG" --input "$input" --output "$OUTPUT/$name" --threads "$SLURM_CPUS_PER_TASK" \
  --progress lines --progress-interval 60 &
pid=$!
status=0
wait "$pid" || status=$?
exit "$status"
