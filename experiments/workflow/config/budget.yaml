# The budget study (issue 41 item 3): the paper's configuration (gdcbf-paper) against BC-Safe and IQL at
# 2 x 64 and 2 x 256 networks, to Table 5's 5e5 steps, on DSRL-style data (the archived experts'
# snapshots replayed, docs/dsrl-generator.md), with a learning curve every 2.5e4 steps: where each
# plateaus, and whether the ranking changes with the budget. The report's DATA-curves.csv/png hold the
# bands over seeds; results-to-docs.py copies them into docs/results.md.
# Compute, measured on this 2-core machine with a run per core and the other core busy: gdcbf-paper
# at 2 x 64 about 18 min a run (465 steps/s), BC-Safe at 2 x 256 40 min (211 steps/s, the actor alone);
# the Q-learning methods at 2 x 256 about 2.3 h a run (60 steps/s). About 70 core-hours for the grid, so
# it runs task by task and size by size, each finished run archived under experiments/results/runs-dsrl.
gdcbf: build/release/apps/gdcbf
out: build/workflow-dsrl
archive: experiments/results/runs-dsrl
results: experiments/results/budget
generator: dsrl
experts: archive
tasks: [BallRun, CarCircle, SwimmerVelocity, HalfCheetahVelocity]
methods: [gdcbf-paper, bc-safe, iql]
variants:
  h64: "--hidden 64,64"
  h256: "--hidden 256,256"
seeds: [1, 2, 3]
corruption: [0]
steps: 500000
curve_every: 25000
curve_episodes: 10
train_options: "--normalize"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-run-plots"
