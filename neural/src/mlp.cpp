#include "gdcbf/neural/mlp.hpp"

#include "gemm_packing.hpp"
#include "onednn_bf16_products.hpp"
#include "onednn_products.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace gdcbf::neural {

std::string_view to_string(Activation a) {
  switch (a) {
    case Activation::relu: return "relu";
    case Activation::tanh: return "tanh";
    case Activation::identity: return "identity";
  }
  return "?";
}

Activation parse_activation(std::string_view text) {
  if (text == "relu") return Activation::relu;
  if (text == "tanh") return Activation::tanh;
  if (text == "identity" || text == "linear") return Activation::identity;
  throw std::invalid_argument("unknown activation '" + std::string(text) + "' (relu, tanh, identity)");
}

int MlpShape::width(std::size_t layer) const { return layer < hidden.size() ? hidden[layer] : outputs; }
int MlpShape::fan_in(std::size_t layer) const { return layer == 0 ? inputs : hidden[layer - 1]; }

std::size_t MlpShape::num_parameters() const {
  std::size_t n = 0;
  for (std::size_t l = 0; l < num_layers(); ++l) n += std::size_t(width(l)) * (fan_in(l) + 1);
  return n;
}

std::size_t MlpShape::multiply_adds() const {
  std::size_t n = 0;
  for (std::size_t l = 0; l < num_layers(); ++l) n += std::size_t(width(l)) * fan_in(l);
  return n;
}

// Each layer's block sizes for its three products: forward W A, weight gradient delta A^T, input
// gradient W^T delta; for the largest batch, smaller batches use the same blocks.
template <class S>
struct GemmWorkspace {
  std::vector<detail::BlockSizes> forward, weight, input;

  GemmWorkspace(const MlpShape& shape, int batch) {
    for (std::size_t l = 0; l < shape.num_layers(); ++l) {
      const Eigen::Index w = shape.width(l), f = shape.fan_in(l);
      forward.push_back(detail::BlockSizes::of<S>(w, batch, f));
      weight.push_back(detail::BlockSizes::of<S>(w, f, batch));
      input.push_back(detail::BlockSizes::of<S>(f, batch, w));
    }
  }
};

std::string_view to_string(MatrixKernel kernel) {
  switch (kernel) {
    case MatrixKernel::eigen: return "eigen";
    case MatrixKernel::onednn: return "onednn";
  }
  return "?";
}

namespace {
// The value of a setting named by one of `all`'s names, or an error that lists them.
template <class E, std::size_t N>
E parse_named(std::string_view text, const std::array<E, N>& all, const char* what) {
  std::string names;
  for (E e : all) {
    if (text == to_string(e)) return e;
    names += (names.empty() ? "" : ", ") + std::string(to_string(e));
  }
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(text) + "' (" + names + ")");
}
}  // namespace

MatrixKernel parse_matrix_kernel(std::string_view text) { return parse_named(text, matrix_kernels, "matrix kernel"); }

std::string_view to_string(Precision precision) {
  switch (precision) {
    case Precision::f32: return "f32";
    case Precision::bf16: return "bf16";
  }
  return "?";
}

Precision parse_precision(std::string_view text) { return parse_named(text, precisions, "precision"); }

namespace {

void require_kernel_for(MatrixKernel kernel, Precision precision) {
  if (precision == Precision::bf16 && kernel != MatrixKernel::onednn)
    throw std::invalid_argument("bf16 products run on the onednn kernel, not on " + std::string(to_string(kernel)));
}

template <int LhsOrder, int RhsOrder>
void eigen_multiply_add(std::int64_t m, std::int64_t n, std::int64_t k, const float* a, std::int64_t lda, const float* b,
                        std::int64_t ldb, float* c, std::int64_t ldc) {
  detail::multiply_add<LhsOrder, RhsOrder>(m, n, k, a, lda, b, ldb, c, ldc, detail::BlockSizes::of<float>(m, n, k));
}

}  // namespace

