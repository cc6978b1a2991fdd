# Every job through sbatch, with the threads, memory and runtime its rule declares. Job states come
# from squeue/scontrol (status.sh), so no accounting database is needed.
cluster: "sbatch --parsable --job-name=gdcbf-{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output={rule}-%j.slurm.log"
cluster-status: "experiments/workflow/profiles/slurm/status.sh"
cluster-cancel: "scancel"
jobs: 8
# Rules that declare no memory or runtime of their own.
default-resources: [mem_mb=1000, runtime=10]
latency-wait: 30
restart-times: 0
printshellcmds: true
