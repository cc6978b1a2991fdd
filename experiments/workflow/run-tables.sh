#!/usr/bin/env bash
# Runs the committed result tables one after the other (Table 1, Table 2, Figure 2) with a frozen copy
# of the release binary, so that rebuilding while they run changes nothing under them. Resumable: each
# evaluated run lands in experiments/results/runs (committed), and a re-run trains only what is missing
# from there; a stopped training job resumes from its checkpoint under build/workflow-table1.
#   experiments/workflow/run-tables.sh [CORES]        # CORES defaults to 2
set -euo pipefail
cd "$(dirname "$0")/../.."
cores=${1:-2}
mkdir -p build/frozen
[[ -x build/frozen/gdcbf ]] || cp build/release/apps/gdcbf build/frozen/gdcbf
for table in full table2 figure2; do
  snakemake -s experiments/workflow/Snakefile --configfile "experiments/workflow/config/$table.yaml" \
    --config gdcbf=build/frozen/gdcbf --cores "$cores" --keep-going --rerun-incomplete \
    >>"build/workflow-$table.log" 2>&1 || echo "run-tables: $table had failed jobs (build/workflow-$table.log)"
done