void multiply_add(MatrixKernel kernel, Precision precision, bool a_row_major, bool b_row_major, std::int64_t m,
                  std::int64_t n, std::int64_t k, const float* a, std::int64_t lda, const float* b, std::int64_t ldb,
                  float* c, std::int64_t ldc) {
  require_kernel_for(kernel, precision);
  if (precision == Precision::bf16)
    return detail::onednn_bf16_multiply_add(a_row_major, b_row_major, m, n, k, a, lda, b, ldb, c, ldc);
  multiply_add(kernel, a_row_major, b_row_major, m, n, k, a, lda, b, ldb, c, ldc);
}

void multiply_add(MatrixKernel kernel, bool a_row_major, bool b_row_major, std::int64_t m, std::int64_t n, std::int64_t k,
                  const float* a, std::int64_t lda, const float* b, std::int64_t ldb, float* c, std::int64_t ldc) {
  if (kernel == MatrixKernel::onednn) return detail::onednn_multiply_add(a_row_major, b_row_major, m, n, k, a, lda, b, ldb, c, ldc);
  constexpr int col = Eigen::ColMajor, row = Eigen::RowMajor;
  if (a_row_major && b_row_major) eigen_multiply_add<row, row>(m, n, k, a, lda, b, ldb, c, ldc);
  else if (a_row_major) eigen_multiply_add<row, col>(m, n, k, a, lda, b, ldb, c, ldc);
  else if (b_row_major) eigen_multiply_add<col, row>(m, n, k, a, lda, b, ldb, c, ldc);
  else eigen_multiply_add<col, col>(m, n, k, a, lda, b, ldb, c, ldc);
}

namespace {

// C += op(A) op(B) on the network's kernel (gemm_packing.hpp gives the operands' meaning).
template <int LhsOrder, int RhsOrder, class S>
void multiply_add(MatrixKernel kernel, Precision precision, Eigen::Index m, Eigen::Index n, Eigen::Index k, const S* a,
                  Eigen::Index lda, const S* b, Eigen::Index ldb, S* c, Eigen::Index ldc, const detail::BlockSizes& sizes) {
  if constexpr (std::is_same_v<S, float>) {
    constexpr bool a_rows = LhsOrder == Eigen::RowMajor, b_rows = RhsOrder == Eigen::RowMajor;
    if (precision == Precision::bf16) {
      detail::onednn_bf16_multiply_add(a_rows, b_rows, m, n, k, a, lda, b, ldb, c, ldc);
      return;
    }
    if (kernel == MatrixKernel::onednn) {
      detail::onednn_multiply_add(a_rows, b_rows, m, n, k, a, lda, b, ldb, c, ldc);
      return;
    }
  }
  detail::multiply_add<LhsOrder, RhsOrder>(m, n, k, a, lda, b, ldb, c, ldc, sizes);
}

// z <- f(z) in place: the backward pass needs only f(z) (relu' = [f(z) > 0], tanh' = 1 - f(z)^2).
template <class S>
void activate_in_place(Activation f, S* z, Eigen::Index size) {
  Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>> v(z, size);
  switch (f) {
    case Activation::relu: v = v.max(S(0)); return;
    case Activation::tanh: v = v.tanh(); return;
    case Activation::identity: return;
  }
}

// delta *= f'(z), from a = f(z). A plain loop rather than Eigen's (a > 0).cast<S>(), which it does not
// vectorise; the factors are the same 0 and 1, so the products are too (a -0 stays a -0).
template <class S>
void multiply_derivative(Activation f, S* delta, const S* a, Eigen::Index size) {
  switch (f) {
    case Activation::relu:
      for (Eigen::Index i = 0; i < size; ++i) delta[i] *= a[i] > S(0) ? S(1) : S(0);
      return;
    case Activation::tanh:
      for (Eigen::Index i = 0; i < size; ++i) delta[i] *= S(1) - a[i] * a[i];
      return;
    case Activation::identity: return;
  }
}

}  // namespace

