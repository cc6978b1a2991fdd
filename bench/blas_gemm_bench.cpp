// SGEMM of a BLAS library (OpenBLAS or BLIS, chosen at build time: bench/CMakeLists.txt) on the
// step's product shapes (gemm_shapes.hpp), one product per thread, single-threaded inside: the
// comparison with bench_neural's BM_gemm rows for Eigen and oneDNN (docs/performance.md). OpenBLAS
// picks its kernel at run time from OPENBLAS_CORETYPE if set, so the run names the kernel it used.
#include "gemm_shapes.hpp"

#include <benchmark/benchmark.h>
#include <cblas.h>
#include <omp.h>

#include <string>
#include <vector>

#if GDCBF_BENCH_OPENBLAS
extern "C" void openblas_set_num_threads(int);
extern "C" char* openblas_get_corename();
#else
extern "C" void bli_thread_set_num_threads(long);
#endif

namespace {

void BM_blas_gemm(benchmark::State& state) {
  const auto& shape = gdcbf::bench::step_gemm_shapes[std::size_t(state.range(0))];
  const int threads = int(state.range(1));
#if GDCBF_BENCH_OPENBLAS
  openblas_set_num_threads(1);
  state.SetLabel(std::string(shape.name) + " OpenBLAS " + openblas_get_corename());
#else
  bli_thread_set_num_threads(1);
  state.SetLabel(std::string(shape.name) + " BLIS");
#endif
  std::vector<std::vector<float>> a, b, c;
  for (int t = 0; t < threads; ++t) {
    a.emplace_back(std::size_t(shape.m) * shape.k, 0.5f);
    b.emplace_back(std::size_t(shape.k) * shape.n, 0.25f);
    c.emplace_back(std::size_t(shape.m) * shape.n, 0.0f);
  }
  const int lda = shape.a_row_major ? shape.k : shape.m, ldb = shape.b_row_major ? shape.n : shape.k;
  for (auto _ : state) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int t = 0; t < threads; ++t)
      cblas_sgemm(CblasColMajor, shape.a_row_major ? CblasTrans : CblasNoTrans, shape.b_row_major ? CblasTrans : CblasNoTrans,
                  shape.m, shape.n, shape.k, 1.0f, a[t].data(), lda, b[t].data(), ldb, 1.0f, c[t].data(), shape.m);
    benchmark::DoNotOptimize(c[0].data());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * shape.m * shape.n * shape.k * threads * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(BM_blas_gemm)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7, 8, 9}, {1, 2}})
    ->ArgNames({"shape", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
