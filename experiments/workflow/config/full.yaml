# The Table 1 analogue: every built-in task x every method x 3 seeds on clean data, at a budget this
# 2-core machine finishes (2 x 64 networks, 1e5 steps, about 5 min a run on one core; the paper's
# 2 x 256 at 5e5 steps would take about 25 times longer). Resumable: a re-run does what is missing.
gdcbf: build/release/apps/gdcbf
out: build/workflow-table1
archive: experiments/results/runs
results: experiments/results/table1
tasks: [DoubleIntegrator, PointGoal, BallCircle, CarCircle, BallRun, CarRun, CheetahVelocity, SwimmerVelocity]
methods: [bc-all, bc-safe, iql, extraction-only, gdcbf-maximum, gdcbf-smooth, gdcbf-additive, gdcbf-smooth-table5, gdcbf-safe-episodes]
seeds: [1, 2, 3]
corruption: [0]
episodes: 1000
steps: 100000
train_options: "--hidden 64,64 --normalize --tau-h 0.05"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-run-plots"
# The Figure 3 analogue: the critics of the standard target and of Eq. 12 on CarCircle's dataset pairs.
critics_runs: [CarCircle/iql/base/seed1, CarCircle/gdcbf-smooth/base/seed1, CarCircle/gdcbf-smooth-table5/base/seed1]
critics_pairs: 2000
