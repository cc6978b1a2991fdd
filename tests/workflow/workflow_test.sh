#!/usr/bin/env bash
# The results workflow on its smoke grid, for real: `local` runs it with snakemake on this machine,
# `slurm` starts a single-node Slurm (munge, slurmctld, slurmd on localhost), submits every job through
# sbatch with the workflow's profile, and stops the daemons. Either way the report must list every
# method at every corruption level, a second run must find nothing to do, and a stopped training job
# resumes from its checkpoint.
set -u
gdcbf=$(realpath "$1") source_dir=$(realpath "$2") mode=$3
work=$(mktemp -d)
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  [[ -f "$work/slurm/slurmd.pid" ]] && kill "$(cat "$work/slurm/slurmd.pid")" 2>/dev/null
  [[ -f "$work/slurm/slurmctld.pid" ]] && kill "$(cat "$work/slurm/slurmctld.pid")" 2>/dev/null
  [[ -f "$work/munge/munged.pid" ]] && kill "$(cat "$work/munge/munged.pid")" 2>/dev/null
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
command -v snakemake >/dev/null || fail "snakemake is not installed (scripts/setup installs it)"

profile=()
if [[ $mode == slurm ]]; then
  for tool in munged slurmctld slurmd sbatch squeue; do command -v $tool >/dev/null || fail "$tool missing (scripts/setup)"; done
  # munge: its own key and state, owned by the munge user, socket under $work.
  chmod 755 "$work"
  mkdir -p "$work/munge" && chown munge: "$work/munge" && chmod 711 "$work/munge"
  sudo_munge() { runuser -u munge -- "$@"; }
  sudo_munge /usr/sbin/mungekey -c -k "$work/munge/munge.key" 2>/dev/null || dd if=/dev/urandom of="$work/munge/munge.key" bs=1024 count=1 2>/dev/null
  chown munge: "$work/munge/munge.key" && chmod 400 "$work/munge/munge.key"
  sudo_munge munged --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
    --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" ||
    fail "munged did not start"
  mkdir -p "$work/slurm/state" "$work/slurm/spool"
  host=$(hostname -s)
  memory=$(( $(awk '/MemTotal/ { print int($2 / 1024) }' /proc/meminfo) / 2 ))
  cat >"$work/slurm/slurm.conf" <<CONF
ClusterName=gdcbf-test
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.sock
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
StateSaveLocation=$work/slurm/state
SlurmdSpoolDir=$work/slurm/spool
SlurmctldPidFile=$work/slurm/slurmctld.pid
SlurmdPidFile=$work/slurm/slurmd.pid
SlurmctldLogFile=$work/slurm/slurmctld.log
SlurmdLogFile=$work/slurm/slurmd.log
SlurmctldPort=6917
SlurmdPort=6918
MinJobAge=3600
ReturnToService=2
NodeName=$host CPUs=2 RealMemory=$memory State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$work/slurm/slurm.conf
  slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start: $(cat "$work/slurm/slurmctld.log" 2>/dev/null | tail -3)"
  slurmd -f "$SLURM_CONF" || fail "slurmd did not start: $(cat "$work/slurm/slurmd.log" 2>/dev/null | tail -3)"
  for _ in $(seq 60); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 1; done
  sinfo -h -o %T | grep -q idle || fail "the Slurm node never became idle: $(sinfo 2>&1)"
  echo "ok: single-node Slurm up ($(sinfo -h -o '%P %D %T'))"
  # The profile names its status script relative to the repository root; this test runs elsewhere.
  profile=(--profile "$source_dir/experiments/workflow/profiles/slurm"
           --cluster-status "$source_dir/experiments/workflow/profiles/slurm/status.sh")
else
  profile=(--cores 2)
fi

run() {
  (cd "$work" && snakemake -s "$source_dir/experiments/workflow/Snakefile" \
    --configfile "$source_dir/experiments/workflow/config/smoke.yaml" \
    --config gdcbf="$gdcbf" out="$work/out" archive="$work/archive" results="$work/results" "${profile[@]}" "$@")
}
# No --configfile: the smoke grid by default, as Snakemake's convention of a default config has it.
(cd "$work" && snakemake -s "$source_dir/experiments/workflow/Snakefile" -n) >"$work/default.log" 2>&1 &&
  grep -q "build/workflow-smoke" "$work/default.log" || { tail -5 "$work/default.log"; fail "a dry run without a config should plan the smoke grid"; }
echo "ok: without --configfile the workflow plans the smoke grid"
# More seeds for one method (Table 1's 5-seed rows): its extra seeds on every share, the others as before.
planned=$( (cd "$work" && snakemake -s "$source_dir/experiments/workflow/Snakefile" --configfile "$source_dir/experiments/workflow/config/smoke.yaml" \
  --config out="$work/plan" 'method_seeds={bc-safe: [1, 2]}' -n) 2>&1 | grep -c "^rule train:")