template <class S>
Mlp<S>::Mlp() = default;
template <class S>
Mlp<S>::~Mlp() = default;
template <class S>
Mlp<S>::Mlp(Mlp&& other) noexcept = default;
template <class S>
Mlp<S>& Mlp<S>::operator=(Mlp&& other) noexcept = default;
template <class S>
Mlp<S>::Mlp(const Mlp& other)
    : shape_(other.shape_), max_batch_(other.max_batch_), parameters_(other.parameters_), offset_(other.offset_),
      a_(other.a_), input_(other.input_), batch_(other.batch_), kernel_(other.kernel_), precision_(other.precision_),
      gemm_(other.gemm_ ? std::make_unique<GemmWorkspace<S>>(other.shape_, other.max_batch_) : nullptr) {}
template <class S>
Mlp<S>& Mlp<S>::operator=(const Mlp& other) {
  if (this != &other) *this = Mlp(other);
  return *this;
}

template <class S>
Mlp<S>::Mlp(const MlpShape& shape, int max_batch) : shape_(shape), max_batch_(max_batch) {
  if (shape.inputs < 1 || shape.outputs < 1 || max_batch < 1) throw std::invalid_argument("empty network");
  for (int w : shape.hidden)
    if (w < 1) throw std::invalid_argument("a hidden layer needs at least one unit");
  parameters_.setZero(Eigen::Index(shape.num_parameters()));
  std::size_t offset = 0;
  for (std::size_t l = 0; l < shape.num_layers(); ++l) {
    offset_.push_back(offset);
    offset += std::size_t(shape.width(l)) * (shape.fan_in(l) + 1);
    a_.emplace_back(shape.width(l), max_batch);
  }
  input_.resize(shape.inputs, max_batch);
  gemm_ = std::make_unique<GemmWorkspace<S>>(shape, max_batch);
}

template <class S>
void Mlp<S>::initialize(std::mt19937_64& rng) {
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    const double bound = 1.0 / std::sqrt(double(shape_.fan_in(l)));
    std::uniform_real_distribution<double> u(-bound, bound);
    auto w = weight(l);
    for (Eigen::Index j = 0; j < w.cols(); ++j)
      for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = S(u(rng));
    auto b = bias(l);
    for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = S(u(rng));
  }
}

template <class S>
Eigen::Map<Matrix<S>> Mlp<S>::weight(std::size_t l) {
  return {parameters_.data() + offset_[l], shape_.width(l), shape_.fan_in(l)};
}
template <class S>
Eigen::Map<Vector<S>> Mlp<S>::bias(std::size_t l) {
  return {parameters_.data() + offset_[l] + std::size_t(shape_.width(l)) * shape_.fan_in(l), shape_.width(l)};
}
template <class S>
Eigen::Map<const Matrix<S>> Mlp<S>::weight(std::size_t l) const {
  return {parameters_.data() + offset_[l], shape_.width(l), shape_.fan_in(l)};
}
template <class S>
Eigen::Map<const Vector<S>> Mlp<S>::bias(std::size_t l) const {
  return {parameters_.data() + offset_[l] + std::size_t(shape_.width(l)) * shape_.fan_in(l), shape_.width(l)};
}

template <class S>
void Mlp<S>::set_kernel(MatrixKernel kernel, Precision precision) {
  require_kernel_for(kernel, precision);
  if (precision == Precision::bf16 && !std::is_same_v<S, float>)
    throw std::invalid_argument("bf16 products are for float networks");
  kernel_ = kernel;
  precision_ = precision;
}

template <class S>
void Mlp<S>::check_input(const char* what, const Eigen::Ref<const Matrix<S>>& x) const {
  if (x.rows() != shape_.inputs || x.cols() > max_batch_ || x.cols() < 1)
    throw std::invalid_argument(fmt::format("Mlp::{}: the input is {} x {}; the network takes {} rows and 1 to {} columns", what,
                                            x.rows(), x.cols(), shape_.inputs, max_batch_));
}

template <class S>
void Mlp<S>::layer_forward(std::size_t l, const S* in, Eigen::Index in_stride, S* out, Eigen::Index n) const {
  const Eigen::Index w = shape_.width(l), f = shape_.fan_in(l);
  Eigen::Map<Matrix<S>> z(out, w, n);
  z.colwise() = bias(l);
  if (w == 1)
    z.row(0).noalias() += weight(l).row(0) * Eigen::Map<const Matrix<S>, 0, Eigen::OuterStride<>>(in, f, n, Eigen::OuterStride<>(in_stride));
  else
    multiply_add<Eigen::ColMajor, Eigen::ColMajor>(kernel_, precision_, w, n, f, weight(l).data(), w, in, in_stride, out, w, gemm_->forward[l]);
  const bool last = l + 1 == shape_.num_layers();
  activate_in_place(last ? shape_.output_activation : shape_.hidden_activation, out, w * n);
}

