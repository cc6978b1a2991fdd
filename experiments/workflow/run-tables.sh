#!/usr/bin/env bash
# Runs the committed result tables (Table 1, Table 2, Figure 2) with a frozen copy of the release binary,
# so that rebuilding while they run changes nothing under them. Task by task, in TASK_ORDER: every table's
# runs of one task before the next task's, so that a partial grid (a session ends, the machine goes) holds
# whole rows; then each table's report. Resumable: each evaluated run lands in experiments/results/runs
# (committed), and a re-run trains only what is missing from there; a stopped training job resumes from
# its checkpoint under build/workflow-table1.
#   experiments/workflow/run-tables.sh [CORES]        # CORES defaults to 2
set -euo pipefail
cd "$(dirname "$0")/../.."
cores=${1:-2}
order=${TASK_ORDER:-DoubleIntegrator CarCircle BallRun SwimmerVelocity CheetahVelocity PointGoal BallCircle CarRun}
mkdir -p build/frozen
[[ -x build/frozen/gdcbf ]] || cp build/release/apps/gdcbf build/frozen/gdcbf
run() {  # TABLE [snakemake options...]
  local table=$1
  shift
  snakemake -s experiments/workflow/Snakefile --configfile "experiments/workflow/config/$table.yaml" \
    --config gdcbf=build/frozen/gdcbf "$@" --cores "$cores" --keep-going --rerun-incomplete \
    >>"build/workflow-$table.log" 2>&1 || echo "run-tables: $table had failed jobs (build/workflow-$table.log)"
}
tasks_of() {  # the tasks a table's config lists
  python3 -c 'import sys, yaml; print(" ".join(yaml.safe_load(open(sys.argv[1]))["tasks"]))' "experiments/workflow/config/$1.yaml"
}
for task in $order; do
  for table in full table2 figure2; do
    # One task's runs only: its own report directory, nothing published.
    [[ " $(tasks_of "$table") " == *" $task "* ]] &&
      run "$table" "tasks=[$task]" results= "report=build/workflow-table1/report-$table-$task"
  done
done
# Then every table's report and results at once, by the one command docs/results.md gives, and the
# published tables into docs/results.md.
run results
python3 experiments/workflow/results-to-docs.py
