// Which kernel runs a float network's matrix products. Eigen's is the reference the earlier runs used;
// oneDNN's (Debian's libdnnl, dispatched at run time on the processor's instruction set) is faster
// on every shape of a training step (docs/performance.md). Each product runs on the calling thread
// alone, so the bits do not depend on how many threads train. Double networks always use Eigen.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace gdcbf::neural {

enum class MatrixKernel { eigen, onednn };

inline constexpr std::array<MatrixKernel, 2> matrix_kernels{MatrixKernel::eigen, MatrixKernel::onednn};

std::string_view to_string(MatrixKernel kernel);
MatrixKernel parse_matrix_kernel(std::string_view text);  // throws std::invalid_argument naming the choices

// The operands' precision. bf16 rounds both operands of each product to bfloat16 (8 significant
// bits) and keeps the sums in float32, on oneDNN's kernel only; the networks' parameters, the
// activations and everything outside the products stay float32.
enum class Precision { f32, bf16 };

inline constexpr std::array<Precision, 2> precisions{Precision::f32, Precision::bf16};

std::string_view to_string(Precision precision);
Precision parse_precision(std::string_view text);  // throws std::invalid_argument naming the choices

// C (m x n, column-major, leading dimension ldc) += op(A) op(B) on the kernel, on the calling thread:
// op transposes an operand stored row-major and keeps one stored column-major, as the networks'
// three products need (forward W a, weight gradient delta a^T, input gradient W^T delta).
void multiply_add(MatrixKernel kernel, bool a_row_major, bool b_row_major, std::int64_t m, std::int64_t n, std::int64_t k,
                  const float* a, std::int64_t lda, const float* b, std::int64_t ldb, float* c, std::int64_t ldc);

// The same at a precision; bf16 needs MatrixKernel::onednn (std::invalid_argument otherwise).
void multiply_add(MatrixKernel kernel, Precision precision, bool a_row_major, bool b_row_major, std::int64_t m,
                  std::int64_t n, std::int64_t k, const float* a, std::int64_t lda, const float* b, std::int64_t ldb,
                  float* c, std::int64_t ldc);

}  // namespace gdcbf::neural
