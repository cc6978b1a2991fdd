#include "onednn_products.hpp"

#include "onednn_threads.hpp"

#include <dnnl.h>
#include <fmt/format.h>

#include <stdexcept>

namespace gdcbf::neural::detail {

void onednn_multiply_add(bool a_row_major, bool b_row_major, std::int64_t m, std::int64_t n, std::int64_t k, const float* a,
                         std::int64_t lda, const float* b, std::int64_t ldb, float* c, std::int64_t ldc) {
  // dnnl_sgemm is row-major. The column-major C is the row-major C^T = op(B)^T op(A)^T, and a matrix
  // stored column-major is, read row-major, its own transpose: so B comes first, untransposed when it
  // is stored column-major.
  SingleThreadedScope one_thread;
  const dnnl_status_t status = dnnl_sgemm(b_row_major ? 'T' : 'N', a_row_major ? 'T' : 'N', n, m, k, 1.0f, b, ldb, a, lda,
                                          1.0f, c, ldc);
  if (status != dnnl_success)
    throw std::runtime_error(fmt::format("oneDNN's sgemm failed (status {}) on a {} x {} x {} product", int(status), m, n, k));
}

}  // namespace gdcbf::neural::detail
