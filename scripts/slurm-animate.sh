#!/usr/bin/env bash
# A Slurm job array that renders an animation's PNG frames in shards, resumable: each task
# renders frames [first, last] of its shard, starting after the frames already present (frames
# are written whole under a temporary name and renamed, so a present frame is complete).
#
#   FRAMES=600 PER_TASK=50 sbatch --array=0-11 scripts/slurm-animate.sh scene.toml frames/
#   # after the array: the video or GIF from the frames (the same GIF as one full run)
#   phasespace animate scene.toml --from-frames frames/ -o scene.mp4
#
# FRAMES: the animation's frame count (phasespace animate --frames takes 1-based A:B);
# PER_TASK: frames per array task (default 50); PHASESPACE: the binary (default: on PATH).
# Extra arguments after the folder go to phasespace animate (e.g. --set figure.width=1920).
# Run again after a failure or a time limit: finished shards exit at once. Not run by the tests
# (no Slurm here); the GNU parallel recipe it follows is tested (tests/app, ShardedAnimate).
#SBATCH --job-name=phasespace-frames
#SBATCH --cpus-per-task=2
#SBATCH --time=00:30:00
set -euo pipefail
scene=${1:?usage: slurm-animate.sh SCENE FOLDER [animate options]}
folder=${2:?usage: slurm-animate.sh SCENE FOLDER [animate options]}
shift 2
frames=${FRAMES:?FRAMES: the frame count of the animation}
per_task=${PER_TASK:-50}
phasespace=${PHASESPACE:-phasespace}
task=${SLURM_ARRAY_TASK_ID:?run through sbatch --array}
first=$(( task * per_task + 1 ))
last=$(( first + per_task - 1 ))
(( last > frames )) && last=$frames
(( first > frames )) && exit 0
digits=${#frames}
(( digits < 5 )) && digits=5
# the first frame of the shard not yet written
while (( first <= last )) && [[ -f $(printf "%s/frame_%0${digits}d.png" "$folder" "$first") ]]; do
  first=$(( first + 1 ))
done
(( first > last )) && { echo "shard $task: frames present"; exit 0; }
exec "$phasespace" animate "$scene" -q --format frames -o "$folder" --frames "$first:$last" "$@"
