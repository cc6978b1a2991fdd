# The Table 2 analogue: the three mixing functions with the deterministic Q_h loss (l1) and the robust
# ones (pinball and expectile at tau 0.6) side by side, on the tasks with the most varied costs.
# It shares Table 1's runs directory: the l1 runs are Table 1's (variant base, the same options).
gdcbf: build/release/apps/gdcbf
out: build/workflow-table1
archive: experiments/results/runs
report: build/workflow-table1/report-table2
results: experiments/results/table2
tasks: [DoubleIntegrator, BallRun, CarCircle, SwimmerVelocity]
methods: [gdcbf-maximum, gdcbf-smooth, gdcbf-additive]
variants:
  base: ""
  pinball: "--qh-loss pinball --qh-tau 0.6"
  expectile: "--qh-loss expectile --qh-tau 0.6"
seeds: [1, 2, 3]
corruption: [0]
episodes: 1000
steps: 100000
train_options: "--hidden 64,64 --normalize --tau-h 0.05"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-plots"
