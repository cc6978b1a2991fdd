// Scratch memory of one thread, shared by every network the thread runs: the packing blocks of Eigen's
// matrix products, the deltas of a backward pass and the activations of a forward pass that keeps none.
// A training step touches a dozen networks; scratch kept per network (as it was: tens of megabytes) was
// cold whenever a network's turn came, so each packing and each delta first waited for memory. Per
// thread, it stays in that core's cache.
#pragma once

#include <Eigen/Core>

#include <cstddef>

namespace gdcbf::neural::detail {

// An aligned array grown to the largest size asked of it, then reused: after a first training step,
// nothing allocates. Growing drops the contents: a caller asks for the size before writing.
template <class S>
class GrowableBuffer {
 public:
  GrowableBuffer() = default;
  GrowableBuffer(const GrowableBuffer&) = delete;
  GrowableBuffer& operator=(const GrowableBuffer&) = delete;
  ~GrowableBuffer() { Eigen::internal::aligned_free(data_); }

  S* at_least(std::size_t size) {
    if (size > capacity_) {
      Eigen::internal::aligned_free(data_);
      data_ = static_cast<S*>(Eigen::internal::aligned_malloc(size * sizeof(S)));
      capacity_ = size;
    }
    return data_;
  }
  bool holds(const S* p) const { return data_ && p >= data_ && p < data_ + capacity_; }

 private:
  S* data_ = nullptr;
  std::size_t capacity_ = 0;
};

template <class S>
struct ThreadBuffers {
  GrowableBuffer<S> packed_lhs, packed_rhs;
  // A backward pass holds two deltas at once, its layer's and the one below: layer l uses delta[l % 2].
  GrowableBuffer<S> delta[2];
  // A forward pass that keeps nothing for a backward one holds two layers' activations at once.
  GrowableBuffer<S> activation[2];

  static ThreadBuffers& of_this_thread() {
    thread_local ThreadBuffers buffers;
    return buffers;
  }
};

}  // namespace gdcbf::neural::detail
