#!/bin/bash
# A sweep as a Slurm job array: each array task runs one slice, all into one folder
# on a shared file system; every task uses the cores Slurm gives it. tractionlab
# reads SLURM_ARRAY_TASK_ID, _COUNT, _MIN, _MAX and _STEP: any range works
# (--array=0-15, 3-6, stepped 0-30:2, throttled 0-15%4); a list that is no range
# (--array=1,3,5) needs a plan first (tractionlab sweep ... --out DIR --plan 1,3,5
# writes DIR/shard-map.txt, which each task reads), else it is refused with the fix.
# For a campaign (10^4 runs and more) add --store sqlite: one database a task. Resubmit the same script (same --array)
# to resume: complete runs are skipped, a run another task is still writing is left
# to it. Then, once:
#   tractionlab merge results/mu-error-sweep      (sweep.csv and plots/)
#
#   sbatch bench/sweep.sbatch                     the sweep below
#   sbatch --array=0-6:2 bench/sweep.sbatch FILE --out DIR --grid ...   any other sweep
#                                                  (the arguments replace the sweep below)
#SBATCH --job-name=tl-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=tl-sweep-%A_%a.log
set -eu
TL=${TL:-build/src/tractionlab}
if [ $# -gt 0 ]; then
  exec "$TL" sweep "$@" -j "${SLURM_CPUS_PER_TASK:-1}" --quiet --no-plots
fi
"$TL" sweep scenarios/paper/elhadri-braking.yaml --out results/mu-error-sweep \
  --grid road.mu=0.2:1.0:0.05 --grid controller.model_error=0:0.5:0.05 --compare \
  --set sim.duration=10 --set controller.active=[1.1,10] \
  -j "${SLURM_CPUS_PER_TASK:-1}" --quiet --no-plots