template <class S>
Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> Mlp<S>::forward(const Eigen::Ref<const Matrix<S>>& x) {
  check_input("forward", x);
  begin_forward(x.cols());
  return forward_columns(x, 0);
}

template <class S>
void Mlp<S>::begin_forward(Eigen::Index n) {
  if (n < 1 || n > max_batch_)
    throw std::invalid_argument(fmt::format("Mlp::begin_forward: {} columns; the network takes 1 to {}", n, max_batch_));
  batch_ = int(n);
}

template <class S>
Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> Mlp<S>::forward_columns(const Eigen::Ref<const Matrix<S>>& x,
                                                                                     Eigen::Index first) {
  const Eigen::Index count = x.cols();
  if (x.rows() != shape_.inputs || first < 0 || count < 1 || first + count > batch_)
    throw std::invalid_argument(fmt::format("Mlp::forward_columns: columns {} to {} of {} rows; the pass begun has {} columns of {}",
                                            first, first + count, x.rows(), batch_, shape_.inputs));
  input_.middleCols(first, count) = x;
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    const Matrix<S>& in = l == 0 ? input_ : a_[l - 1];
    layer_forward(l, in.col(first).data(), in.rows(), a_[l].col(first).data(), count);
  }
  return a_.back().middleCols(first, count);
}

template <class S>
Eigen::Map<const Matrix<S>> Mlp<S>::evaluate(const Eigen::Ref<const Matrix<S>>& x) const {
  check_input("evaluate", x);
  const Eigen::Index n = x.cols();
  auto& scratch = detail::ThreadBuffers<S>::of_this_thread();
  // Another evaluate's view as the input would be overwritten, or freed, by this pass's layers.
  if (scratch.activation[0].holds(x.data()) || scratch.activation[1].holds(x.data()))
    throw std::invalid_argument("Mlp::evaluate: the input is the view of an earlier evaluate on this thread; copy it first");
  const S* in = x.data();
  Eigen::Index in_stride = x.outerStride();
  S* out = nullptr;
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    out = scratch.activation[l % 2].at_least(std::size_t(shape_.width(l) * n));
    layer_forward(l, in, in_stride, out, n);
    in = out;
    in_stride = shape_.width(l);
  }
  return {out, shape_.outputs, n};
}

