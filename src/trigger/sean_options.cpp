#include "the_sean/trigger/sean_options.hpp"

namespace the_sean {

const EnumNames<SeanHead>& SeanHeadNames() {
  static const EnumNames<SeanHead> n = {{SeanHead::kPaper, "paper"}, {SeanHead::kDense, "dense"}};
  return n;
}
const EnumNames<SeanActivation>& SeanActivationNames() {
  static const EnumNames<SeanActivation> n = {{SeanActivation::kLogistic, "logistic"}, {SeanActivation::kRelu, "relu"}};
  return n;
}
const EnumNames<SeanLoss>& SeanLossNames() {
  static const EnumNames<SeanLoss> n = {{SeanLoss::kHuber, "huber"}, {SeanLoss::kMse, "mse"}};
  return n;
}
const EnumNames<SeanEpsilonDecay>& SeanEpsilonDecayNames() {
  static const EnumNames<SeanEpsilonDecay> n = {{SeanEpsilonDecay::kLinear, "linear"},
                                                {SeanEpsilonDecay::kMultiplicative, "multiplicative"}};
  return n;
}
const EnumNames<SeanEpsilonClock>& SeanEpsilonClockNames() {
  static const EnumNames<SeanEpsilonClock> n = {{SeanEpsilonClock::kDecision, "decision"},
                                                {SeanEpsilonClock::kTrainingStep, "training_step"},
                                                {SeanEpsilonClock::kNetworkStep, "network_step"}};
  return n;
}
const EnumNames<SeanIdleDecay>& SeanIdleDecayNames() {
  static const EnumNames<SeanIdleDecay> n = {{SeanIdleDecay::kOnce, "once"}, {SeanIdleDecay::kPerTick, "per_tick"}};
  return n;
}

void SeanNetworkOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, cell_px, 0, 4096);  // 0: by resolution (see the field)
  TSB_CHECK_GT(path, input_gain, 0.0);
  TSB_CHECK_GE(path, tau, 1.0);
  TSB_CHECK_GE(path, tau_li, 1.0);
  TSB_CHECK_OPTION(v_threshold > v_reset, path, v_threshold, "> v_reset");
  TSB_CHECK_RANGE(path, hidden, 1, 65536);
  TSB_CHECK_GE(path, step_us, 1);
  TSB_CHECK_GT(path, surrogate_alpha, 0.0);
  TSB_CHECK_GE(path, idle_input_ticks, 0);
}

void SeanLearnOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, replay_capacity, 0, 100000);
  TSB_CHECK_RANGE(path, batch_size, 1, 4096);
  TSB_CHECK_GE(path, learn_start, 1);
  TSB_CHECK_GE(path, train_every_ticks, 1);
  TSB_CHECK_GT(path, learning_rate, 0.0);
  TSB_CHECK_GE(path, grad_clip_norm, 0.0);
  TSB_CHECK_GT(path, huber_delta, 0.0);
  TSB_CHECK_RANGE(path, discount, 0.0, 0.999);
  TSB_CHECK_GE(path, target_sync_steps, 1);
  TSB_CHECK_RANGE(path, epsilon_start, 0.0, 1.0);
  TSB_CHECK_RANGE(path, epsilon_decay, 0.0, 1.0);
  TSB_CHECK_RANGE(path, epsilon_min, 0.0, 1.0);
  TSB_CHECK_GT(path, reward_scale, 0.0);
}

void SeanRewardOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, norm_rate, 1e-6, 1.0);
  TSB_CHECK_RANGE(path, ne_norm_rate, 0.0, 1.0);
  TSB_CHECK_GE(path, alpha, 0.0);
  TSB_CHECK_GE(path, lambda_e, 0.0);
  TSB_CHECK_RANGE(path, gamma_map, 0.0, 1.0);
  TSB_CHECK_RANGE(path, gamma_track, 0.0, 1.0);
  TSB_CHECK_GE(path, lost_penalty, 0.0);
}

void SeanOptions::Check(const std::string& path) const {
  TSB_CHECK_GE(path, max_idle_ticks_map, 0);
  TSB_CHECK_GE(path, max_idle_ticks_track, 0);
}

}  // namespace the_sean
