#!/usr/bin/env bash
# docs/tasks.md's DSRL-style data: for every archived expert (experiments/experts/TASK.h5.gz), the
# dataset a fresh clone regenerates (gdcbf collect TASK --generator dsrl --seed 1, on one core, timed),
# its summary row and its reward-cost scatter (docs/images/data/TASK.png).
#   experiments/workflow/dsrl-data-docs.sh [build/release/apps/gdcbf] [scratch directory]
set -euo pipefail
cd "$(dirname "$0")/../.."
gdcbf=${1:-build/release/apps/gdcbf}
scratch=${2:-$(mktemp -d)}
mkdir -p docs/images/data "$scratch"
echo "| task | regeneration (s, one core) | trajectories | transitions | returns | costs | within thresholds | smallest cost tenth | frontier rises |"
echo "|---|---|---|---|---|---|---|---|---|"
for archive in experiments/experts/*.h5.gz; do
  task=$(basename "$archive" .h5.gz)
  start=$(date +%s.%N)
  "$gdcbf" collect "$task" --generator dsrl --seed 1 --threads 1 -o "$scratch/$task.h5" >/dev/null
  seconds=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { print b - a }')
  "$gdcbf" summary "$scratch/$task.h5" --scatter "docs/images/data/$task.png" >/dev/null
  row=$("$gdcbf" summary "$scratch/$task.h5" --markdown | tail -1)
  printf '| %s | %.0f |%s\n' "$task" "$seconds" "${row#| $task |}"
done
