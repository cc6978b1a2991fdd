// The matrix products of one training step (neural/src/mlp.cpp), by shape, for the GEMM benchmarks:
// a column-major C (m x n) += op(A) op(B). Batch 512 split in two halves of 256 for forward passes,
// whole for the backward products; 2 x 256 networks at obs 40 + act 2 and 2 x 64 at obs 4 + act 1.
#pragma once

#include <array>

namespace gdcbf::bench {

struct GemmShape {
  const char* name;
  int m, n, k;
  bool a_row_major, b_row_major;  // op = transpose, for a matrix stored row-major
};

inline constexpr std::array<GemmShape, 10> step_gemm_shapes{{
    {"256_forward_hidden", 256, 256, 256, false, false},    // W z, a half batch
    {"256_forward_first", 256, 256, 42, false, false},      // the first layer, obs 40 + act 2
    {"256_weight_hidden", 256, 256, 512, false, true},      // delta a^T, the whole batch
    {"256_weight_first", 256, 42, 512, false, true},
    {"256_input_hidden", 256, 512, 256, true, false},       // W^T delta
    {"64_forward_hidden", 64, 256, 64, false, false},
    {"64_forward_first", 64, 256, 5, false, false},
    {"64_weight_hidden", 64, 64, 512, false, true},
    {"64_weight_first", 64, 5, 512, false, true},
    {"64_input_hidden", 64, 512, 64, true, false},
}};

}  // namespace gdcbf::bench
