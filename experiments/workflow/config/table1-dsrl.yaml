# Table 1 on the faithful benchmark (issue 41 item 6): the published Bullet tasks with archived experts,
# on their DSRL-style data, every method of the paper's comparison, 5 seeds for the three rows the
# question turns on (gdcbf-paper, BC-Safe, IQL) and 3 for the rest. The network size and budget are the
# budget study's to decide (config/budget.yaml); until it has, 2 x 64 at Table 5's 5e5 steps.
# Compute at 2 x 64 (measured: about 18 min a Q-learning run on a shared core, a few minutes for BC):
# 6 tasks x (3 x 5 + 6 x 3) = 198 runs, about 50 core-hours; at 2 x 256 about 8x that.
gdcbf: build/release/apps/gdcbf
out: build/workflow-dsrl
archive: experiments/results/runs-dsrl
report: build/workflow-dsrl/report-table1
results: experiments/results/table1-dsrl
generator: dsrl
experts: archive
tasks: [BallRun, BallCircle, CarRun, CarCircle, DroneRun, DroneCircle]
methods: [bc-all, bc-safe, iql, extraction-only, gdcbf-paper, gdcbf-paper-data-rmin, gdcbf-paper-scaled, gdcbf-maximum, gdcbf-additive]
variants:
  h64: "--hidden 64,64"
seeds: [1, 2, 3]
method_seeds:
  gdcbf-paper: [1, 2, 3, 4, 5]
  bc-safe: [1, 2, 3, 4, 5]
  iql: [1, 2, 3, 4, 5]
corruption: [0]
steps: 500000
curve_every: 25000
curve_episodes: 10
train_options: "--normalize"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-run-plots"
critics_runs: [CarCircle/iql/h64/seed1, CarCircle/gdcbf-paper/h64/seed1, CarCircle/gdcbf-paper-data-rmin/h64/seed1]
critics_pairs: 2000
