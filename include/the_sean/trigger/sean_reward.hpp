#pragma once
/// \file
/// Self-supervised rewards of the two SEAN agents (paper section IV-C), from what the estimator
/// reports (TickOutcome) and N_e = TickInput::n_active_window (active events in the last 30 ms).
///
/// Mapping agent, while the estimator is not initialised (a = a_init):
///   R_init = N_SGM(t) - N_SGM(t_prev)          if a_init = 1   (t_prev: previous attempt of this
///          = -alpha                            if a_init = 0    initialisation phase, 0 if none)
/// after initialisation (a = a_map):
///   R_map  = N_BM(t) + lambda_e N_e(t)                                   if a_map = 1
///          = gamma_map N_BM(t_last) - lambda_e N_e(t) + R_idle_map     if a_map = 0
/// Tracking agent (only while initialised):
///   R_track = I_track(t) + lambda_e N_e(t) [- lost_penalty if lost]     if a_track = 1
///           = gamma_track I_track(t_last) - lambda_e N_e(t) + R_idle_track   if a_track = 0
/// t_last = last valid trigger (mapping with N_BM > 0; tracking that succeeded), unset (0) after a
/// (re-)initialisation; the OFF term is gamma N(t_last) (idle_decay once, the paper as written)
/// or gamma^k N(t_last) with k >= 1 the decision ticks since t_last (idle_decay per_tick; equal to
/// the paper's form right after a trigger).
///
/// Normalisation (deviation, SeanRewardOptions::normalize, default on): N_SGM, N_BM, I_track and
/// N_e are each divided by their own running mean (bias-corrected EMA, so the first observation
/// maps to 1; N_e's with its own rate ne_norm_rate, 0 = mean of all ticks so far), making the
/// rewards O(1), independent of resolution and scene, and alpha, lambda_e,
/// R_idle dimensionless. N_BM(t_last) / I_track(t_last) are normalised by the current mean.

#include <cstdint>

#include "the_sean/trigger/sean_options.hpp"
#include "the_sean/trigger/trigger_policy.hpp"

namespace the_sean {

/// Bias-corrected exponential moving average: m_k = (1 - rho) m_{k-1} + rho x_k,
/// c_k = 1 - (1 - rho)^k, mean = m_k / c_k. rho = 0: the arithmetic mean (m_k = sum x, c_k = k).
class RunningMean {
 public:
  explicit RunningMean(double rate) : rate_(rate) {}
  void Add(double x) {
    if (rate_ == 0.0) {
      m_ += x;
      c_ += 1.0;
      return;
    }
    m_ = (1.0 - rate_) * m_ + rate_ * x;
    c_ = (1.0 - rate_) * c_ + rate_;
  }
  bool empty() const { return c_ == 0.0; }
  double mean() const { return c_ > 0.0 ? m_ / c_ : 0.0; }
  /// x / mean (0 if the mean is not positive).
  double Normalize(double x) const {
    const double m = mean();
    return m > 0.0 ? x / m : 0.0;
  }

 private:
  double rate_;
  double m_ = 0.0, c_ = 0.0;
};

class SeanMapReward {
 public:
  explicit SeanMapReward(const SeanRewardOptions& options);
  /// Reward of the mapping agent's executed action at one decision tick. `init_phase`: the
  /// estimator was not initialised when the decision was taken (R_init), else R_map.
  double Compute(bool init_phase, bool executed, const TickOutcome& outcome, int64_t n_e);
  /// The reward Compute(init_phase, false, ., n_e) would return now, without changing any state
  /// (the counterfactual OFF reward of an executed ON; call it before Compute).
  double OffReward(bool init_phase, int64_t n_e) const;

 private:
  double NormE(int64_t n_e);
  SeanRewardOptions o_;
  RunningMean ne_, sgm_, bm_;
  bool in_init_ = false;
  double sgm_prev_ = 0.0;   // N_SGM of the previous attempt in this initialisation phase
  double bm_last_ = 0.0;    // N_BM(t_last), 0 if unset
  int64_t idle_ = 0;        // decision ticks since t_last
};

class SeanTrackReward {
 public:
  explicit SeanTrackReward(const SeanRewardOptions& options);
  /// Reward of the tracking agent's executed action (only called while initialised).
  double Compute(bool executed, const TickOutcome& outcome, int64_t n_e);
  /// The reward Compute(false, ., n_e) would return now, without changing any state.
  double OffReward(int64_t n_e) const;
  /// Forget I_track(t_last) (after a re-initialisation the old pose information is void).
  void ResetLast() {
    i_last_ = 0.0;
    idle_ = 0;
  }

 private:
  SeanRewardOptions o_;
  RunningMean ne_, it_;
  double i_last_ = 0.0;
  int64_t idle_ = 0;
};

}  // namespace the_sean
