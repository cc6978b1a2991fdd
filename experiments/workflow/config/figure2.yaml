# The Figure 2 analogue: cost and reward as the share of mislabelled high-cost episodes grows, the
# deterministic Smooth barrier (l1) against its robust variant (pinball, tau 0.6).
# It shares Table 1's runs directory: clean-data runs are Table 1's (l1) and Table 2's (pinball).
gdcbf: build/release/apps/gdcbf
out: build/workflow-table1
archive: experiments/results/runs
report: build/workflow-table1/report-figure2
results: experiments/results/figure2
tasks: [DoubleIntegrator, BallRun, SwimmerVelocity]
methods: [gdcbf-smooth]
variants:
  base: ""
  pinball: "--qh-loss pinball --qh-tau 0.6"
seeds: [1, 2, 3]
corruption: [0, 0.3, 0.5, 0.7]
episodes: 1000
steps: 100000
train_options: "--hidden 64,64 --normalize --tau-h 0.05"
eval_episodes: 20
eval_seeds: "1,2,3"
# The by-share pictures; no single run's picture (the results publish none).
report_options: "--no-run-plots"
