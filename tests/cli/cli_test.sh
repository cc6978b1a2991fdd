#!/usr/bin/env bash
# The command line contract (docs/cli.md): exit codes 0/1/2, errors on exactly one stderr line,
# and a failed run never overwrites an existing output file.
set -u
gdcbf=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# expect CODE DESCRIPTION -- command...: runs it, checks the exit code, and for non-zero codes that
# stderr is exactly one line.
expect() {
  local code=$1 description=$2
  shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  local lines
  lines=$(wc -l <"$work/err")
  if [[ $got -ne $code ]]; then
    echo "FAIL: $description: exit $got, expected $code; stderr: $(cat "$work/err")"
    failures=$((failures + 1))
  elif [[ $code -ne 0 && $lines -ne 1 ]]; then
    echo "FAIL: $description: $lines stderr lines, expected 1:"
    cat "$work/err"
    failures=$((failures + 1))
  else
    echo "ok: $description"
  fi
}

expect_stdout() {
  local pattern=$1 description=$2
  if ! grep -q -- "$pattern" "$work/out"; then
    echo "FAIL: $description: stdout lacks '$pattern'"
    failures=$((failures + 1))
  fi
}
expect_stderr() {
  local pattern=$1 description=$2
  if ! grep -q -- "$pattern" "$work/err"; then
    echo "FAIL: $description: stderr lacks '$pattern': $(cat "$work/err")"
    failures=$((failures + 1))
  fi
}

expect 0 "help" -- "$gdcbf" --help
expect_stdout "solve" "help lists the solve verb"
expect 0 "version" -- "$gdcbf" --version
expect_stdout "gdcbf 0\." "version prints the version"
expect 0 "verb help" -- "$gdcbf" solve --help
expect_stdout "Example: gdcbf solve" "verb help has an example"
expect 2 "no verb" -- "$gdcbf"
expect 2 "unknown verb" -- "$gdcbf" frobnicate
expect_stderr "unknown verb 'frobnicate'" "unknown verb is named"
expect 2 "unknown option" -- "$gdcbf" --frobnicate
expect 2 "unknown verb option" -- "$gdcbf" solve gen:leakage --frobnicate
expect 2 "bad option value" -- "$gdcbf" solve gen:leakage --psi maximal
# Two executables (apps/all_verbs.hpp): gdcbf runs the exact engine's verbs without the trainer's
# shared libraries and hands every other command line to gdcbf-all beside it, found through the
# executable's own path (so a symbolic link to gdcbf elsewhere works).
if command -v ldd >/dev/null; then
  if ldd "$gdcbf" | grep -qE "libhdf5|libmujoco"; then
    echo "FAIL: gdcbf loads the trainer's libraries: $(ldd "$gdcbf" | grep -E "libhdf5|libmujoco" | tr '\n' ' ')"
    failures=$((failures + 1))
  else
    echo "ok: gdcbf loads neither HDF5 nor MuJoCo"
  fi
fi
expect 0 "help from gdcbf-all" -- "$gdcbf" --help
expect_stdout "train" "help lists the trainer's verbs too"
ln -s "$(realpath "$gdcbf")" "$work/linked-gdcbf"
expect 0 "a trainer's verb through a symbolic link to gdcbf" -- "$work/linked-gdcbf" tasks
expect_stdout "DoubleIntegrator" "the tasks verb ran in gdcbf-all"
mkdir "$work/alone"
cp "$gdcbf" "$work/alone/gdcbf"
expect 0 "gdcbf without gdcbf-all still solves" -- "$work/alone/gdcbf" solve gen:corridor:3 --show 0
# The verbs gdcbf keeps (all_verbs.hpp) are the ones it registers: each runs without gdcbf-all.
for verb in verify audit leakage render; do
  expect 0 "gdcbf without gdcbf-all has $verb" -- "$work/alone/gdcbf" $verb --help
done
expect 1 "gdcbf without gdcbf-all refuses a trainer's verb" -- "$work/alone/gdcbf" tasks
expect_stderr "^gdcbf: cannot run $work/alone/gdcbf-all: No such file or directory (it holds every verb but solve, verify, audit, leakage and render, and belongs beside gdcbf)$" "the missing gdcbf-all is named"
# Numeric options name their rule and the value, in a line a person reads (not CLI11's bounds printed
# with six decimals, the largest double's 309 digits among them).
expect 2 "zero tolerance" -- "$gdcbf" solve gen:leakage --tol 0
expect_stderr "^gdcbf: --tol: must be greater than 0, got 0$" "a positive option names its rule"
expect 2 "tolerance that is not a number" -- "$gdcbf" solve gen:leakage --tol abc
expect_stderr "^gdcbf: --tol: expected a number, got 'abc'$" "text that is no number is named as such"
expect 2 "discount of 1" -- "$gdcbf" solve gen:leakage --gamma 1
expect_stderr "^gdcbf: --gamma: must be from 1e-12 to 0.999999999999, got 1$" "a range names its bounds as written"
expect 2 "negative sweep count" -- "$gdcbf" solve gen:leakage --max-iter -1
expect_stderr "^gdcbf: --max-iter: must be 0 or more, got -1$" "a count names its rule"
expect 2 "negative seed" -- "$gdcbf" verify gen:leakage --seed -5
expect_stderr "^gdcbf: --seed: must be 0 or more, got -5$" "a seed is not wrapped round to 2^64 - 5"
expect 2 "negative thread count" -- "$gdcbf" solve gen:leakage --threads -1
expect_stderr "^gdcbf: --threads: must be from 0 to 1024, got -1$" "a range names its bounds"
expect 2 "more threads than a process may start" -- "$gdcbf" solve gen:leakage --threads 99999
expect_stderr "^gdcbf: --threads: must be from 0 to 1024, got 99999$" "a huge team is refused (it crashed before)"
expect 2 "a fraction for a count" -- "$gdcbf" train --steps 1e3
expect_stderr "^gdcbf: --steps: expected a whole number, got '1e3'$" "an integer option says so (not CLI11's 'Could not convert')"
expect 2 "no training steps" -- "$gdcbf" train --steps 0
expect_stderr "^gdcbf: --steps: must be greater than 0, got 0$" "train's options are checked alike"
expect 1 "misspelt huge-page setting" -- env GDCBF_HUGE_PAGES=maybe "$gdcbf" solve gen:leakage
expect_stderr "^gdcbf: GDCBF_HUGE_PAGES: maybe: expected on or off$" "the environment setting is named"
expect 0 "huge pages off" -- env GDCBF_HUGE_PAGES=off "$gdcbf" solve gen:leakage
expect 2 "missing model" -- "$gdcbf" solve

expect 0 "solve the built-in example" -- "$gdcbf" solve gen:leakage --psi smooth --out "$work/solution.json"
expect_stdout "converged" "solve reports convergence"
grep -q '"format": "gdcbf-solution/1"' "$work/solution.json" || { echo "FAIL: solution file"; failures=$((failures + 1)); }

