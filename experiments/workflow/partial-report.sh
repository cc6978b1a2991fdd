#!/usr/bin/env bash
# The Table 1 analogue from whatever runs are archived so far, while the grid is still running: the
# report of every clean-data, base-variant run in experiments/results/runs, written to
# experiments/results/table1-partial/ and copied into docs/results.md between its partial-table markers.
# The finished table comes from the workflow itself (config/full.yaml publishes experiments/results/table1).
#   experiments/workflow/partial-report.sh [GDCBF]     # GDCBF defaults to build/release/apps/gdcbf
set -euo pipefail
cd "$(dirname "$0")/../.."
gdcbf=${1:-build/release/apps/gdcbf}
out=experiments/results/table1-partial
mapfile -t runs < <(find experiments/results/runs -name eval.json -path '*/mislabel0/*/base/*' -printf '%h\n' | sort)
((${#runs[@]})) || { echo "partial-report: no archived runs yet" >&2; exit 1; }
"$gdcbf" report "${runs[@]}" -o "$out" --no-plots >/dev/null
python3 - "$out/report.md" "${#runs[@]}" <<'PY'
import re, sys, yaml
report, count = open(sys.argv[1]).read().strip(), sys.argv[2]
grid = yaml.safe_load(open("experiments/workflow/config/full.yaml"))
total = len(grid["tasks"]) * len(grid["methods"]) * len(grid["seeds"])
doc = open("docs/results.md").read()
begin, end = "<!-- partial-table1:begin -->", "<!-- partial-table1:end -->"
if begin not in doc or end not in doc:
    sys.exit("partial-report: docs/results.md has no partial-table markers")
body = f"{begin}\n*{count} of {total} runs (`experiments/results/table1-partial/`, remade by `experiments/workflow/partial-report.sh`).*\n\n{report}\n{end}"
doc = doc[:doc.index(begin)] + body + doc[doc.index(end) + len(end):]
open("docs/results.md", "w").write(doc)
PY
echo "partial-report: ${#runs[@]} runs -> $out, docs/results.md"