[[ $planned -eq 8 ]] || fail "method_seeds should plan bc-safe's second seed on both shares (8 trainings): $planned"
echo "ok: method_seeds plans a method's extra seeds"
run >"$work/first.log" 2>&1 || { tail -40 "$work/first.log"; fail "the smoke grid did not run"; }
report=$work/out/report/report.md
[[ -s $report ]] || fail "no report"
for method in gdcbf-smooth gdcbf-smooth-table5 bc-safe; do
  [[ $(grep -c "^| $method |" "$report") -eq 3 ]] || { cat "$report"; fail "report lacks $method on clean and mislabelled data and in their average"; }
done
grep -q "^### Average over the 2 task groups above" "$report" || { cat "$report"; fail "report lacks the average row"; }
[[ $(($(wc -l <"$work/results/average.csv") - 1)) -eq 3 ]] || fail "results/average.csv should hold the 3 methods: $(cat "$work/results/average.csv")"
[[ $(grep -c ",0.5,1," "$work/results/DoubleIntegrator-by-share.csv") -eq 3 && $(grep -c ",0,1," "$work/results/DoubleIntegrator-by-share.csv") -eq 3 ]] ||
  fail "results/DoubleIntegrator-by-share.csv should hold the 3 methods at shares 0 and 0.5: $(cat "$work/results/DoubleIntegrator-by-share.csv")"
for picture in DoubleIntegrator-by-share.png DoubleIntegrator-critics-side-by-side.png DoubleIntegrator-curves.png DoubleIntegrator-mislabel0.5-curves.png; do
  [[ -s "$work/results/$picture" ]] || fail "the results lack $picture"
done
# The published report links only what is published: every picture it names is in the results.
linked=$(grep -oE '^!\[[^]]*\]\([^)]*\)' "$work/results/report.md" | sed -E 's/.*\(([^)]*)\)/\1/')
[[ $(wc -w <<<"$linked") -eq 4 ]] || fail "the published report should link the 4 published pictures: $linked"
# The learning curves: every run's curve.csv archived, the bands over them at steps 0, 100 and 200.
[[ $(grep -c "^bc-safe,\|^gdcbf-smooth,\|^gdcbf-smooth-table5," "$work/results/DoubleIntegrator-curves.csv") -eq 9 ]] ||
  fail "results/DoubleIntegrator-curves.csv should hold 3 methods x 3 steps: $(cat "$work/results/DoubleIntegrator-curves.csv")"