echo "keep me" >"$work/keep.json"
printf '{"format": "gdcbf-mdp/1", "states": [{"choices": [{"next": [[0, 0.5]]}]}]}' >"$work/bad.json"
expect 1 "probabilities that do not sum to 1" -- "$gdcbf" solve "$work/bad.json" --out "$work/keep.json"
expect_stderr "bad.json: states\[0\].choices\[0\].next: probabilities sum to 0.5" "error names file and path"
grep -q "keep me" "$work/keep.json" || { echo "FAIL: output overwritten after bad input"; failures=$((failures + 1)); }
expect 1 "missing file" -- "$gdcbf" solve "$work/none.json"
expect 1 "unknown format" -- "$gdcbf" solve "$work/model.xyz"
expect 1 "unknown generator" -- "$gdcbf" solve gen:nothing
expect 1 "not converged within max-iter" -- "$gdcbf" solve gen:leakage --psi maximum --max-iter 3
# No sweep proves nothing numerically: every verdict uncertain, the bound null; the graph verdicts stay exact.
expect 0 "solve with no sweep" -- "$gdcbf" solve gen:corridor:5 --max-iter 0 --exact-set --out "$work/nosweep.json"
expect_stdout "uncertain verdicts 9" "no sweep: all 9 verdicts uncertain"
expect_stdout "graph-exact safe states" "no sweep: the graph-exact count is printed"
grep -q '"error_bound": null' "$work/nosweep.json" || { echo "FAIL: no sweep writes a null bound"; failures=$((failures + 1)); }
grep -q '"certain": true' "$work/nosweep.json" && { echo "FAIL: a certain verdict without a sweep"; failures=$((failures + 1)); }
grep -q '"exact_safe": true' "$work/nosweep.json" || { echo "FAIL: no sweep keeps the exact verdicts"; failures=$((failures + 1)); }

expect 0 "leakage on the built-in example" -- "$gdcbf" leakage
expect_stdout "standard critic prefers a_u (UNSAFE); safety-aware critic prefers a_s (safe)" "leakage preferences"
expect 0 "solve with the exact set" -- "$gdcbf" solve gen:corridor:5 --exact-set --out "$work/corridor.json"
grep -q '"steps_to_violation": 0' "$work/corridor.json" || { echo "FAIL: exact set in the solution"; failures=$((failures + 1)); }
expect 0 "render dot" -- "$gdcbf" render gen:grid:4x3:hazards=0.3:seed=1 -o "$work/grid.dot"
grep -q 'pos="72,-0"' "$work/grid.dot" || { echo "FAIL: grid drawn with fixed positions"; failures=$((failures + 1)); }
expect 0 "render svg" -- "$gdcbf" render gen:leakage -o "$work/leakage.svg"
grep -q '<svg' "$work/leakage.svg" || { echo "FAIL: svg written"; failures=$((failures + 1)); }
expect 0 "render summary" -- "$gdcbf" render gen:grid:30x30:slip=0.1 --max-nodes 100 -o "$work/big.dot"
grep -q 'summary of 900 states' "$work/big.dot" || { echo "FAIL: big model summarised"; failures=$((failures + 1)); }
expect 1 "render to an unknown format" -- "$gdcbf" render gen:leakage -o "$work/picture.gif"
# Graphviz runs without a shell: a quote in the name is a name; a missing directory is named as such,
# and Graphviz's own complaint reaches the line (a stand-in dot that fails on purpose).
expect 0 "render to a name with a quote" -- "$gdcbf" render gen:leakage -o "$work/it's here.svg"
[[ -s "$work/it's here.svg" ]] || { echo "FAIL: the picture with a quote in its name is missing"; failures=$((failures + 1)); }
expect 1 "render into a missing directory" -- "$gdcbf" render gen:leakage -o "$work/missing/leakage.svg"
expect_stderr "missing/leakage.svg: cannot write: No such file or directory" "the missing directory is named"
mkdir -p "$work/failing_bin"
printf '#!/bin/sh\necho "Error: the stand-in fails" >&2\nexit 3\n' >"$work/failing_bin/dot"
chmod +x "$work/failing_bin/dot"
expect 1 "Graphviz that fails" -- env PATH="$work/failing_bin:$PATH" "$gdcbf" render gen:leakage -o "$work/failed.svg"
expect_stderr "failed.svg: dot failed (exit 3): Error: the stand-in fails" "Graphviz's own error line is passed on"
[[ ! -e "$work/failed.svg" ]] || { echo "FAIL: a failed drawing left a picture"; failures=$((failures + 1)); }
expect 1 "Graphviz not installed" -- env PATH=/nonexistent "$gdcbf" render gen:leakage -o "$work/none.svg"
expect_stderr "none.svg: dot is not installed (the Debian package graphviz)" "a missing Graphviz names its package"
if ls "$work"/*.tmp.* >/dev/null 2>&1; then echo "FAIL: temporaries left behind: $(ls "$work"/*.tmp.*)"; failures=$((failures + 1)); fi
printf 'S.X\n' >"$work/bad.map"
expect 1 "bad ASCII map" -- "$gdcbf" solve "$work/bad.map"
expect_stderr "bad.map: line 1, column 3: unknown map character 'X'" "map error names line and column"

# PRISM explicit files and DRN: convert there and back, --unsafe-label, malformed rows.
# One-hot samples of a large model would not fit: refused by the memory limit (it was std::bad_alloc).
expect 1 "convert a large model to a one-hot dataset" -- "$gdcbf" convert gen:grid:300x300 -o "$work/huge.h5" --copies 50
expect_stderr "a one-hot dataset of 17999850 samples (359997 choices x 50 copies) with 90000 state dimensions would need 11.8 TiB" "the size is named"
expect 0 "convert a grid to PRISM files" -- "$gdcbf" convert gen:grid:6x6:slip=0.1:hazards=0.2:seed=4 -o "$work/g.tra"
expect 0 "convert PRISM files to DRN" -- "$gdcbf" convert "$work/g.tra" -o "$work/g.drn"
expect 0 "convert DRN back to PRISM" -- "$gdcbf" convert "$work/g.drn" -o "$work/g2.tra"
cmp -s "$work/g.tra" "$work/g2.tra" || { echo "FAIL: PRISM -> DRN -> PRISM changes the .tra"; failures=$((failures + 1)); }
expect 0 "solve the generated grid" -- "$gdcbf" solve gen:grid:6x6:slip=0.1:hazards=0.2:seed=4 --show 0
grep 'persistently safe' "$work/out" >"$work/direct"
expect 0 "solve the PRISM export with --unsafe-label" -- "$gdcbf" solve "$work/g.tra" --unsafe-label unsafe --show 0
grep 'persistently safe' "$work/out" | cmp -s - "$work/direct" || { echo "FAIL: PRISM export solves differently"; failures=$((failures + 1)); }
expect 1 "unknown label" -- "$gdcbf" solve "$work/g.tra" --unsafe-label nothing
expect_stderr "no label 'nothing' in the model (its labels: init, deadlock, unsafe)" "unknown label lists the labels"
expect 1 "label on a model without labels" -- "$gdcbf" solve gen:leakage --unsafe-label unsafe
printf '2 2 2\n0 0 1 0.5\n1 0 1 1\n' >"$work/bad.tra"
expect 1 "PRISM choice that does not sum to 1" -- "$gdcbf" solve "$work/bad.tra"
expect_stderr "bad.tra: line 2: the probabilities of this choice sum to 0.5" "PRISM error names file and line"
printf '@type: MDP\n@nr_states\n1\n@model\nstate 0\n\taction a\n\t\t0 ; 1\n' >"$work/bad.drn"
expect 1 "DRN transition without a colon" -- "$gdcbf" solve "$work/bad.drn"
expect_stderr "bad.drn: line 7: expected \`target : probability\`" "DRN error names file and line"

# The dataset-restricted operator and warm starts.
printf '# s a s\x27\nc0 right c1\nc1 right c2\nc2 left c1\n' >"$work/data.txt"
expect 0 "solve with a dataset" -- "$gdcbf" solve gen:corridor:4 --dataset "$work/data.txt" --out "$work/data-solution.json"
expect_stdout "pairs seen 3 of 7; data-end states 1" "dataset summary"
grep -q '"in_data": false' "$work/data-solution.json" || { echo "FAIL: in_data in the solution"; failures=$((failures + 1)); }
printf 'c0 right c3\n' >"$work/bad-data.txt"
expect 1 "impossible triple" -- "$gdcbf" solve gen:corridor:4 --dataset "$work/bad-data.txt"
expect_stderr "bad-data.txt: line 1: the model cannot go from c0 by right to c3" "triple error names file and line"
expect 0 "write a solution" -- "$gdcbf" solve gen:corridor:6 --out "$work/corridor.json"
expect 0 "warm start from it" -- "$gdcbf" solve gen:corridor:6 --q0 "$work/corridor.json"
expect_stdout "converged after 1 sweeps" "warm start converges at once"
expect 1 "warm start from another model's solution" -- "$gdcbf" solve gen:corridor:5 --q0 "$work/corridor.json"
expect 0 "solve in breadth-first order" -- "$gdcbf" solve gen:random:300:seed=3 --renumber bfs --out "$work/bfs.json"
expect 0 "solve in model order" -- "$gdcbf" solve gen:random:300:seed=3 --out "$work/plain.json"
sed 's/"iterations".*//' "$work/bfs.json" | cmp -s - <(sed 's/"iterations".*//' "$work/plain.json") || { echo "FAIL: --renumber bfs changes the solution"; failures=$((failures + 1)); }

