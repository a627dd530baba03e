#pragma once
/// \file
/// Analytic operation counts of SEAN for the paper's Table IV ("SEAN: 69M OPs per back-propagation").
///
/// One OP is one floating-point add, subtract, multiply, divide, compare or exp; a multiply-
/// accumulate (MAC) is 2 OPs; the logistic 1/(1+exp(-x)) is 4 OPs (neg, exp, add, div), relu 1.
/// Integer index arithmetic and memory traffic are not counted. Counts follow the code path of
/// sean_network.cpp / sean_agent.cpp term by term:
///   count           1 per event (the count increment)
///   LIF             7 per simulated neuron-step (E = g c, V - V_r, -(..) + E, /tau, + V, compare,
///                   reset) + 1 per spike (kappa += coefficient)
///   LI              2 M per kappa row (V_j += kappa_i W_ij)
///   head (paper)    per action and LI neuron: MAC + activation + sum; + 1 compare for the action
///   head (dense)    activation per LI neuron + 2 M MAC per action + bias; + 1 compare
///   loss            6 (reward map, bootstrap add, difference, Huber/MSE value and derivative)
///   head backward   paper: 8 per LI neuron (act' 2, du 1, dw MAC 2, db 1, dV MAC 2);
///                   dense: 6 per LI neuron + 1
///   W gradient      2 M per kappa row (g_ij += kappa_i dV_j)
///   gain gradient   2 M per active neuron (sum_j W_ij dV_j) + 16 per taped neuron-step
///   SGD update      2 per updated parameter (w -= lr g); clipping 2 per gradient entry + 3
///   target          forward of s' (LI + head) + 1 (max), only with discount > 0
/// The paper's 69M matches the dense-equivalent count of one back-propagation of a per-pixel
/// 346x260 network, forward + weight gradient + update = 3 x 2 N M (SeanDenseBackpropOps).

#include <cstdint>

#include "the_sean/trigger/sean_options.hpp"

namespace the_sean {

/// Sizes of one evaluated window (from SeanCounts / SeanTrace).
struct SeanWorkload {
  int64_t events = 0;          ///< events counted
  int64_t neuron_steps = 0;    ///< LIF neuron-steps simulated
  int64_t spikes = 0;          ///< LIF spikes
  int64_t kappa_rows = 0;      ///< nonzero rows of kappa (LI input rows)
  int64_t active_neurons = 0;  ///< input neurons with events
};

/// OPs of one forward pass (decision): count + LIF + LI + head.
double SeanForwardOps(const SeanNetworkOptions& o, const SeanWorkload& w);
/// OPs of the LI layer and head only (re-evaluation of a stored state with fixed gains).
double SeanLiHeadOps(const SeanNetworkOptions& o, const SeanWorkload& w);
/// OPs of one back-propagation of one sample: forward from the stored state (LI + head, plus the
/// LIF with learn_input_gain), loss, backward, and the SGD update of the parameters it touches.
double SeanBackpropOps(const SeanNetworkOptions& o, const SeanWorkload& w);
/// Dense-equivalent back-propagation as the paper counts it: 3 x 2 N M (N inputs, M LI neurons).
double SeanDenseBackpropOps(int64_t n_inputs, int hidden);

}  // namespace the_sean
