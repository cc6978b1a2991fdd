// Gradient steps per second of Algorithm 1's full step (batch 512, ensembles of 2) at the paper's 2 x 256
// ReLU critics for observation/action sizes 8/2, 40/2, 72/2 and 27/8, and at the 2 x 64 networks of the
// DoubleIntegrator recipe (obs/act 4/1 and 8/2), on 1 and 2 threads, with the FLOPs of a step turned
// into GFLOP/s; against Eigen's own single-precision GEMM rate of a hidden layer's product at the same
// width (W x W weights times W x 512 activations) measured in this binary (one product per thread, two
// at once on 2 threads).
#include "gdcbf/neural/agent.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>

namespace {

using gdcbf::neural::FloatMatrix;

void BM_eigen_gemm(benchmark::State& state) {
  const int width = int(state.range(0)), threads = int(state.range(1));
  std::vector<FloatMatrix> w, x, z;
  for (int t = 0; t < threads; ++t) {
    w.push_back(FloatMatrix::Random(width, width));
    x.push_back(FloatMatrix::Random(width, 512));
    z.emplace_back(width, 512);
  }
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int t = 0; t < threads; ++t) z[t].noalias() = w[t] * x[t];
    benchmark::DoNotOptimize(z[0].data());
  }
  const double flops = 2.0 * width * width * 512 * threads;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_train_step(benchmark::State& state) {
  const int obs = int(state.range(0)), act = int(state.range(1)), width = int(state.range(2)),
            threads = int(state.range(3));
  omp_set_num_threads(threads);
  gdcbf::neural::AgentConfig config;  // Table 5: batch 512, ensembles of 2
  config.hidden = {width, width};
  gdcbf::neural::Agent agent(config, obs, act, -1.0);
  agent.initialize();
  gdcbf::neural::Minibatch batch(obs, act, config.batch_size);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (auto* m : {&batch.s, &batch.a, &batch.s_next})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = u(rng);
  batch.sa << batch.s, batch.a;
  for (Eigen::Index i = 0; i < batch.r.size(); ++i) {
    batch.r(i) = u(rng);
    batch.h(i) = u(rng) > 0.8f ? 1.0f : -1.0f;
    batch.not_done(i) = 1.0f;
  }
  agent.train_step(batch, false);  // the first step plans the team's work and touches fresh memory
  for (auto _ : state) benchmark::DoNotOptimize(agent.train_step(batch, false));
  state.counters["steps/s"] = benchmark::Counter(1, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] = benchmark::Counter(agent.flops_per_step() * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MFLOP/step"] = agent.flops_per_step() * 1e-6;
}

}  // namespace

BENCHMARK(BM_eigen_gemm)->ArgsProduct({{64, 256}, {1, 2}})->ArgNames({"width", "threads"})->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_train_step)
    ->ArgsProduct({{8}, {2}, {256}, {1, 2}})
    ->Args({40, 2, 256, 1})->Args({40, 2, 256, 2})
    ->Args({72, 2, 256, 1})->Args({72, 2, 256, 2})
    ->Args({27, 8, 256, 1})->Args({27, 8, 256, 2})
    ->Args({4, 1, 64, 1})->Args({4, 1, 64, 2})
    ->Args({8, 2, 64, 1})->Args({8, 2, 64, 2})
    ->ArgNames({"obs", "act", "width", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