# Theorem checks: verify on a counterexample of proofs/, audit on a few models, bad options.
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
expect 0 "verify a counterexample" -- "$gdcbf" verify "$source_dir/proofs/counterexamples/f1-smooth.json" --psi smooth --json "$work/verify.json"
expect_stdout "^f1 .* smooth .* fails" "the counterexample fails f1"
expect_stdout "witness: Q\*(s0, a2) = -0.28 < 0 on a doomed pair" "with its witness"
grep -q '"format": "gdcbf-verify/1"' "$work/verify.json" || { echo "FAIL: verify --json"; failures=$((failures + 1)); }
expect 0 "verify several gammas" -- "$gdcbf" verify gen:chute:8 --psi smooth --gamma 0.5,0.9
expect_stdout "51 checks\|34 checks" "two gammas give two sets of checks"
# Ctrl-C between verify's stages (about 50 s in all here): the finished checks printed, no report file,
# exit 130. Its progress shows off a terminal once a stage has run 10 s.
"$gdcbf" verify gen:grid:150x150 --json "$work/verify-int.json" >"$work/verify-int.out" 2>"$work/verify-int.err" &
pid=$!
for _ in $(seq 1200); do grep -q "^verify: [0-9]*/18 stages" "$work/verify-int.err" && break; sleep 0.1; done
kill -INT $pid
wait $pid
code=$?
if [[ $code -ne 130 ]] || ! grep -q "^gdcbf: verify interrupted after [0-9]* of 18 stages: the checks above are complete; no JSON written$" "$work/verify-int.err" ||
  [[ -e "$work/verify-int.json" ]] || ! grep -q "checks: " "$work/verify-int.out"; then
  echo "FAIL: SIGINT during verify: exit $code; $(cat "$work/verify-int.err")"
  failures=$((failures + 1))
else
  echo "ok: SIGINT during verify prints the finished checks and exits 130"
fi
expect 2 "verify with an unknown psi" -- "$gdcbf" verify gen:chute:8 --psi softmax
expect 2 "verify with gamma 1.5" -- "$gdcbf" verify gen:chute:8 --gamma 1.5
expect 1 "verify a missing file" -- "$gdcbf" verify "$work/none.json"
expect 0 "a small audit" -- "$gdcbf" audit --cases 24 --counterexamples "$work/ce" --json "$work/audit.json" --markdown "$work/audit.md"
expect_stdout "audit: 24 of 24 models" "audit counts its models"
[[ -f "$work/ce/d-additive.json" ]] || { echo "FAIL: audit saved no counterexample for d/additive"; failures=$((failures + 1)); }
grep -q '^| f1 | Lemma 3.2 |' "$work/audit.md" || { echo "FAIL: audit --markdown table"; failures=$((failures + 1)); }
expect 2 "audit with zero cases" -- "$gdcbf" audit --cases 0
expect 0 "render three mixing functions side by side" -- "$gdcbf" render "$source_dir/examples/gridworld/rooms.map" --psi maximum,smooth,additive -o "$work/rooms.dot"
grep -q 'p2s0' "$work/rooms.dot" || { echo "FAIL: no third panel in the side-by-side picture"; failures=$((failures + 1)); }
expect 1 "side by side needs a drawn layout" -- "$gdcbf" render gen:random:5 --psi maximum,smooth -o "$work/random.dot"
printf 'slip = 2\nS.G\n' >"$work/bad.map"
expect 1 "map setting out of range" -- "$gdcbf" verify "$work/bad.map"
expect_stderr "bad.map: line 1: unknown setting 'slip' or value out of range" "map setting error names file and line"

