// Environment steps per second of every built-in task on one core (a fixed sinusoidal action sequence,
// resets at the episode ends), and the wall time of collecting 1e6 transitions with the behaviour mix
// on all cores. Tables in docs/performance.md.
#include "gdcbf/experiments/collect.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace gdcbf::neural;
using namespace gdcbf::envs;
using namespace gdcbf::experiments;

namespace {

void task_steps(benchmark::State& state, const std::string& name) {
  std::unique_ptr<Task> task = make_task(name);
  task->reset(1);
  State a(task->action_size());
  std::uint64_t t = 0, episode = 1;
  for (auto _ : state) {
    for (Eigen::Index k = 0; k < a.size(); ++k) a(k) = std::sin(0.1 * double(t) + double(k));
    StepResult r = task->step(a);
    benchmark::DoNotOptimize(r.reward);
    if (r.timeout || r.terminal) task->reset(++episode);
    ++t;
  }
  state.counters["steps/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}

// Collection of 1e6 transitions (episodes enough for them), on every core, as `gdcbf collect` does.
void collect_million(benchmark::State& state, const std::string& name) {
  const std::size_t episodes = (1'000'000 + std::size_t(make_task(name)->episode_length()) - 1) /
                               std::size_t(make_task(name)->episode_length());
  for (auto _ : state) {
    CollectOptions o;
    o.task = name;
    o.episodes = episodes;
    o.seed = 1;
    o.mix = default_behaviour_mix(name);
    Dataset d = collect(o);
    benchmark::DoNotOptimize(d.rewards.data());
    state.counters["transitions"] = double(d.size());
  }
}

const bool registered = [] {
  for (const std::string& name : task_names()) {
    benchmark::RegisterBenchmark(("task_steps/" + name).c_str(), task_steps, name);
    benchmark::RegisterBenchmark(("collect_1e6/" + name).c_str(), collect_million, name)
        ->Unit(benchmark::kSecond)
        ->Iterations(1)
        ->UseRealTime();
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
