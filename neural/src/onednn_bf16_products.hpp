// bfloat16 products with float32 sums on oneDNN's matmul primitive (the mixed-precision mode).
#pragma once

#include <cstdint>

namespace gdcbf::neural::detail {

// C (m x n, column-major, leading dimension ldc, float32) += op(A) op(B), with A and B rounded to
// bfloat16 (nearest, ties to even) and the sums kept in float32, as onednn_multiply_add's operands
// mean. On the calling thread only; each thread keeps one planned primitive per shape and layout.
void onednn_bf16_multiply_add(bool a_row_major, bool b_row_major, std::int64_t m, std::int64_t n, std::int64_t k,
                              const float* a, std::int64_t lda, const float* b, std::int64_t ldb, float* c,
                              std::int64_t ldc);

}  // namespace gdcbf::neural::detail