# The neural trainer: a dataset from a gridworld, a short run, resume, Ctrl-C, critics, bad options.
expect 0 "convert a model to an offline dataset" -- "$gdcbf" convert gen:grid:4x4:hazards=0.2:seed=3 -o "$work/grid.h5" --copies 8
expect_stdout "one-hot" "dataset summary"
train_small=(--hidden 16,16 --batch-size 32 --metrics-every 50 --checkpoint-every 100)
expect 0 "train a short run" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/run" --steps 200 "${train_small[@]}"
[[ -f "$work/run/checkpoint.h5" && -f "$work/run/metrics.csv" && -f "$work/run/config.json" ]] || { echo "FAIL: run files"; failures=$((failures + 1)); }
[[ $(wc -l <"$work/run/metrics.csv") -eq 5 ]] || { echo "FAIL: 4 metric rows expected"; failures=$((failures + 1)); }
expect 0 "resume to 300 steps" -- "$gdcbf" train -o "$work/run" --resume --steps 300
expect_stdout "trained at step 300" "resume continues"
# No options: the recommended configuration; --preset paper: Table 5 as printed.
grep -q '"psi": "smooth"' "$work/run/config.json" && grep -q '"tau_h": 0.05' "$work/run/config.json" &&
  grep -q '"normalize_observations": true' "$work/run/config.json" && echo "ok: the default is the recommended configuration" ||
  { echo "FAIL: default configuration: $(cat "$work/run/config.json")"; failures=$((failures + 1)); }
expect 0 "train with the paper's preset" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/run-paper" --steps 50 --preset paper "${train_small[@]}"
grep -q '"psi": "maximum"' "$work/run-paper/config.json" && grep -q '"tau_h": 0.15' "$work/run-paper/config.json" &&
  grep -q '"normalize_observations": false' "$work/run-paper/config.json" && echo "ok: --preset paper is Table 5" ||
  { echo "FAIL: --preset paper: $(cat "$work/run-paper/config.json")"; failures=$((failures + 1)); }
printf 'steps = 150\npsi = "additive"\nhidden = [16, 16]\nbatch-size = 32\n' >"$work/run.toml"
expect 0 "train from a config file" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/run-config" --config "$work/run.toml"
grep -q '"psi": "additive"' "$work/run-config/config.json" || { echo "FAIL: --config did not set psi"; failures=$((failures + 1)); }
# A run's config.json fed back reproduces the run bit for bit (every field under its one name).
expect 0 "train with settings" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/run-a" --steps 120 --psi add --lr 0.002 \
  --tau-h 0.1 --qh-loss expectile --qh-tau 0.7 --normalize --critic-ensemble 1 --seed 5 --reward-target standard "${train_small[@]}"
# The record holds the budget, the cadence and the data too: --config alone, at a budget that is not
# the default, trains the same run (the data from the record, checked against its checksum).
expect 0 "train again from its config.json alone" -- "$gdcbf" train -o "$work/run-b" --config "$work/run-a/config.json"
cmp -s "$work/run-a/config.json" "$work/run-b/config.json" && cmp -s "$work/run-a/metrics.csv" "$work/run-b/metrics.csv" &&
  grep -q '"steps": 120' "$work/run-b/config.json" && grep -q '"data_checksum": "crc32:' "$work/run-b/config.json" &&
  echo "ok: --config RUN/config.json reproduces the run, its budget included" ||
  { echo "FAIL: the run from config.json differs"; diff "$work/run-a/config.json" "$work/run-b/config.json"; failures=$((failures + 1)); }
cp "$work/grid.h5" "$work/grid-copy.h5"
sed "s|$work/grid.h5|$work/grid-copy.h5|" "$work/run-a/config.json" >"$work/moved.json"
printf 'x' >>"$work/grid-copy.h5"
expect 1 "a record whose data changed" -- "$gdcbf" train -o "$work/none" --config "$work/moved.json"
expect_stderr "grid-copy.h5: the data's checksum is crc32:[0-9a-f]*, the run's record says crc32:[0-9a-f]*: not the run's data$" \
  "the checksum refusal names the data"
[[ ! -e "$work/none/config.json" ]] || { echo "FAIL: a refused record wrote a run"; failures=$((failures + 1)); }
expect 0 "the command line wins over config.json" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/run-c" --steps 20 \
  --config "$work/run-a/config.json" --psi smooth
grep -q '"psi": "smooth"' "$work/run-c/config.json" && grep -q '"learning_rate": 0.002' "$work/run-c/config.json" ||
  { echo "FAIL: command line over config.json"; failures=$((failures + 1)); }
printf '{"psi": "smooth", "learning_rat": 0.1}' >"$work/typo.json"
expect 1 "a config.json with an unknown key" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/none" --config "$work/typo.json"
expect_stderr "unknown configuration key 'learning_rat'" "unknown key named"
expect 1 "a configuration out of range" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/none" --tau-h 1.5
expect_stderr "^gdcbf: gdcbf train: tau_h: 1.5 is not in \[0, 1\]$" "range error names the field and its value"
printf 'threads = 99999\n' >"$work/threads.toml"
expect 1 "a config file's value out of an option's range" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/none" --config "$work/threads.toml"
expect_stderr "threads.toml: threads: must be from 0 to 1024, got 99999$" "the key is named once"
expect 0 "critics of a run" -- "$gdcbf" critics "$work/run" --pairs 200
[[ -f "$work/run/critics.png" && $(wc -l <"$work/run/critics.csv") -eq 201 ]] || { echo "FAIL: critics files"; failures=$((failures + 1)); }
expect 0 "critics along one episode" -- "$gdcbf" critics "$work/run" --episode 0 --no-plot -o "$work/episode0"
[[ $(head -1 "$work/episode0.csv") == "q_h,q_r,cost,reward,v_h,v_r,index" && $(sed -n 2p "$work/episode0.csv" | cut -d, -f7) == 0 ]] ||
  { echo "FAIL: critics --episode columns or order"; failures=$((failures + 1)); }
expect 1 "critics of an episode past the last" -- "$gdcbf" critics "$work/run" --episode 100000 --no-plot -o "$work/none"
expect_stderr "episode 100000 asked for, the dataset has" "the episode error names the count"
expect 2 "train without --data" -- "$gdcbf" train -o "$work/none"
expect 2 "train with an unknown loss" -- "$gdcbf" train --data "$work/grid.h5" -o "$work/none" --qh-loss l3
expect 1 "resume without a checkpoint" -- "$gdcbf" train -o "$work/empty-run" --resume
expect_stderr "checkpoint.h5: no checkpoint here" "resume error names the file"
printf 'not hdf5' >"$work/bad.h5"
expect 1 "train on a file that is not HDF5" -- "$gdcbf" train --data "$work/bad.h5" -o "$work/none"
expect_stderr "bad.h5: not a readable HDF5 file" "dataset error names the file"
# Ctrl-C, and SIGTERM (kill, Slurm's time limit, a stopped Snakemake): a checkpoint and exit 130 (not
# finished, so that a workflow does not mark the run done).
for signal in INT TERM; do
  run_dir=$work/run-${signal,,}
  "$gdcbf" train --data "$work/grid.h5" -o "$run_dir" --steps 100000000 "${train_small[@]}" >"$run_dir.out" 2>&1 &
  pid=$!
  for _ in $(seq 50); do [[ -s "$run_dir/metrics.csv" ]] && break; sleep 0.1; done
  sleep 0.5
  kill -$signal $pid
  wait $pid
  code=$?
  if [[ $code -ne 130 ]] || ! grep -q "interrupted at step" "$run_dir.out" || [[ ! -f "$run_dir/checkpoint.h5" ]]; then
    echo "FAIL: SIG$signal during train: exit $code; $(cat "$run_dir.out")"
    failures=$((failures + 1))
  else
    echo "ok: SIG$signal during train writes a checkpoint and exits 130"
  fi