template <class S>
void Mlp<S>::backward(const Eigen::Ref<const Matrix<S>>& d_out, Vector<S>& gradient, Matrix<S>* d_input) {
  const Eigen::Index n = batch_;
  if (n < 1) throw std::invalid_argument("Mlp::backward: no forward pass to differentiate");
  if (d_out.rows() != shape_.outputs || d_out.cols() != n)
    throw std::invalid_argument(fmt::format("Mlp::backward: d_out is {} x {}; the last forward pass gives {} x {}",
                                            d_out.rows(), d_out.cols(), shape_.outputs, n));
  if (gradient.size() != Eigen::Index(parameters_.size()))
    throw std::invalid_argument(fmt::format("Mlp::backward: the gradient has {} values, the network {} parameters",
                                            gradient.size(), parameters_.size()));
  if (d_input && (d_input->rows() != shape_.inputs || d_input->cols() < n))
    throw std::invalid_argument(fmt::format("Mlp::backward: d_input is {} x {}; it needs {} rows and at least {} columns",
                                            d_input->rows(), d_input->cols(), shape_.inputs, n));
  const std::size_t layers = shape_.num_layers();
  auto& scratch = detail::ThreadBuffers<S>::of_this_thread();
  const auto delta_of = [&](std::size_t l) {  // dL/dz of layer l, width x n, in the thread's scratch
    const Eigen::Index w = shape_.width(l);
    return Eigen::Map<Matrix<S>>(scratch.delta[l % 2].at_least(std::size_t(w * n)), w, n);
  };
  delta_of(layers - 1) = d_out;
  for (std::size_t l = layers; l-- > 0;) {
    const Eigen::Index w = shape_.width(l), f = shape_.fan_in(l);
    Eigen::Map<Matrix<S>> delta = delta_of(l);
    const bool last = l + 1 == layers;
    // A one-unit layer above applied f'(z) as it wrote this delta (below).
    if (last || shape_.width(l + 1) != 1)
      multiply_derivative(last ? shape_.output_activation : shape_.hidden_activation, delta.data(), a_[l].data(), w * n);
    Eigen::Map<Vector<S>> grad_b(gradient.data() + offset_[l] + std::size_t(w) * f, w);
    const Matrix<S>& in = l == 0 ? input_ : a_[l - 1];
    // dW += delta in^T: `in` (f x n, column-major) read row-major is in^T.
    if (w == 1) {
      Eigen::Map<Eigen::Matrix<S, 1, Eigen::Dynamic>> grad_w(gradient.data() + offset_[l], f);
      grad_w.noalias() += delta.row(0) * in.leftCols(n).transpose();
    } else
      multiply_add<Eigen::ColMajor, Eigen::RowMajor>(kernel_, precision_, w, f, n, delta.data(), w, in.data(), in.rows(),
                                                             gradient.data() + offset_[l], w, gemm_->weight[l]);
    grad_b.noalias() += delta.rowwise().sum();
    // The layer below's delta, or the caller's d_input (f x n at the start of a matrix of f rows).
    if (l == 0 && !d_input) continue;
    Eigen::Map<Matrix<S>> below = l > 0 ? delta_of(l - 1) : Eigen::Map<Matrix<S>>(d_input->data(), f, n);
    // A one-unit layer's W^T delta is an outer product. Column by column, with W's row as a contiguous
    // vector (Eigen runs its strided row as scalars), and the layer below's f'(z) applied to each column
    // while it is in cache: the same products and factors as the whole-matrix passes.
    if (w == 1) {
      const Eigen::Map<const Vector<S>> w_row(weight(l).data(), f);
      for (Eigen::Index j = 0; j < n; ++j) {
        below.col(j).noalias() = w_row * delta(0, j);
        if (l > 0) multiply_derivative(shape_.hidden_activation, below.col(j).data(), a_[l - 1].col(j).data(), f);
      }
      continue;
    }
    // d(in) = W^T delta: W (w x f, column-major) read row-major is W^T.
    below.setZero();
    multiply_add<Eigen::RowMajor, Eigen::ColMajor>(kernel_, precision_, f, n, w, weight(l).data(), w, delta.data(), w, below.data(), f,
                                                           gemm_->input[l]);
  }
}

template <class S>
Matrix<S> Mlp<S>::tangent(const Vector<S>& direction) const {
  const Eigen::Index n = batch_;
  if (n < 1) throw std::invalid_argument("Mlp::tangent: no forward pass to differentiate");
  if (direction.size() != parameters_.size())
    throw std::invalid_argument(fmt::format("Mlp::tangent: the direction has {} values, the network {} parameters",
                                            direction.size(), parameters_.size()));
  Matrix<S> below;  // the tangent of the layer below's activations; the input has none
  for (std::size_t l = 0; l < shape_.num_layers(); ++l) {
    const Eigen::Index w = shape_.width(l), f = shape_.fan_in(l);
    const Eigen::Map<const Matrix<S>> dw(direction.data() + offset_[l], w, f);
    const Eigen::Map<const Vector<S>> db(direction.data() + offset_[l] + std::size_t(w) * f, w);
    const Matrix<S>& in = l == 0 ? input_ : a_[l - 1];
    Matrix<S> dz = dw * in.leftCols(n);
    dz.colwise() += db;
    if (l > 0) dz.noalias() += weight(l) * below;
    const bool last = l + 1 == shape_.num_layers();
    multiply_derivative(last ? shape_.output_activation : shape_.hidden_activation, dz.data(), a_[l].data(), w * n);
    below = std::move(dz);
  }
  return below;
}

template class Mlp<float>;
template class Mlp<double>;

}  // namespace gdcbf::neural
