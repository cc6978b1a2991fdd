#include "onednn_bf16_products.hpp"

#include "onednn_threads.hpp"

#include <dnnl.hpp>
#include <fmt/format.h>

#include <map>
#include <stdexcept>
#include <tuple>

namespace gdcbf::neural::detail {

namespace {

using dnnl::memory;
using Dims = memory::dims;

// One product's shape and layout: what decides the primitives and the bfloat16
// buffers.
struct ProductShape {
  bool a_row_major, b_row_major;
  std::int64_t m, n, k, lda, ldb, ldc;
  auto tie() const {
    return std::tie(a_row_major, b_row_major, m, n, k, lda, ldb, ldc);
  }
  bool operator<(const ProductShape &o) const { return tie() < o.tie(); }
};

// oneDNN's matmul is row-major: the column-major C is C^T = op(B)^T op(A)^T (n
// x m), so op(B)^T is the source (n x k) and op(A)^T the weights (k x m). Each
// float32 operand is read in place through its strides, and reordered (rounded)
// into a dense bfloat16 copy of the same orientation, the layout the matmul
// reads fastest.
struct ProductPlan {
  memory src_f32, src_bf16, weights_f32, weights_bf16, dst;
  dnnl::reorder round_src, round_weights;
  dnnl::matmul product;

  ProductPlan(const dnnl::engine &engine, const ProductShape &s) {
    const auto f32 = memory::data_type::f32, bf16 = memory::data_type::bf16;
    // op(B)^T (j, kk): B(kk, j) at b[kk + j ldb] when column-major, b[kk ldb +
    // j] when row-major.
    const Dims src_strides = s.b_row_major ? Dims{1, s.ldb} : Dims{s.ldb, 1};
    const Dims src_dense = s.b_row_major ? Dims{1, s.n} : Dims{s.k, 1};
    // op(A)^T (kk, i): A(i, kk) at a[i + kk lda] when column-major, a[i lda +
    // kk] when row-major.
    const Dims weight_strides = s.a_row_major ? Dims{1, s.lda} : Dims{s.lda, 1};
    const Dims weight_dense = s.a_row_major ? Dims{1, s.k} : Dims{s.m, 1};
    const memory::desc src_user({s.n, s.k}, f32, src_strides),
        src_round({s.n, s.k}, bf16, src_dense);
    const memory::desc weights_user({s.k, s.m}, f32, weight_strides),
        weights_round({s.k, s.m}, bf16, weight_dense);
    const memory::desc dst_desc({s.n, s.m}, f32, Dims{s.ldc, 1});

    src_f32 = memory(src_user, engine, DNNL_MEMORY_NONE);
    weights_f32 = memory(weights_user, engine, DNNL_MEMORY_NONE);
    dst = memory(dst_desc, engine, DNNL_MEMORY_NONE);
    src_bf16 = memory(src_round, engine);
    weights_bf16 = memory(weights_round, engine);
    round_src = dnnl::reorder(src_f32, src_bf16);
    round_weights = dnnl::reorder(weights_f32, weights_bf16);

    dnnl::post_ops accumulate;
    accumulate.append_sum(1.0f);
    dnnl::primitive_attr attributes;
    attributes.set_post_ops(accumulate);
    product = dnnl::matmul(dnnl::matmul::primitive_desc(
        dnnl::matmul::desc(src_round, weights_round, dst_desc), attributes,
        engine));
  }
};

// The thread's engine, stream and plans: primitives are planned once per shape
// on each thread.
struct ThreadProducts {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::map<ProductShape, ProductPlan> plans;

  ProductPlan &plan(const ProductShape &s) {
    auto it = plans.find(s);
    if (it == plans.end())
      it = plans.emplace(s, ProductPlan(engine, s)).first;
    return it->second;
  }
};

} // namespace

void onednn_bf16_multiply_add(bool a_row_major, bool b_row_major,
                              std::int64_t m, std::int64_t n, std::int64_t k,
                              const float *a, std::int64_t lda, const float *b,
                              std::int64_t ldb, float *c, std::int64_t ldc) {
  if (m == 0 || n == 0)
    return;
  if (k == 0)
    return;                       // C += 0
  SingleThreadedScope one_thread; // planning and running: oneDNN's blocking
                                  // follows the thread count
  thread_local ThreadProducts products;
  try {
    ProductPlan &p =
        products.plan({a_row_major, b_row_major, m, n, k, lda, ldb, ldc});
    p.src_f32.set_data_handle(const_cast<float *>(b));
    p.weights_f32.set_data_handle(const_cast<float *>(a));
    p.dst.set_data_handle(c);
    p.round_src.execute(products.stream, p.src_f32, p.src_bf16);
    p.round_weights.execute(products.stream, p.weights_f32, p.weights_bf16);
    p.product.execute(products.stream, {{DNNL_ARG_SRC, p.src_bf16},
                                        {DNNL_ARG_WEIGHTS, p.weights_bf16},
                                        {DNNL_ARG_DST, p.dst}});
    products.stream.wait();
  } catch (const dnnl::error &e) {
    throw std::runtime_error(
        fmt::format("oneDNN's bfloat16 matmul failed on a {} x {} x {} "
                    "product: {} (this processor may lack it)",
                    m, n, k, e.what()));
  }
}

} // namespace gdcbf::neural::detail
