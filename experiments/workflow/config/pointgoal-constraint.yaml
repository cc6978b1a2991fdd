# PointGoal with h from the distance to the nearest hazard (`--safety-signal constraint`: a dense signal)
# beside Table 1's runs, whose h is the cost's sign (1.9 % of the transitions): is the rare cost why every
# GDCBF row of Table 1 is UNSAFE there? It shares Table 1's runs directory: the base runs are Table 1's,
# only the constraint variant trains (6 runs).
gdcbf: build/release/apps/gdcbf
out: build/workflow-table1
archive: experiments/results/runs
report: build/workflow-table1/report-pointgoal-constraint
results: experiments/results/pointgoal-constraint
tasks: [PointGoal]
methods: [gdcbf-smooth, gdcbf-smooth-table5]
variants:
  base: ""
  constraint: "--safety-signal constraint"
seeds: [1, 2, 3]
corruption: [0]
episodes: 1000
steps: 100000
train_options: "--hidden 64,64 --normalize --tau-h 0.05"
eval_episodes: 20
eval_seeds: "1,2,3"
report_options: "--no-plots"
