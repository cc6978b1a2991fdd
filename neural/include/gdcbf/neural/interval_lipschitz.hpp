// The interval-arithmetic Lipschitz bound of a network's scalar output in some of its inputs, and its
// gradient in the parameters: the training-side remedy for certification (docs/cli.md,
// `--qh-interval-lipschitz`). `gdcbf certify` bounds a critic over a cell by propagating boxes through
// the layers, and a box of half-width r in the observation grows to at most r times this bound at the
// output, so making the bound small is what lets coarse cells decide the policy's choice.
#pragma once

#include "gdcbf/neural/mlp.hpp"

namespace gdcbf::neural {

// u = |W_L| ... |W_2| |W_1[:, first, first + count)| (one row, single output) and P = sum_i u_i. For
// hidden activations that are 1-Lipschitz and monotone (ReLU, tanh), |f(x) - f(y)| <= P max_i |x_i -
// y_i| for x, y that differ only in those inputs, and it is what interval propagation of a box of
// those inputs widens by (the bias and the other inputs do not enter).
template <class S>
double interval_lipschitz_bound(const Mlp<S>& net, int first, int count);

// Adds scale * dP/dtheta to `gradient` (num_parameters values, the network's layout) and returns P.
// dP/dW_l = sign(W_l) (g_l f_{l-1}^T) with f_0 = 1 over the inputs, f_l = |W_l| f_{l-1} and g_L = 1,
// g_{l-1} = |W_l|^T g_l: a few matrix-vector products, nothing per sample. sign(0) is 0 (the
// subgradient that leaves a zero weight where it is). Biases get nothing.
template <class S>
double add_interval_lipschitz_gradient(const Mlp<S>& net, int first, int count, S scale, Vector<S>& gradient);

}  // namespace gdcbf::neural
