// Sound bounds of a float32 MLP's output over boxes of inputs: the network half of `gdcbf certify`.
// Interval bound propagation, computed in double, with every layer's pre-activations widened by a bound
// on what float32 evaluation can round: for z = W x + b with n inputs, any summation order and with or
// without fused multiply-adds, |fl(z) - z| <= gamma_{n+1} (|W| |x| + |b|), gamma_k = k u / (1 - k u),
// u = 2^-24 (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., Sec. 3.1), where x is the
// float32 activation of the previous layer, which the widened interval of that layer contains. A
// (generous) bound on the double arithmetic of the propagation itself is added too. So the value the
// float32 network computes at any point of a box, not only the real-arithmetic value, lies inside the
// bounds. ReLU and identity activations only: they are exact in floating point.
#pragma once

#include "gdcbf/neural/dataset.hpp"
#include "gdcbf/neural/mlp.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace gdcbf::neural {

// Interval bound propagation alone, or intersected with linear relaxation bounds (CROWN: every ReLU
// replaced by linear lower and upper envelopes over its pre-activation bounds, the network's output
// bounded as a linear function of the input by back-substitution; Zhang et al., NeurIPS 2018), which
// are much tighter over wide boxes at a few matrix products more. The linear bounds are of the
// real-arithmetic network; the float32 rounding of the actual evaluation is bounded alongside (the
// same per-layer bound, propagated with |W|) and added, with a margin for the double arithmetic.
enum class BoundMethod { interval, linear };

// Boxes of network inputs, one per column: lo <= hi elementwise.
struct InputBoxes {
  Eigen::MatrixXd lo, hi;
};

// Bounds of the network's single output over each box (out_lo, out_hi: one entry per box). Throws
// std::invalid_argument for a network with more than one output or a tanh layer, boxes of the wrong
// height, lo > hi or non-finite bounds (a NaN must never pass as a bound).
void output_bounds(const Mlp<float>& net, const InputBoxes& boxes, Eigen::VectorXd& out_lo, Eigen::VectorXd& out_hi,
                   BoundMethod method = BoundMethod::interval);

// Bounds of Q(s, a) - Q(s, b) over boxes of s for two fixed actions, as float32 computes both values:
// tighter than subtracting two output bounds, since the linear bounds of the two copies share s (the
// intervals and the rounding envelopes are those of each copy). Only for a network without an output
// activation.
void difference_bounds(const Mlp<float>& net, const InputBoxes& observations, const Eigen::VectorXd& action_a,
                       const Eigen::VectorXd& action_b, Eigen::VectorXd& out_lo, Eigen::VectorXd& out_hi,
                       BoundMethod method = BoundMethod::linear);
// The same for two networks of equal depth and input size, Q_a(s, a) - Q_b(s, b): two members of an
// ensemble, whose maxima the cautious Q_h compares.
void difference_bounds(const Mlp<float>& net_a, const Eigen::VectorXd& action_a, const Mlp<float>& net_b,
                       const Eigen::VectorXd& action_b, const InputBoxes& observations, Eigen::VectorXd& out_lo,
                       Eigen::VectorXd& out_hi, BoundMethod method = BoundMethod::linear);

// The bounds a certifier asks for, many times over: each member of an ensemble at each of a fixed set of
// candidate actions (interval bounds), and the difference of any two (member p at candidate j minus
// member q at candidate l), over batch after batch of observation boxes. The members' layers are
// converted to double once, and a batch's interval pass of a member at a candidate is computed once and
// shared by every bound it enters. output() gives output_bounds' interval numbers bit for bit.
// difference() computes the twin network's linear bounds the fast way: the twin's hidden layers are
// block diagonal, so its hidden relaxations over a box are each copy's own, computed once per member
// and candidate and shared by every pair; only the output row is back-substituted per pair, through
// both copies, joined where they meet the shared observation. Sound in the same way as
// difference_bounds; it differs from it in the last bits (its sums run over each copy, not over the
// block diagonal's zeros, and each copy's margins are its own), and certify's test compares the two
// paths' certificates. difference_twin() is difference_bounds bit for bit, the reference.
// Not for sharing between threads (set_boxes replaces the batch): one object per thread.
class EnsembleCandidateBounds {
 public:
  // actions: one candidate per column. Throws std::invalid_argument for networks difference_bounds
  // rejects (tanh, several outputs, a ReLU on the output), members of different depths or inputs, or
  // actions that do not fill the inputs beside an observation.
  EnsembleCandidateBounds(const std::vector<const Mlp<float>*>& members, const Eigen::MatrixXd& actions);
  ~EnsembleCandidateBounds();
  EnsembleCandidateBounds(EnsembleCandidateBounds&&) noexcept;

  // The batch of (normalised) observation boxes the calls below bound over.
  void set_boxes(const InputBoxes& observations);
  void output(std::size_t member, std::size_t candidate, Eigen::VectorXd& lo, Eigen::VectorXd& hi) const;
  void difference(std::size_t member_p, std::size_t candidate_j, std::size_t member_q, std::size_t candidate_l, Eigen::VectorXd& lo,
                  Eigen::VectorXd& hi, BoundMethod method = BoundMethod::linear);
  void difference_twin(std::size_t member_p, std::size_t candidate_j, std::size_t member_q, std::size_t candidate_l,
                       Eigen::VectorXd& lo, Eigen::VectorXd& hi, BoundMethod method = BoundMethod::linear);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The boxes of (observation, action) for one fixed action: the network input of a critic.
InputBoxes with_action(const InputBoxes& observations, const Eigen::VectorXd& action);

// The box of what the trainer's float32 normalisation, fl(fl(fl(s) - mean) / std), makes of every
// double observation s in [lo, hi]: rows are observation features, columns boxes. Without a normaliser
// (disabled), only the rounding of s to float.
InputBoxes normalized_observation_boxes(const Normalizer& normalizer, const InputBoxes& raw);

}  // namespace gdcbf::neural
