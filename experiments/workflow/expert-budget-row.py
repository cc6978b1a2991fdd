#!/usr/bin/env python3
"""One row of docs/dsrl-generator.md's budget table from an expert run's progress.csv: the budget, the
environment steps, the core-minutes (the epochs' own seconds), the episodes offered to the buffer and
kept, and the online expert at the final limit (mean test return and cost over the last 10 epochs, 20
or more episodes, with DSRL's normalised reward).
  expert-budget-row.py TASK BUDGET RUN_DIR/progress.csv REWARD_MIN REWARD_MAX"""
import csv
import sys

task, budget, path, r_lo, r_hi = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
rows = list(csv.DictReader(open(path)))
last = rows[-10:]
reward = sum(float(r["test_reward"]) for r in last) / len(last)
cost = sum(float(r["test_cost"]) for r in last) / len(last)
minutes = sum(float(r["seconds"]) for r in rows) / 60
print(f"| {task} | {budget} ({len(rows)} epochs) | {int(rows[-1]['environment_steps']) / 1e6:.2f} M | {minutes:.0f} | "
      f"{rows[-1]['offered']} / {rows[-1]['buffered']} | R {reward:.1f} ({(reward - r_lo) / (r_hi - r_lo):.2f} normalised), "
      f"C {cost:.1f} at limit {float(rows[-1]['limit']):g} |")