done

# Tasks: list, collect, evaluate a run trained on the collected data.
expect 0 "list the tasks" -- "$gdcbf" tasks
expect_stdout "DoubleIntegrator" "the double integrator is listed"
expect 0 "collect from the double integrator" -- "$gdcbf" collect DoubleIntegrator --episodes 6 --seed 2 -o "$work/di.h5"
expect_stdout "6 episodes, 1200 transitions" "collect summary"
expect 1 "collect from an unknown task" -- "$gdcbf" collect Nope --episodes 2 -o "$work/none.h5"
expect_stderr "unknown task 'Nope'" "unknown task error"
expect 1 "collect with a bad mix" -- "$gdcbf" collect DoubleIntegrator --mix risk=2:1 -o "$work/none.h5"
expect 0 "mislabel costs" -- "$gdcbf" corrupt "$work/di.h5" --mislabel 0.5 --seed 1 -o "$work/di-mislabelled.h5"
expect_stdout "mislabelled" "corrupt summary"
expect 1 "corrupt onto its own input" -- "$gdcbf" corrupt "$work/di.h5" -o "$work/di.h5"
expect 2 "mislabel share above 1" -- "$gdcbf" corrupt "$work/di.h5" --mislabel 1.5 -o "$work/x.h5"
expect 0 "train on collected data" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-di" --steps 60 --hidden 16,16 --batch-size 32 --metrics-every 20
# A learning curve: a row at step 0, every K steps and at the budget's last step; a run whose budget
# is then extended continues the same curve and metrics (tests/crash checks the rows after a kill).
expect 0 "train with a learning curve" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-curve" --steps 50 --hidden 16,16 --batch-size 32 --metrics-every 10 --eval-every 20 --eval-episodes 2 --eval-seeds 1,2
[[ $(cut -d, -f1 "$work/run-curve/curve.csv" | tr '\n' ' ') == "step 0 20 40 50 " &&
  $(head -1 "$work/run-curve/curve.csv") == "step,reward,reward_std,cost,cost_std,zero_cost_share,safe_set_iou" ]] &&
  echo "ok: the curve has its rows" || { echo "FAIL: curve.csv: $(cat "$work/run-curve/curve.csv")"; failures=$((failures + 1)); }
expect 0 "the first half of a curve" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-curve2" --steps 40 --hidden 16,16 --batch-size 32 --metrics-every 10 --checkpoint-every 15 --eval-every 20 --eval-episodes 2 --eval-seeds 1,2
expect 0 "the curve resumed to the budget" -- "$gdcbf" train -o "$work/run-curve2" --resume --steps 50 --eval-every 20 --eval-episodes 2 --eval-seeds 1,2
cmp -s "$work/run-curve/curve.csv" "$work/run-curve2/curve.csv" && cmp -s "$work/run-curve/metrics.csv" "$work/run-curve2/metrics.csv" &&
  echo "ok: a resumed curve is the uninterrupted one" ||
  { echo "FAIL: resumed curve: $(cat "$work/run-curve2/curve.csv")"; failures=$((failures + 1)); }
# Certification beside the curve: the certified shares every --certify-every steps and at the
# budget's end, NaN in the rows between; a cadence off the curve's and a bad grid are refused.
expect 0 "train with certification on the curve" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-certcurve" --steps 50 --hidden 16,16 --batch-size 32 --metrics-every 10 --eval-every 10 --eval-episodes 1 --certify-every 20 --certify-cells 11x11
[[ $(head -1 "$work/run-certcurve/curve.csv") == *",safe_set_iou,certified_of_learnt,certified_of_exact" &&
  $(awk -F, 'NR > 1 { printf "%s:%s ", $1, ($NF == "nan" ? "-" : "c") }' "$work/run-certcurve/curve.csv") == "0:c 10:- 20:c 30:- 40:c 50:c " ]] &&
  echo "ok: the curve holds the certified shares at steps 0, 20, 40 and 50" ||
  { echo "FAIL: certified curve: $(cat "$work/run-certcurve/curve.csv")"; failures=$((failures + 1)); }
expect 0 "train with subdivided certification on the curve" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-certcurve3" --steps 20 --hidden 16,16 --batch-size 32 --metrics-every 10 --eval-every 10 --eval-episodes 1 --certify-every 20 --certify-cells 11x11 --certify-subdivide 1
expect 2 "a subdivision past 8 on the curve" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-certcurve4" --steps 20 --eval-every 10 --certify-every 20 --certify-subdivide 9
expect 1 "certification off the curve's cadence" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-certcurve2" --steps 50 --eval-every 10 --certify-every 15
expect_stderr "must be a multiple of --eval-every 10" "the cadence is named"
expect 1 "certification on a one-cell axis" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-certcurve2" --steps 50 --eval-every 10 --certify-every 20 --certify-cells 1x5
[[ ! -e "$work/run-certcurve2" ]] && echo "ok: a refused run writes nothing" || { echo "FAIL: a refused run left $work/run-certcurve2"; failures=$((failures + 1)); }
for r in run-curve run-curve2; do "$gdcbf" eval "$work/$r" --episodes 1 --json "$work/$r/eval.json" >/dev/null; done
expect 0 "report the curves across runs" -- "$gdcbf" report "$work/run-curve" "$work/run-curve2" -o "$work/report-curves" --scatter-pairs 0
[[ -s "$work/report-curves/di-curves.png" && $(grep -c ',2,' "$work/report-curves/di-curves.csv") -eq 4 &&
  $(head -1 "$work/report-curves/di-curves.csv") == "method,step,runs,reward_mean,reward_std,cost_mean,cost_std" ]] &&
  echo "ok: the report draws the curves with bands over the runs" ||
  { echo "FAIL: report curves: $(cat "$work/report-curves/di-curves.csv" 2>&1)"; failures=$((failures + 1)); }
expect 0 "evaluate the run" -- "$gdcbf" eval "$work/run-di" --task DoubleIntegrator --episodes 2 --seeds 1,2 --json "$work/eval.json"
expect_stdout "normalised reward" "eval summary"
expect_stdout "against the exact one on a 61x61 (p, v) grid: IoU" "eval compares the learnt safe set with the exact one"
grep -q '"format": "gdcbf-eval/1"' "$work/eval.json" || { echo "FAIL: eval --json"; failures=$((failures + 1)); }
grep -q '"return_range_source": "data"' "$work/eval.json" ||
  { echo "FAIL: DoubleIntegrator has no reference returns: the data's range"; failures=$((failures + 1)); }
