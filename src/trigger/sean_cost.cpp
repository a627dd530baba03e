#include "the_sean/trigger/sean_cost.hpp"

namespace the_sean {
namespace {

double ActOps(const SeanNetworkOptions& o) { return o.activation == SeanActivation::kLogistic ? 4.0 : 1.0; }

double HeadOps(const SeanNetworkOptions& o) {
  const double m = o.hidden;
  if (o.head == SeanHead::kPaper) return 2.0 * m * (2.0 + ActOps(o) + 1.0) + 1.0;
  return m * ActOps(o) + 2.0 * (2.0 * m + 1.0) + 1.0;
}

double LifOps(const SeanWorkload& w) { return 7.0 * w.neuron_steps + 1.0 * w.spikes; }

}  // namespace

double SeanLiHeadOps(const SeanNetworkOptions& o, const SeanWorkload& w) {
  return 2.0 * o.hidden * w.kappa_rows + HeadOps(o);
}

double SeanForwardOps(const SeanNetworkOptions& o, const SeanWorkload& w) {
  return 1.0 * w.events + LifOps(w) + SeanLiHeadOps(o, w);
}

double SeanBackpropOps(const SeanNetworkOptions& o, const SeanWorkload& w) {
  const double m = o.hidden;
  double ops = SeanLiHeadOps(o, w) + 6.0;  // forward from the stored kappa + loss
  ops += (o.head == SeanHead::kPaper) ? 8.0 * m : 6.0 * m + 1.0;
  ops += 2.0 * m * w.kappa_rows;                                      // W gradient
  const double head_params = (o.head == SeanHead::kPaper) ? 2.0 * m : m + 1.0;  // of the taken action
  ops += 2.0 * (m * w.kappa_rows + head_params);                      // SGD update
  if (o.learn_input_gain) {
    ops += LifOps(w);                                                 // re-encode with current gains
    ops += 2.0 * m * w.active_neurons + 16.0 * w.neuron_steps + 2.0 * w.active_neurons;  // gain grad + update
  }
  return ops;
}

double SeanDenseBackpropOps(int64_t n_inputs, int hidden) {
  return 3.0 * 2.0 * static_cast<double>(n_inputs) * static_cast<double>(hidden);
}

}  // namespace the_sean
