// oneDNN's single-precision GEMM behind the same interface as the Eigen products of gemm_packing.hpp.
#pragma once

#include <cstdint>

namespace gdcbf::neural::detail {

// C (m x n, column-major, leading dimension ldc) += op(A) op(B), where op transposes a matrix that is
// stored row-major (a_row_major / b_row_major) and keeps one stored column-major. On the calling
// thread only: oneDNN would otherwise spread one product over the cores and split its sums by thread.
void onednn_multiply_add(bool a_row_major, bool b_row_major, std::int64_t m, std::int64_t n, std::int64_t k, const float* a,
                         std::int64_t lda, const float* b, std::int64_t ldb, float* c, std::int64_t ldc);

}  // namespace gdcbf::neural::detail