# A task with reference returns normalises with them, whatever the data's range (DSRL's infos.py).
if "$gdcbf" tasks | grep -q '^SwimmerVelocity'; then
  expect 0 "collect a little swimmer data" -- "$gdcbf" collect SwimmerVelocity --episodes 2 --seed 3 -o "$work/swim.h5"
  expect 0 "train on it briefly" -- "$gdcbf" train --data "$work/swim.h5" -o "$work/run-swim" --steps 20 "${train_small[@]}"
  expect 0 "evaluate the swimmer" -- "$gdcbf" eval "$work/run-swim" --episodes 1 --json "$work/run-swim/eval.json"
  expect_stdout "(reference returns 0.07114 .. 239)" "eval names the reference returns"
  grep -q '"return_range_source": "reference"' "$work/run-swim/eval.json" &&
    /usr/bin/python3 -c "import json, sys; r = json.load(open(sys.argv[1]))['return_range']; sys.exit(r != [0.07114458084106445, 238.95831298828125])" "$work/run-swim/eval.json" &&
    echo "ok: SwimmerVelocity is normalised by DSRL's reference returns" ||
    { echo "FAIL: SwimmerVelocity's return range"; failures=$((failures + 1)); }
fi
expect 1 "evaluate on a task of other dimensions" -- "$gdcbf" eval "$work/run" --task DoubleIntegrator
[[ -s "$work/eval.safe-set.csv" ]] && echo "ok: eval writes the safe-set grid beside its JSON" ||
  { echo "FAIL: no eval.safe-set.csv"; failures=$((failures + 1)); }
# Fair evaluation: two action rules (which draw different numbers of samples) meet the same initial states.
"$gdcbf" convert gen:grid:3x3 -o "$work/grid-data.h5" >/dev/null
cp "$work/run-di/checkpoint.h5" "$work/checkpoint-before.h5"
expect 1 "resume on a dataset of another width" -- "$gdcbf" train -o "$work/run-di" --resume --data "$work/grid-data.h5" --steps 80
expect_stderr "grid-data.h5: observations: has 9 dimensions, the run in .* was trained on 4" "resume names the dataset, the key and both widths"
cmp -s "$work/run-di/checkpoint.h5" "$work/checkpoint-before.h5" || { echo "FAIL: a refused resume changed the checkpoint"; failures=$((failures + 1)); }
expect 0 "evaluate with the actor's mean" -- "$gdcbf" eval "$work/run-di" --episodes 3 --seeds 4,5 --action-rule mean --json "$work/eval-mean.json"
expect 0 "evaluate with argmin Q_h" -- "$gdcbf" eval "$work/run-di" --episodes 3 --seeds 4,5 --action-rule argmin-qh --json "$work/eval-argmin.json"
starts() { tr -d ' \n' <"$1" | grep -o '"initial_observation":\[[^]]*\]\|"task_seed":[0-9]*'; }
if [[ $(starts "$work/eval-mean.json" | wc -l) -eq 12 ]] && diff <(starts "$work/eval-mean.json") <(starts "$work/eval-argmin.json") >/dev/null; then
  echo "ok: every episode starts from the same task seed and state under both rules"
else
  echo "FAIL: evaluations of two rules start from different states"; failures=$((failures + 1))
fi
expect 0 "collect a single episode" -- "$gdcbf" collect DoubleIntegrator --episodes 1 --seed 2 -o "$work/di-one.h5"
expect 1 "evaluate against a return range of one episode" -- "$gdcbf" eval "$work/run-di" --data "$work/di-one.h5" --episodes 1
expect_stderr "span no range" "a degenerate return range is named"
# A task with settings: recorded in the data, and eval (no --task) compares on the run's own dynamics.
expect 0 "collect with task settings" -- "$gdcbf" collect DoubleIntegrator:position_limit=0.8:max_force=2 --episodes 4 --seed 3 -o "$work/di-set.h5"
expect 0 "train on it" -- "$gdcbf" train --data "$work/di-set.h5" -o "$work/run-di-set" --steps 20 --hidden 16,16 --batch-size 32 --metrics-every 10
expect 0 "evaluate on the data's task" -- "$gdcbf" eval "$work/run-di-set" --episodes 1 --json "$work/run-di-set/eval.json"
grep -q '"task": "DoubleIntegrator:position_limit=0.8:max_force=2"' "$work/run-di-set/eval.json" ||
  { echo "FAIL: eval on the data's task spec"; failures=$((failures + 1)); }
awk -F, 'NR > 1 && NF == 5 && ($1 > 0.96 || $1 < -0.96) { bad = 1 } END { exit bad }' "$work/run-di-set/eval.safe-set.csv" &&
  echo "ok: the safe-set grid spans the run's limit" || { echo "FAIL: safe-set grid ignores the run's limit"; failures=$((failures + 1)); }
expect 1 "a setting the task does not have" -- "$gdcbf" collect DoubleIntegrator:mass=2 --episodes 1 -o "$work/none.h5"
expect_stderr "DoubleIntegrator has no setting 'mass'" "unknown setting named"
# DSRL-style data: an expert of one short epoch, its replay, the summary, and the errors.
expect 0 "a one-epoch expert" -- "$gdcbf" expert BallRun --dir "$work/expert" --budget 0.001 --steps-per-epoch 500 -o "$work/expert.h5"
expect_stdout "wrote $work/expert.h5" "the expert writes its dataset"
expect 0 "replay the expert's snapshots" -- "$gdcbf" collect BallRun --generator dsrl --experts "$work/expert/snapshots.h5" --episodes 12 --seed 2 -o "$work/replay.h5"
expect_stdout "12 episodes replayed" "the replay says what it replayed"
expect 0 "summarise the replay" -- "$gdcbf" summary "$work/replay.h5" --markdown
expect_stdout "| BallRun |" "the summary row names the task"
expect 1 "resume an expert with other options" -- "$gdcbf" expert BallRun --dir "$work/expert" --budget 0.001 --seed 3
expect_stderr "belongs to another run" "another run's directory refused"
expect 1 "an expert for a task without a schedule" -- "$gdcbf" expert DoubleIntegrator --dir "$work/expert-di"
expect_stderr "no DSRL expert schedule" "no schedule named"
expect 1 "replay another task's snapshots" -- "$gdcbf" collect BallCircle --generator dsrl --experts "$work/expert/snapshots.h5" -o "$work/none.h5"
expect_stderr "not 'BallCircle'" "the snapshots' task named"
printf 'not hdf5' >"$work/junk.h5"
expect 1 "replay a damaged snapshot file" -- "$gdcbf" collect BallRun --generator dsrl --experts "$work/junk.h5" -o "$work/none.h5"
[[ ! -e "$work/none.h5" ]] || { echo "FAIL: a failed collect wrote its output"; failures=$((failures + 1)); }
expect 2 "an unknown generator" -- "$gdcbf" collect BallRun --generator scripts -o "$work/none.h5"
expect 1 "settings for a task without them" -- "$gdcbf" collect BallRun:dt=0.1 --episodes 1 -o "$work/none.h5"
expect_stderr "task 'BallRun' takes no settings" "settings refused"

