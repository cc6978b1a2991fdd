// Eigen's matrix-product kernel called with the block sizes Eigen picks for each product's shape, but
// with the packing blocks of the calling thread (thread_buffers.hpp) rather than blocks of its own
// per product. The block sizes, and so every sum's order, are those of Eigen's own operator*.
#pragma once

#include "thread_buffers.hpp"

#include <Eigen/Core>

#include <cstddef>

namespace gdcbf::neural::detail {

// Eigen's block sizes for an m x k times k x n product (what its operator* would choose).
struct BlockSizes {
  Eigen::Index mc = 0, nc = 0, kc = 0;

  template <class S>
  static BlockSizes of(Eigen::Index m, Eigen::Index n, Eigen::Index k) {
    BlockSizes sizes{m, n, k};
    Eigen::internal::computeProductBlockingSizes<S, S, 1, Eigen::Index>(sizes.kc, sizes.mc, sizes.nc, 1);
    return sizes;
  }
};

// Eigen's blocking interface over a product's sizes and the thread's packing blocks.
template <class S>
class SharedBlocking : public Eigen::internal::level3_blocking<S, S> {
 public:
  SharedBlocking(const BlockSizes& sizes, ThreadBuffers<S>& buffers) {
    this->m_mc = sizes.mc;
    this->m_nc = sizes.nc;
    this->m_kc = sizes.kc;
    this->m_blockA = buffers.packed_lhs.at_least(std::size_t(sizes.mc * sizes.kc));
    this->m_blockB = buffers.packed_rhs.at_least(std::size_t(sizes.kc * sizes.nc));
  }
};

// C (m x n, column-major, leading dimension ldc) += op(A) op(B), op given by the storage orders: a
// column-major matrix read as row-major is its transpose. One thread: the caller plans the threads.
template <int LhsOrder, int RhsOrder, class S>
void multiply_add(Eigen::Index m, Eigen::Index n, Eigen::Index k, const S* a, Eigen::Index lda, const S* b, Eigen::Index ldb,
                  S* c, Eigen::Index ldc, const BlockSizes& sizes) {
  SharedBlocking<S> blocking(sizes, ThreadBuffers<S>::of_this_thread());
  Eigen::internal::general_matrix_matrix_product<Eigen::Index, S, LhsOrder, false, S, RhsOrder, false, Eigen::ColMajor, 1>::run(
      m, n, k, a, lda, b, ldb, c, 1, ldc, S(1), blocking, nullptr);
}

}  // namespace gdcbf::neural::detail
