// One sweep of the exact operator B and the graph-exact safe set on a 1000x1000 slippery gridworld
// (1e6 states, 4 actions, up to 4 successors) and on a random model of the same size, beside a
// STREAM-like triad that measures the machine's memory bandwidth. Bytes per sweep: every choice reads
// h and its transition offset and reads/writes Q (24 B), every transition reads its successor index
// (4 B) and the successor's value (8 B, random access), every state reads its choice offset and
// reads/writes V (20 B).
#include "gdcbf/core/psi.hpp"
#include "gdcbf/tabular/exact_safe_set.hpp"
#include "gdcbf/tabular/generators.hpp"
#include "gdcbf/tabular/renumber.hpp"
#include "gdcbf/tabular/value_iteration.hpp"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace gdcbf::tabular;

const Model& grid_model() {
  static const Model m = generate("gen:grid:1000x1000:slip=0.1:hazards=0.05:seed=1");
  return m;
}
const Model& random_model() {
  static const Model m = [] {
    const Model& g = grid_model();
    RandomMdpSpec spec;
    spec.states = static_cast<std::uint32_t>(g.num_states());
    spec.actions = 4;
    spec.branching = static_cast<std::uint32_t>((g.num_transitions() + g.num_choices() / 2) / g.num_choices());
    spec.unsafe = 0.05;
    return random_mdp(spec);
  }();
  return m;
}

// The same models in other state orders: the grid scattered by a random permutation, and both the
// scattered grid and the random model renumbered breadth-first.
const Model& shuffled_grid_model() {
  static const Model m = renumber_states(grid_model(), shuffled_order(grid_model().num_states(), 7)).model;
  return m;
}
const Model& bfs_shuffled_grid_model() {
  static const Model m = renumber_states(shuffled_grid_model(), breadth_first_order(shuffled_grid_model())).model;
  return m;
}
const Model& bfs_random_model() {
  static const Model m = renumber_states(random_model(), breadth_first_order(random_model())).model;
  return m;
}

double sweep_bytes(const Model& m) {
  return 24.0 * m.num_choices() + 12.0 * m.num_transitions() + 20.0 * m.num_states();
}

void sweep(benchmark::State& state, const Model& m) {
  SolveOptions options;
  options.threads = static_cast<int>(state.range(0));
  std::vector<double> q = m.h, v(m.num_states()), previous(m.num_states());
  state_values(m, q, v);
  const gdcbf::Smooth psi{0.99};
  const bool scattered = gdcbf::tabular::detail::successors_scattered(m);  // once, as solve() does
  for (auto _ : state) benchmark::DoNotOptimize(sweep_once(m, psi, options, q, v, previous, scattered));
  state.counters["transitions/s"] = benchmark::Counter(double(m.num_transitions()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GB/s"] = benchmark::Counter(sweep_bytes(m) / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_sweep_grid(benchmark::State& state) { sweep(state, grid_model()); }
void BM_sweep_random(benchmark::State& state) { sweep(state, random_model()); }
void BM_sweep_random_bfs(benchmark::State& state) { sweep(state, bfs_random_model()); }
void BM_sweep_grid_shuffled(benchmark::State& state) { sweep(state, shuffled_grid_model()); }
void BM_sweep_grid_shuffled_bfs(benchmark::State& state) { sweep(state, bfs_shuffled_grid_model()); }

// A whole solve of a model of one block (6 states): the sweeps run on the calling thread whatever the
// thread count, since a team costs more than such a sweep (value_iteration.hpp).
void BM_solve_one_block(benchmark::State& state) {
  static const Model m = generate("gen:corridor:6");
  SolveOptions options;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(solve(m, gdcbf::Smooth{0.99}, options).iterations);
}

void BM_breadth_first_order_random(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(breadth_first_order(random_model()).data());
}

void exact_set(benchmark::State& state, const Model& m) {
  for (auto _ : state) benchmark::DoNotOptimize(compute_exact_safe_set(m).num_safe_states);
  state.counters["transitions/s"] = benchmark::Counter(double(m.num_transitions()), benchmark::Counter::kIsIterationInvariantRate);
}
void BM_exact_safe_set_grid(benchmark::State& state) { exact_set(state, grid_model()); }
void BM_exact_safe_set_random(benchmark::State& state) { exact_set(state, random_model()); }

// a = b + s c over arrays far larger than the caches: 24 bytes per element.
void BM_triad(benchmark::State& state) {
  const std::size_t n = 1 << 25;
  std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
    benchmark::DoNotOptimize(a.data());
  }
  state.counters["GB/s"] = benchmark::Counter(24.0 * n / 1e9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_triad)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep_grid)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep_random)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep_random_bfs)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep_grid_shuffled)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_sweep_grid_shuffled_bfs)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_solve_one_block)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_breadth_first_order_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_exact_safe_set_grid)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_exact_safe_set_random)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
