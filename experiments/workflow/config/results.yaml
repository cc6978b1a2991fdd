# Every committed result at once: Table 1, Table 2, Figure 2 (with Figure 3's critics samples, which
# Table 1 archives) and PointGoal's constraint signal, each from its own config; they share one runs
# directory and archive, so a run two of them have in common trains once. A re-run does what is missing from experiments/results/runs.
#   snakemake -s experiments/workflow/Snakefile --configfile experiments/workflow/config/results.yaml --cores 2
tables:
  table1: experiments/workflow/config/full.yaml
  table2: experiments/workflow/config/table2.yaml
  figure2: experiments/workflow/config/figure2.yaml
  pointgoal-constraint: experiments/workflow/config/pointgoal-constraint.yaml
