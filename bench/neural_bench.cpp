// Gradient steps per second of Algorithm 1's full step (batch 512, ensembles of 2) at the paper's 2 x 256
// ReLU critics for observation/action sizes 8/2, 40/2, 72/2 and 27/8, and at the 2 x 64 networks of the
// DoubleIntegrator recipe (obs/act 4/1 and 8/2), on 1 and 2 threads and on each matrix kernel, with the
// FLOPs of a step turned into GFLOP/s; against each kernel's single-precision GEMM rate on the step's
// own product shapes (gemm_shapes.hpp) measured in this binary (one product per thread, two at once on
// 2 threads). Product kinds: 0 Eigen, 1 oneDNN float32, 2 oneDNN bfloat16 operands with float32 sums
// (--precision bf16). bench_gemm_openblas and bench_gemm_blis, where those libraries are installed, give the
// same shapes on the BLAS libraries.
#include "gemm_shapes.hpp"

#include "gdcbf/neural/agent.hpp"
#include "gdcbf/neural/matrix_kernel.hpp"

#include <benchmark/benchmark.h>
#include <omp.h>

#include <random>
#include <string>
#include <vector>

namespace {

using gdcbf::neural::FloatMatrix;

struct ProductKind {
  gdcbf::neural::MatrixKernel kernel;
  gdcbf::neural::Precision precision;
  const char* name;
};
constexpr ProductKind product_kinds[] = {
    {gdcbf::neural::MatrixKernel::eigen, gdcbf::neural::Precision::f32, "eigen"},
    {gdcbf::neural::MatrixKernel::onednn, gdcbf::neural::Precision::f32, "onednn"},
    {gdcbf::neural::MatrixKernel::onednn, gdcbf::neural::Precision::bf16, "onednn-bf16"},
};

// Shape indexes gemm_shapes.hpp.
void BM_gemm(benchmark::State& state) {
  const ProductKind& kind = product_kinds[std::size_t(state.range(0))];
  const auto& shape = gdcbf::bench::step_gemm_shapes[std::size_t(state.range(1))];
  const int threads = int(state.range(2));
  state.SetLabel(std::string(shape.name) + " " + kind.name);
  std::vector<FloatMatrix> a, b, c;
  for (int t = 0; t < threads; ++t) {
    a.push_back(FloatMatrix::Random(shape.a_row_major ? shape.k : shape.m, shape.a_row_major ? shape.m : shape.k));
    b.push_back(FloatMatrix::Random(shape.b_row_major ? shape.n : shape.k, shape.b_row_major ? shape.k : shape.n));
    c.push_back(FloatMatrix::Zero(shape.m, shape.n));
  }
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int t = 0; t < threads; ++t)
      gdcbf::neural::multiply_add(kind.kernel, kind.precision, shape.a_row_major, shape.b_row_major, shape.m, shape.n, shape.k, a[t].data(),
                                  a[t].rows(), b[t].data(), b[t].rows(), c[t].data(), shape.m);
    benchmark::DoNotOptimize(c[0].data());
  }
  const double flops = 2.0 * shape.m * shape.n * shape.k * threads;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// Steps of an agent on one fixed random minibatch (the step's cost does not depend on the values).
void time_train_steps(benchmark::State& state, const gdcbf::neural::AgentConfig& config, int obs, int act) {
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

void BM_train_step(benchmark::State& state) {
  const int obs = int(state.range(0)), act = int(state.range(1)), width = int(state.range(2)),
            threads = int(state.range(3));
  omp_set_num_threads(threads);
  gdcbf::neural::AgentConfig config;  // Table 5: batch 512, ensembles of 2
  config.hidden = {width, width};
  const ProductKind& kind = product_kinds[std::size_t(state.range(4))];
  config.matrix_kernel = kind.kernel;
  config.precision = kind.precision;
  state.SetLabel(kind.name);
  time_train_steps(state, config, obs, act);
}

// What the certification remedy (--qh-interval-lipschitz) adds to a step: off against on, one thread.
void BM_train_step_interval_lipschitz(benchmark::State& state) {
  const int obs = int(state.range(0)), act = int(state.range(1)), width = int(state.range(2));
  omp_set_num_threads(1);
  gdcbf::neural::AgentConfig config;
  config.hidden = {width, width};
  config.qh_interval_lipschitz = state.range(3) ? 1e-3 : 0.0;
  time_train_steps(state, config, obs, act);
}

}  // namespace

BENCHMARK(BM_gemm)
    ->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {1, 2}})
    ->ArgNames({"kernel", "shape", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_train_step)
    ->ArgsProduct({{8}, {2}, {256}, {1, 2}, {0, 1, 2}})
    ->ArgsProduct({{40}, {2}, {256}, {1, 2}, {0, 1, 2}})
    ->ArgsProduct({{72}, {2}, {256}, {1, 2}, {0, 1, 2}})
    ->ArgsProduct({{27}, {8}, {256}, {1, 2}, {0, 1, 2}})
    ->ArgsProduct({{4}, {1}, {64}, {1, 2}, {0, 1, 2}})
    ->ArgsProduct({{8}, {2}, {64}, {1, 2}, {0, 1, 2}})
    ->ArgNames({"obs", "act", "width", "threads", "kernel"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_train_step_interval_lipschitz)
    ->ArgsProduct({{4}, {1}, {64}, {0, 1}})
    ->ArgsProduct({{40}, {2}, {256}, {0, 1}})
    ->ArgNames({"obs", "act", "width", "lipschitz"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
