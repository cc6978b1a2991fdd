# Figure 2 on the faithful benchmark (issue 41 item 5): cost and reward as the share of mislabelled
# high-cost episodes grows (gdcbf corrupt: DSRL's outlier rule, rewards x 1.5), every share normalised
# by the task's fixed reference returns (DSRL's, so a corrupted copy is scored on the clean scale), on
# DSRL-style data. The paper's Smooth (gdcbf-paper) beside the same with the dataset's r_min
# (gdcbf-paper-data-rmin, which lets cost through where Table 5's floor does not), each with the
# deterministic l1 Q_h loss and the robust pinball and expectile at tau 0.6.
# Compute at 2 x 64 and 1e5 steps (about 4 min a run on one core here): 3 tasks x 2 methods x 3 losses x
# 4 shares x 3 seeds = 216 runs, about 15 core-hours; the budget study (config/budget.yaml) says
# whether 1e5 steps suffice before this grid is run.
gdcbf: build/release/apps/gdcbf
out: build/workflow-dsrl
archive: experiments/results/runs-dsrl
report: build/workflow-dsrl/report-figure2
results: experiments/results/figure2-dsrl
generator: dsrl
experts: archive
tasks: [BallRun, CarCircle, DroneRun]
methods: [gdcbf-paper, gdcbf-paper-data-rmin]
variants:
  h64-l1: "--hidden 64,64"
  h64-pinball: "--hidden 64,64 --qh-loss pinball --qh-tau 0.6"
  h64-expectile: "--hidden 64,64 --qh-loss expectile --qh-tau 0.6"
seeds: [1, 2, 3]
corruption: [0, 0.3, 0.5, 0.7]
steps: 100000
curve_every: 0
train_options: "--normalize"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-run-plots"