for picture in $linked; do [[ -s "$work/results/$picture" ]] || fail "the published report links $picture, which the results lack"; done
grep -q "DoubleIntegrator-mislabel0.5.h5" "$report" || fail "report lacks the mislabelled dataset"
[[ $(($(wc -l <"$work/results/runs.csv") - 1)) -eq 6 ]] || fail "results/runs.csv should hold the 6 runs: $(cat "$work/results/runs.csv")"
echo "ok: the smoke grid ran ($mode): $(grep -cE '^\| (gdcbf|bc)' "$report") method rows"
if [[ $mode == slurm ]]; then
  submitted=$(ls "$work"/*.slurm.log 2>/dev/null | wc -l)
  [[ $submitted -ge 9 ]] || { ls "$work"; fail "expected every job through sbatch, found $submitted Slurm logs"; }
  echo "ok: $submitted jobs went through sbatch"
fi
run >"$work/second.log" 2>&1 || fail "the second run failed"
grep -q "Nothing to be done" "$work/second.log" || { tail -20 "$work/second.log"; fail "a second run redid work"; }
echo "ok: a second run finds nothing to do"
# A workflow stopped while training after the job's last checkpoint: the marker and everything after it
# are missing, the checkpoint is there; the re-run must resume from it rather than start again.
stopped=$work/out/runs/DoubleIntegrator/mislabel0/gdcbf-smooth/base/seed1
archived=$work/archive/DoubleIntegrator/mislabel0/gdcbf-smooth/base/seed1
[[ -s $archived/eval.json && -s $archived/config.json && -s $archived/metrics.csv && -s $archived/curve.csv ]] || fail "the archive lacks a run's files: $(ls "$archived")"
[[ $(($(wc -l <"$archived/critics.csv") - 1)) -eq 100 ]] || fail "the archive lacks the critics sample of a critics_runs run: $(ls "$archived")"
[[ ! -e $work/archive/DoubleIntegrator/mislabel0/bc-safe/base/seed1/critics.csv ]] || fail "a run not in critics_runs got a critics sample"
rm -rf "$archived" "$work/out/report" "$work/results"
run >"$work/third.log" 2>&1 || { tail -20 "$work/third.log"; fail "the re-run after a stopped job failed"; }
grep -q "resumed from step 200" "$work/out/logs/train-DoubleIntegrator-0-gdcbf-smooth-base-1.log" ||
  fail "the stopped job did not resume: $(tail -2 "$work/out/logs/train-DoubleIntegrator-0-gdcbf-smooth-base-1.log")"
[[ -s "$archived/eval.json" ]] || fail "the resumed run was not evaluated"
echo "ok: a stopped training job resumes from its checkpoint"
# A fresh clone: the data and runs are gone, the archive (committed) is there; the report is remade from
# the archive without collecting or training anything.
rm -rf "$work/out" "$work/results"
run >"$work/fourth.log" 2>&1 || { tail -20 "$work/fourth.log"; fail "the run from the archive alone failed"; }
! grep -qE "^(local)?rule (collect|corrupt|train|eval):" "$work/fourth.log" || fail "a run from the archive redid work: $(grep -E '^(local)?rule' "$work/fourth.log" | sort | uniq -c)"
[[ $(($(wc -l <"$work/results/runs.csv") - 1)) -eq 6 ]] || fail "the report from the archive should hold the 6 runs"
echo "ok: the archive alone remakes the report"
if [[ $mode == local ]]; then
  # Several tables by one command (config/results.yaml's form): the smoke grid, and a table of one of
  # its methods with a second seed. They share the runs they have in common: only the new seed trains,
  # and each table gets its own report and results.
  smoke=$source_dir/experiments/workflow/config/smoke.yaml
  sed "s|^results:.*|results: $work/results-a|" "$smoke" >"$work/table-a.yaml"
  sed -e "s|^results:.*|results: $work/results-b|" -e "s|^methods:.*|methods: [gdcbf-smooth]|" \
    -e "s|^seeds:.*|seeds: [1, 2]|" -e "s|^corruption:.*|corruption: [0]|" "$smoke" >"$work/table-b.yaml"
  printf 'tables:\n  a: %s\n  b: %s\n' "$work/table-a.yaml" "$work/table-b.yaml" >"$work/tables.yaml"
  tables() {
    (cd "$work" && snakemake -s "$source_dir/experiments/workflow/Snakefile" --configfile "$1" \
      --config gdcbf="$gdcbf" out="$work/out" archive="$work/archive" --cores 2 "${@:2}")
  }
  tables "$work/tables.yaml" >"$work/fifth.log" 2>&1 || { tail -20 "$work/fifth.log"; fail "two tables by one command failed"; }
  [[ $(grep -cE "^(local)?rule train:" "$work/fifth.log") -eq 1 ]] ||
    fail "only the second table's new run should train: $(grep -E -A8 '^(local)?rule train:' "$work/fifth.log" | grep wildcards)"
  [[ $(($(wc -l <"$work/results-a/runs.csv") - 1)) -eq 6 && $(($(wc -l <"$work/results-b/runs.csv") - 1)) -eq 2 ]] ||
    fail "each table's results should hold its own runs (6 and 2): $(wc -l "$work"/results-?/runs.csv)"
  sed "s|^steps:.*|steps: 300|" "$work/table-b.yaml" >"$work/table-c.yaml"
  printf 'tables:\n  a: %s\n  c: %s\n' "$work/table-a.yaml" "$work/table-c.yaml" >"$work/disagree.yaml"
  ! tables "$work/disagree.yaml" -n >"$work/sixth.log" 2>&1 && grep -q "the tables disagree on 'steps'" "$work/sixth.log" ||
    fail "tables that disagree on the steps should be refused: $(tail -3 "$work/sixth.log")"
  echo "ok: two tables by one command share their runs; tables that disagree on a shared setting are refused"
  # The DSRL-style generator as the workflow runs it: an expert job (one epoch: budget 0.001 of
  # BallRun's 1000), then the replay of its snapshots into the task's dataset.
  (cd "$work" && snakemake -s "$source_dir/experiments/workflow/Snakefile" --configfile "$smoke" \
    --config gdcbf="$gdcbf" out="$work/dsrl" archive="$work/dsrl-archive" generator=dsrl experts=train expert_budget=0.001 \
    --cores 2 "$work/dsrl/data/BallRun.h5") >"$work/seventh.log" 2>&1 || { tail -20 "$work/seventh.log"; fail "the dsrl generator's jobs failed"; }
  [[ -f "$work/dsrl/experts/BallRun/done" && -s "$work/dsrl/experts/BallRun/snapshots.h5" ]] || fail "the expert job left no snapshots"
  "$gdcbf" summary "$work/dsrl/data/BallRun.h5" >"$work/dsrl-summary.txt" 2>&1 || fail "the generated dataset does not read: $(cat "$work/dsrl-summary.txt")"
  grep -q "generator dsrl" "$work/dsrl/logs/collect-BallRun.log" || fail "collect did not replay the expert: $(cat "$work/dsrl/logs/collect-BallRun.log")"
  echo "ok: the dsrl generator's expert and collect jobs ran ($(head -1 "$work/dsrl-summary.txt" | cut -d: -f2))"
fi
echo "workflow checks passed ($mode)"
