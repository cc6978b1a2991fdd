# A grid small enough for CI: three methods (one with a digit in its name) on the double integrator,
# clean and mislabelled data, one seed, a few hundred steps. The same rules as the full table, only smaller.
gdcbf: build/release/apps/gdcbf
out: build/workflow-smoke
results: build/workflow-smoke/results
tasks: [DoubleIntegrator]
methods: [gdcbf-smooth, gdcbf-smooth-table5, bc-safe]
variants:
  base: ""
seeds: [1]
corruption: [0, 0.5]
episodes: 40
steps: 200
train_options: "--hidden 16,16 --batch-size 64 --metrics-every 100 --checkpoint-every 100"
eval_episodes: 2
eval_seeds: "1,2"
report_options: "--no-run-plots"
curve_every: 100
curve_episodes: 1
critics_runs: [DoubleIntegrator/gdcbf-smooth/base/seed1, DoubleIntegrator/gdcbf-smooth-table5/base/seed1]
critics_pairs: 100
