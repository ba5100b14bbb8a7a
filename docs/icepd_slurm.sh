#!/bin/bash
# IcePD on a Slurm cluster: an example batch script (docs/performance.md, "Running on a cluster").
# Submit with `sbatch docs/icepd_slurm.sh`; edit the #SBATCH lines and RUN for your job.
#
# The job checkpoints every 30 minutes of wall time; Slurm sends SIGTERM 5 minutes before the time
# limit, IcePD finishes its step, writes the checkpoint and exits 75, and the script requeues the
# job, which then resumes from the checkpoint (any rank count would do). A run that ends exits 0
# and is not requeued; an error exits 1 and is not requeued either.
#SBATCH --job-name=icepd
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=64
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@300
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=icepd-%j.out

ICEPD=${ICEPD:-build/bin/icepd}
OUT=${OUT:-output/cylinder_penetration}
# -pd_partition rcb: each rank generates its own part of the lattice (rank 0 does not hold it all)
RUN=(${RUN:--scene cylinder_penetration -pd_partition rcb})
CKPT=$OUT/checkpoint.h5
LAUNCH=${LAUNCH:-srun}

restart=()
if [ "${SLURM_RESTART_COUNT:-0}" -gt 0 ] && [ -f "$CKPT" ]; then
  restart=(-restart "$CKPT") # a requeued job: go on from the last checkpoint
fi
mkdir -p "$OUT"
log="$OUT.launch-${SLURM_JOB_ID:-local}-${SLURM_RESTART_COUNT:-0}.log"
$LAUNCH "$ICEPD" "${RUN[@]}" -output_dir "$OUT" -checkpoint_wall 1800 -monitor_progress_interval 300 "${restart[@]}" 2>&1 |
  tee "$log"
rc=${PIPESTATUS[0]}
# stopped by the time limit with its checkpoint written: the ranks exit 75 (srun returns it; an
# mpiexec that was itself signalled returns 1, so the run's own line decides)
if [ $rc -eq 75 ] || grep -q "^IcePD stopped by SIG" "$log"; then
  [ -n "${SLURM_JOB_ID:-}" ] && scontrol requeue "$SLURM_JOB_ID"
  exit 75
fi
exit $rc
