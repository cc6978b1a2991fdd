#!/usr/bin/env bash
# Snakemake's cluster status for one Slurm job id: running, success or failed, from squeue while the job
# is known to the controller and scontrol afterwards (no accounting database needed).
set -u
id=$1
state=$(squeue -h -j "$id" -o %T 2>/dev/null | head -n 1)
[[ -z "$state" ]] && state=$(scontrol show job "$id" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | cut -d= -f2)
# A cluster with accounting remembers jobs the controller has forgotten.
[[ -z "$state" ]] && command -v sacct >/dev/null && state=$(sacct -n -X -j "$id" -o State 2>/dev/null | awk 'NR == 1 { print $1 }')
case "$state" in
  COMPLETED) echo success ;;
  PENDING|RUNNING|CONFIGURING|COMPLETING|SUSPENDED|REQUEUED|RESIZING|"") echo running ;;
  *) echo failed ;;
esac
