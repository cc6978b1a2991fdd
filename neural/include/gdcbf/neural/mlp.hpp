// Multilayer perceptrons with explicit forward and backward passes (Algorithm 1's critics and actor).
// A batch is a matrix with one sample per column (features x batch). All parameters live in one flat
// vector, so that Adam, soft target updates and checkpoints treat a network as one array; weights and
// biases are views into it. Every buffer a pass needs is sized once for the largest batch, so a
// training step allocates nothing. Templated on the scalar: float to train, double for gradient checks.
#pragma once

#include "gdcbf/neural/matrix_kernel.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::neural {

template <class S>
using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

enum class Activation { relu, tanh, identity };
std::string_view to_string(Activation a);
Activation parse_activation(std::string_view text);  // throws std::invalid_argument

struct MlpShape {
  int inputs = 1;
  std::vector<int> hidden{256, 256};
  int outputs = 1;
  Activation hidden_activation = Activation::relu;
  Activation output_activation = Activation::identity;

  std::size_t num_layers() const { return hidden.size() + 1; }
  int width(std::size_t layer) const;   // outputs of layer (0-based)
  int fan_in(std::size_t layer) const;  // inputs of layer
  std::size_t num_parameters() const;
  // Multiply-adds of one forward pass per sample (for FLOP counts).
  std::size_t multiply_adds() const;
};

// Eigen's matrix-product kernel with packing buffers kept from one product to the next (Eigen's own
// operator* allocates them on every call); defined in mlp.cpp.
template <class S>
struct GemmWorkspace;

template <class S>
class Mlp {
 public:
  Mlp();
  Mlp(const MlpShape& shape, int max_batch);
  Mlp(const Mlp& other);
  Mlp(Mlp&& other) noexcept;
  Mlp& operator=(const Mlp& other);
  Mlp& operator=(Mlp&& other) noexcept;
  ~Mlp();

  // PyTorch's default for nn.Linear: weights and biases uniform in +-1/sqrt(fan_in).
  void initialize(std::mt19937_64& rng);

  // Forward pass on the first n = x.cols() columns; returns outputs x n (a view of internal storage,
  // valid until the next forward). Caches what backward needs.
  Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> forward(const Eigen::Ref<const Matrix<S>>& x);

  // The same forward pass in column ranges, which threads may fill at once, each its own range:
  // begin_forward(n), then forward_columns(x.middleCols(first, count), first) for ranges that cover the
  // n columns; backward then differentiates all n. A column's outputs are forward's own bits when each
  // range starts at a multiple of column_alignment (Eigen's products take columns 4 and 8 at a time)
  // and holds at least two columns (oneDNN runs a single column as a matrix-vector product).
  static constexpr Eigen::Index column_alignment = 8;
  void begin_forward(Eigen::Index n);
  Eigen::Block<Matrix<S>, Eigen::Dynamic, Eigen::Dynamic, true> forward_columns(const Eigen::Ref<const Matrix<S>>& x,
                                                                                Eigen::Index first);

  // The same outputs as forward (the same sums in the same order), for a pass that no backward follows:
  // nothing is kept in the network, and the activations live in the calling thread's scratch, where
  // they stay in cache. The view is valid until the thread's next evaluate, of any network, and is
  // refused as an evaluate's input (copy it first).
  Eigen::Map<const Matrix<S>> evaluate(const Eigen::Ref<const Matrix<S>>& x) const;

  // Backward pass of the last forward: d_out = dL/d(outputs), outputs x n. Adds dL/dtheta to
  // `gradient` (size num_parameters) and, if d_input is given, writes dL/d(inputs) into it.
  void backward(const Eigen::Ref<const Matrix<S>>& d_out, Vector<S>& gradient, Matrix<S>* d_input = nullptr);

  // Forward-mode derivative of the last forward's outputs along a parameter direction (num_parameters
  // values): d(outputs)/d(theta) . direction, outputs x n. With backward (which gives J^T u) it makes
  // the Gauss-Newton products J^T M J v that a natural-gradient step needs (trpo_lagrangian.hpp).
  Matrix<S> tangent(const Vector<S>& direction) const;

  // The kernel and precision of the matrix products (matrix_kernel.hpp); Eigen's in float32 until set.
  // A copy keeps them. bf16 needs the onednn kernel and a float network (std::invalid_argument).
  void set_kernel(MatrixKernel kernel, Precision precision = Precision::f32);
  MatrixKernel kernel() const { return kernel_; }
  Precision precision() const { return precision_; }

  const MlpShape& shape() const { return shape_; }
  int max_batch() const { return max_batch_; }
  Vector<S>& parameters() { return parameters_; }
  const Vector<S>& parameters() const { return parameters_; }

  Eigen::Map<Matrix<S>> weight(std::size_t layer);
  Eigen::Map<Vector<S>> bias(std::size_t layer);
  Eigen::Map<const Matrix<S>> weight(std::size_t layer) const;
  Eigen::Map<const Vector<S>> bias(std::size_t layer) const;

 private:
  void check_input(const char* what, const Eigen::Ref<const Matrix<S>>& x) const;
  // Layer l on n columns: out (width x n, contiguous) = f(W in + b), in of fan_in rows at in_stride.
  void layer_forward(std::size_t l, const S* in, Eigen::Index in_stride, S* out, Eigen::Index n) const;

  MlpShape shape_;
  int max_batch_ = 0;
  Vector<S> parameters_;
  std::vector<std::size_t> offset_;  // per layer: start of its weights; biases follow
  std::vector<Matrix<S>> a_;         // per layer: its activation f(z), width x max_batch
  Matrix<S> input_;                  // the last forward's input (copied: the caller's may change)
  int batch_ = 0;
  MatrixKernel kernel_ = MatrixKernel::eigen;
  Precision precision_ = Precision::f32;
  std::unique_ptr<GemmWorkspace<S>> gemm_;
};

extern template class Mlp<float>;
extern template class Mlp<double>;

}  // namespace gdcbf::neural