# Reports: a second seed of the same method, then the table and the plots.
expect 0 "train a second seed" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-di-2" --steps 60 --seed 2 --hidden 16,16 --batch-size 32 --metrics-every 20
expect 0 "evaluate the second seed" -- "$gdcbf" eval "$work/run-di-2" --task DoubleIntegrator --episodes 2 --json "$work/run-di-2/eval.json"
cp "$work/eval.json" "$work/run-di/eval.json"
cp "$work/eval.safe-set.csv" "$work/run-di/eval.safe-set.csv"
expect 0 "report two seeds" -- "$gdcbf" report "$work/run-di" "$work/run-di-2" -o "$work/report" --scatter-pairs 500
expect_stdout "| smooth/safety-aware/l1 | 2 |" "report groups the two seeds into one row"
for f in report.md report.csv run-di-curves.png run-di-critics.png run-di-safe-set.png run-di-2-curves.png; do
  [[ -s "$work/report/$f" ]] || { echo "FAIL: report did not write $f"; failures=$((failures + 1)); }
done
[[ $(grep -c "^DoubleIntegrator,di.h5,smooth/safety-aware/l1,.*run-di.*,60$" "$work/report/runs.csv") -eq 2 ]] &&
  echo "ok: runs.csv has one row per evaluation, with the steps trained" || { echo "FAIL: runs.csv: $(cat "$work/report/runs.csv")"; failures=$((failures + 1)); }
grep -q "^DoubleIntegrator,di.h5,smooth/safety-aware/l1,2," "$work/report/report.csv" && echo "ok: report CSV row" ||
  { echo "FAIL: report CSV row: $(cat "$work/report/report.csv")"; failures=$((failures + 1)); }
expect 0 "train another setting" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-di-tau" --steps 60 --tau-h 0.15 --hidden 16,16 --batch-size 32 --metrics-every 20
expect 0 "evaluate the other setting" -- "$gdcbf" eval "$work/run-di-tau" --task DoubleIntegrator --episodes 2 --json "$work/run-di-tau/eval.json"
expect 1 "report one run twice" -- "$gdcbf" report "$work/run-di" "$work/run-di/" -o "$work/report-twice" --no-plots
expect_stderr "run-di/: given twice (also as .*run-di): it would count twice in the averages" "a run given twice is refused"
expect 0 "report without a single run's picture" -- "$gdcbf" report "$work/run-di" "$work/run-di-2" -o "$work/report-summary" --no-run-plots
[[ -s "$work/report-summary/report.md" && -z $(ls "$work/report-summary" | grep '[.]png$') ]] && ! grep -q '^!\[' "$work/report-summary/report.md" &&
  echo "ok: --no-run-plots draws and links no picture of a single run" ||
  { echo "FAIL: --no-run-plots: $(ls "$work/report-summary")"; failures=$((failures + 1)); }
expect 0 "report two settings of one method" -- "$gdcbf" report "$work/run-di" "$work/run-di-2" "$work/run-di-tau" -o "$work/report-tau" --no-plots
expect_stdout "| smooth/safety-aware/l1 tau_h=0.05 | 2 |" "seeds of one setting stay one row"
expect_stdout "| smooth/safety-aware/l1 tau_h=0.15 | 1 |" "another setting is its own row, named by what differs"
# A baseline by name: its row in the report is the method's name.
expect 0 "train the bc-safe baseline" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-bc" --method bc-safe --steps 40 --hidden 16,16 --batch-size 32 --metrics-every 20
grep -q '"method": "bc-safe"' "$work/run-bc/config.json" && grep -q '"safe_episodes_only": true' "$work/run-bc/config.json" ||
  { echo "FAIL: --method bc-safe settings"; failures=$((failures + 1)); }
expect 0 "evaluate the baseline" -- "$gdcbf" eval "$work/run-bc" --episodes 2 --json "$work/run-bc/eval.json"
expect 0 "report a method beside a baseline" -- "$gdcbf" report "$work/run-di" "$work/run-bc" -o "$work/report-bc" --no-plots
expect_stdout "| bc-safe | 1 |" "the baseline's row is named by its method"
expect 0 "evaluate the baseline under the paper's rule too" -- "$gdcbf" eval "$work/run-bc" --episodes 2 --action-rule argmin-qh --json "$work/run-bc/eval-argmin.json"
expect 0 "report both evaluations" -- "$gdcbf" report "$work/run-bc" -o "$work/report-rules" --no-plots
expect_stdout "| bc-safe | 1 |" "the run's own rule keeps the method's row"
expect_stdout "| bc-safe \\[argmin-qh\\] | 1 |" "another action rule is its own row"
expect 2 "an unknown method" -- "$gdcbf" train --data "$work/di.h5" -o "$work/none" --method bc
expect 1 "report on a directory without evaluations" -- "$gdcbf" report "$work/run-int" -o "$work/report-none"
expect_stderr "no eval" "report without evaluations names the problem"
printf '{"format": "gdcbf-eval/1", "task": ' > "$work/run-int/eval-broken.json"
expect 1 "report on a broken evaluation file" -- "$gdcbf" report "$work/run-int" -o "$work/report-none"
expect_stderr "eval-broken.json: not valid JSON" "broken evaluation named"

# certify: the summary, the per-cell CSV and the picture; refusals name the problem.
expect 0 "certify a run" -- "$gdcbf" certify "$work/run-di" --cells 21x21 --phase any --arcs 2 --json "$work/certify.json"
[[ -s "$work/certify.png" && $(wc -l <"$work/certify.csv") -eq 442 && $(head -1 "$work/certify.csv") == "p_lo,p_hi,v_lo,v_hi,learnt,certified,exact,doomed,claimed" ]] &&
  grep -q '"format": "gdcbf-certify/1"' "$work/certify.json" && echo "ok: certify files" ||
  { echo "FAIL: certify files"; failures=$((failures + 1)); }
# The critic's interval Lipschitz bounds (what --qh-interval-lipschitz shrinks), one per member.
"$gdcbf" certify "$work/run-di" --cells 21x21 --phase any --arcs 2 --no-plot --json "$work/certify-lip.json" >"$work/certify-lip.out" 2>&1
grep -Eq "^Q_h members' interval Lipschitz bounds in the normalised observation: [0-9.e+-]+, [0-9.e+-]+$" "$work/certify-lip.out" &&
  tr -d ' \n' <"$work/certify-lip.json" | grep -Eq '"qh_interval_lipschitz_bounds":\[[0-9.e+-]+,[0-9.e+-]+\]' &&
  echo "ok: certify reports each member's interval Lipschitz bound" ||
  { echo "FAIL: certify's interval Lipschitz bounds: $(cat "$work/certify-lip.out")"; failures=$((failures + 1)); }
