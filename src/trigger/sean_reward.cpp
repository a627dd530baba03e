#include "the_sean/trigger/sean_reward.hpp"

#include <cmath>

namespace the_sean {

namespace {
double IdleFactor(const SeanRewardOptions& o, double gamma, int64_t idle_ticks) {
  if (o.idle_decay == SeanIdleDecay::kOnce) return gamma;
  return std::pow(gamma, static_cast<double>(idle_ticks));
}

/// The OFF reward of both agents: IdleFactor * N(t_last) - lambda_e N_e + R_idle.
double IdleReward(const SeanRewardOptions& o, double gamma, int64_t idle_ticks, double last, double e,
                  double r_idle) {
  return IdleFactor(o, gamma, idle_ticks) * last - o.lambda_e * e + r_idle;
}

/// N_e as Compute would normalise it at this tick, leaving the running mean `ne` unchanged.
double PeekNormE(const SeanRewardOptions& o, const RunningMean& ne, int64_t n_e) {
  const double e = static_cast<double>(n_e);
  if (!o.normalize) return e;
  RunningMean m = ne;
  m.Add(e);
  return m.Normalize(e);
}
}  // namespace

SeanMapReward::SeanMapReward(const SeanRewardOptions& options)
    : o_(options), ne_(options.ne_norm_rate), sgm_(options.norm_rate), bm_(options.norm_rate) {}

double SeanMapReward::NormE(int64_t n_e) {
  const double e = static_cast<double>(n_e);
  if (!o_.normalize) return e;
  ne_.Add(e);
  return ne_.Normalize(e);
}

double SeanMapReward::Compute(bool init_phase, bool executed, const TickOutcome& out, int64_t n_e) {
  const double e = NormE(n_e);
  if (init_phase) {
    if (!in_init_) {  // a new initialisation phase
      in_init_ = true;
      sgm_prev_ = 0.0;
    }
    if (!executed) return -o_.alpha;
    const double n = static_cast<double>(out.n_sgm);
    double r = n - sgm_prev_;
    if (o_.normalize) {
      sgm_.Add(n);
      r = sgm_.Normalize(n) - sgm_.Normalize(sgm_prev_);
    }
    sgm_prev_ = n;
    if (out.init_success) {
      bm_last_ = 0.0;
      idle_ = 0;
    }
    return r;
  }
  in_init_ = false;
  if (executed) {
    const double n = static_cast<double>(out.n_bm);
    double nb = n;
    if (o_.normalize) {
      bm_.Add(n);
      nb = bm_.Normalize(n);
    }
    if (out.n_bm > 0) {
      bm_last_ = n;
      idle_ = 0;
    } else {
      ++idle_;
    }
    return nb + o_.lambda_e * e;
  }
  ++idle_;
  const double last = o_.normalize ? bm_.Normalize(bm_last_) : bm_last_;
  return IdleReward(o_, o_.gamma_map, idle_, last, e, o_.r_idle_map);
}

double SeanMapReward::OffReward(bool init_phase, int64_t n_e) const {
  if (init_phase) return -o_.alpha;
  const double e = PeekNormE(o_, ne_, n_e);
  const double last = o_.normalize ? bm_.Normalize(bm_last_) : bm_last_;
  return IdleReward(o_, o_.gamma_map, idle_ + 1, last, e, o_.r_idle_map);
}

SeanTrackReward::SeanTrackReward(const SeanRewardOptions& options)
    : o_(options), ne_(options.ne_norm_rate), it_(options.norm_rate) {}

double SeanTrackReward::Compute(bool executed, const TickOutcome& out, int64_t n_e) {
  double e = static_cast<double>(n_e);
  if (o_.normalize) {
    ne_.Add(e);
    e = ne_.Normalize(e);
  }
  if (executed) {
    const bool valid = out.tracked && out.track_ok && !out.lost && std::isfinite(out.i_track);
    const double i = std::isfinite(out.i_track) ? out.i_track : 0.0;
    double in = i;
    if (o_.normalize) {
      if (valid) it_.Add(i);
      in = it_.Normalize(i);
    }
    if (valid) {
      i_last_ = i;
      idle_ = 0;
    } else {
      ++idle_;
    }
    return in + o_.lambda_e * e - (out.lost ? o_.lost_penalty : 0.0);
  }
  ++idle_;
  const double last = o_.normalize ? it_.Normalize(i_last_) : i_last_;
  return IdleReward(o_, o_.gamma_track, idle_, last, e, o_.r_idle_track);
}

double SeanTrackReward::OffReward(int64_t n_e) const {
  const double e = PeekNormE(o_, ne_, n_e);
  const double last = o_.normalize ? it_.Normalize(i_last_) : i_last_;
  return IdleReward(o_, o_.gamma_track, idle_ + 1, last, e, o_.r_idle_track);
}

}  // namespace the_sean