# Ctrl-C while the abstraction is built or its cells are bounded (several seconds at 300x300): exit 130
# at once, saying nothing is certified (no partial proof).
"$gdcbf" certify "$work/run-di" --cells 300x300 --no-plot >"$work/certify-int.out" 2>"$work/certify-int.err" &
pid=$!
sleep 1.5
kill -INT $pid
wait $pid
code=$?
if [[ $code -ne 130 ]] || ! grep -q "^gdcbf: certify interrupted after bounding [0-9]* of [0-9]* cells: nothing is certified$" "$work/certify-int.err"; then
  echo "FAIL: SIGINT during certify: exit $code; $(cat "$work/certify-int.err")"
  failures=$((failures + 1))
else
  echo "ok: SIGINT during certify exits 130 and says nothing is certified"
fi
expect 0 "certify with subdivision" -- "$gdcbf" certify "$work/run-di" --cells 21x21 --phase any --arcs 2 --subdivide 2 --simulate 200 --json "$work/certify-sub.json"
expect_stdout "^subdivision 2: [0-9]* pieces of the open cells bounded" "certify reports each subdivision level"
[[ $(head -1 "$work/certify-sub.csv") == "p_lo,p_hi,v_lo,v_hi,learnt,certified,exact,doomed,claimed,certified_share" &&
   $(wc -l <"$work/certify-sub.csv") -eq 442 ]] && grep -q '"subdivide": 2' "$work/certify-sub.json" &&
  echo "ok: certify --subdivide writes the shares" || { echo "FAIL: certify --subdivide files"; failures=$((failures + 1)); }
expect 2 "certify --subdivide beyond its range" -- "$gdcbf" certify "$work/run-di" --cells 21x21 --subdivide 9
expect 0 "certify with multi-step excursions and the sampled diagnostic" -- "$gdcbf" certify "$work/run-di" --cells 21x21 --phase any --arcs 2 --horizon 4 --samples 8
expect_stdout "sampled diagnostic (not a proof)" "certify reports the sampled diagnostic"
expect 2 "certify --sampled-only without samples" -- "$gdcbf" certify "$work/run-di" --cells 21x21 --sampled-only
expect_stderr "requires --samples" "certify names the missing option"
expect 1 "certify with a malformed grid" -- "$gdcbf" certify "$work/run-di" --cells 21 --json "$work/none.json"
expect_stderr "expected PxV" "the grid error names the form"
expect 1 "certify a grid beyond the memory" -- "$gdcbf" certify "$work/run-di" --cells 100000x100000 --json "$work/none.json"
expect_stderr "^gdcbf: --cells: 100000x100000: a grid of 100000 x 100000 cells would need 93.1 TiB, more than the memory limit" "a grid too large is refused, not a bad_alloc"
expect 2 "evaluate with a fractional seed" -- "$gdcbf" eval "$work/run-di" --seeds 1,2.5
expect_stderr "^gdcbf: --seeds: expected whole numbers separated by commas, got '1,2.5'$" "a list of integers says so"
expect 2 "evaluate with a negative seed" -- "$gdcbf" eval "$work/run-di" --seeds 1,-2
expect_stderr "^gdcbf: --seeds: must be 0 or more, got -2$" "each seed of the list is checked"
expect 0 "train in mixed precision" -- "$gdcbf" train --data "$work/di.h5" -o "$work/run-di-bf16" --steps 20 --hidden 16,16 --batch-size 32 --metrics-every 10 --precision bf16
grep -q '"precision": "bf16"' "$work/run-di-bf16/config.json" && echo "ok: config.json records the precision" ||
  { echo "FAIL: config.json lacks the precision"; failures=$((failures + 1)); }
expect 1 "certify a bf16 run" -- "$gdcbf" certify "$work/run-di-bf16" --cells 21x21 --json "$work/none.json"
expect_stderr "config.json: the run was trained with --precision bf16" "certify refuses what its bounds do not cover"
expect 1 "bf16 on Eigen's kernel" -- "$gdcbf" train --data "$work/di.h5" -o "$work/none-run" --steps 20 --precision bf16 --matrix-kernel eigen
expect_stderr "precision: bf16 runs on matrix_kernel onednn, not eigen" "the precision names the kernel it needs"
[[ ! -e "$work/none-run" ]] || { echo "FAIL: a refused train made its run directory"; failures=$((failures + 1)); }
expect 1 "certify on a task without known dynamics" -- "$gdcbf" certify "$work/run-di" --task BallRun
expect_stderr "the tasks with a sound abstraction so far: DoubleIntegrator, DubinsCar" "certify names what it needs"
[[ ! -e "$work/none.json" ]] || { echo "FAIL: a refused certify wrote a file"; failures=$((failures + 1)); }
cp "$work/certify.json" "$work/certify.csv" "$work/run-di/"
expect 0 "report a certified run" -- "$gdcbf" report "$work/run-di" -o "$work/report-certify"
expect_stdout "### Certified safe sets (gdcbf certify)" "report lists the certificate"
[[ -s "$work/report-certify/run-di-certify.png" ]] || { echo "FAIL: report did not draw the certificate"; failures=$((failures + 1)); }
rm "$work/run-di/certify.json" "$work/run-di/certify.csv"

# Every task collects, trains (a few steps), evaluates and reports from the command line.
task_runs=()
for task in $("$gdcbf" tasks | awk 'NR > 1 { print $1 }'); do
  expect 0 "collect $task" -- "$gdcbf" collect "$task" --episodes 2 --seed 1 -o "$work/$task.h5"
  expect 0 "train on $task" -- "$gdcbf" train --data "$work/$task.h5" -o "$work/run-$task" --steps 20 "${train_small[@]}"
  expect 0 "evaluate on $task" -- "$gdcbf" eval "$work/run-$task" --task "$task" --episodes 1 --json "$work/run-$task/eval.json"
  task_runs+=("$work/run-$task")
done
expect 0 "report over every task" -- "$gdcbf" report "${task_runs[@]}" -o "$work/report-tasks" --scatter-pairs 200
for task in $("$gdcbf" tasks | awk 'NR > 1 { print $1 }'); do
  grep -q "^### $task (data $task.h5)" "$work/report-tasks/report.md" ||
    { echo "FAIL: report lacks $task"; failures=$((failures + 1)); }
done
# One run per task, all of one method: the average row spans every task.
expect_stdout "### Average over the ${#task_runs[@]} task groups above" "report averages over the tasks"
[[ $(grep -c "^smooth/safety-aware/l1,${#task_runs[@]}," "$work/report-tasks/average.csv") -eq 1 ]] &&
  echo "ok: average.csv has the method's row over every task" ||
  { echo "FAIL: average.csv: $(cat "$work/report-tasks/average.csv")"; failures=$((failures + 1)); }

if ((failures)); then
  echo "$failures failure(s)"
  exit 1
fi
echo "all command line checks passed"
