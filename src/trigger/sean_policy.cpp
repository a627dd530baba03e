#include "the_sean/trigger/sean_policy.hpp"

#include <cmath>

#include "the_sean/util/error.hpp"

namespace the_sean {

namespace {
bool ScopeMaps(SeanScope s) { return s == SeanScope::kBoth || s == SeanScope::kMap; }
bool ScopeTracks(SeanScope s) { return s == SeanScope::kBoth || s == SeanScope::kTrack; }
constexpr uint64_t kMapStream = 0x6d6170ULL, kTrackStream = 0x747261636bULL;
}  // namespace

SeanPolicy::SeanPolicy(const SeanOptions& options, SeanScope scope, const FixedRateOptions& fixed,
                       const PolicyContext& context)
    : options_(options),
      scope_(scope),
      fixed_(fixed),
      map_reward_(options.reward),
      track_reward_(options.reward) {
  CheckOptions(options_, "trigger.sean");
  counter_ = std::make_unique<SeanInputLayout>(options_.network, context.sensor_width, context.sensor_height);
  if (ScopeMaps(scope_)) {
    map_ = std::make_unique<SeanAgent>(options_.network, options_.learning, context.sensor_width,
                                       context.sensor_height, HashKeys(context.seed, kMapStream));
  }
  if (ScopeTracks(scope_)) {
    track_ = std::make_unique<SeanAgent>(options_.network, options_.learning, context.sensor_width,
                                         context.sensor_height, HashKeys(context.seed, kTrackStream));
  }
}

double SeanPolicy::IdleInput(int64_t idle_ticks) const {
  const int s = options_.network.idle_input_ticks;
  return s > 0 ? 1.0 - std::exp(-static_cast<double>(idle_ticks) / s) : 0.0;
}

void SeanPolicy::Account(const SeanAgent& a) {
  ++cost_.decisions;
  cost_.forward_ops += a.last_forward_ops();
  if (!std::isnan(a.last_loss())) {
    ++cost_.train_steps;
    cost_.train_ops += a.last_train_ops();
  }
}

TriggerDecision SeanPolicy::Decide(const TickInput& in) {
  TriggerDecision d = fixed_.Decide(in);
  map_tick_ = track_tick_ = -1;
  if (map_) d.map = false;
  if (track_) d.track = false;
  if (!map_ && !track_) return d;
  if (in.initialized != was_initialized_) track_reward_.ResetLast();  // (re-)initialised or lost
  was_initialized_ = in.initialized;
  if (in.events_in_tick == 0) return d;

  if (steps_ == 0) {
    const int64_t step_ns = static_cast<int64_t>(options_.network.step_us) * 1000;
    TSB_ENSURE(in.tick_ns > 0 && in.tick_ns % step_ns == 0, ConfigError,
               "SEAN: decision tick of {} ns is not a multiple of sean.network.step_us = {} us", in.tick_ns,
               options_.network.step_us);
    steps_ = static_cast<int>(in.tick_ns / step_ns);
  }
  auto counts = std::make_shared<SeanCounts>();
  if (in.events != nullptr) {
    *counts = counter_->Count(*in.events, in.begin, in.end, in.t_ns, steps_);
  } else {
    counts->steps = steps_;
    counts->offset.assign(1, 0);
  }

  if (map_) {
    const bool force = options_.max_idle_ticks_map > 0 && idle_map_ >= options_.max_idle_ticks_map;
    const SeanAgentDecision a = map_->Decide(map_->MakeState(counts, IdleInput(idle_map_)), force);
    d.map = a.on;
    d.q_map_on = a.q_on;
    d.q_map_off = a.q_off;
    d.epsilon_map = a.epsilon;
    d.explored_map = a.explored;
    map_tick_ = in.tick_index;
    map_init_phase_ = !in.initialized;
    Account(*map_);
  }
  if (track_ && in.initialized) {
    const bool force = options_.max_idle_ticks_track > 0 && idle_track_ >= options_.max_idle_ticks_track;
    const SeanAgentDecision a = track_->Decide(track_->MakeState(counts, IdleInput(idle_track_)), force);
    d.track = a.on;
    d.q_track_on = a.q_on;
    d.q_track_off = a.q_off;
    d.epsilon_track = a.epsilon;
    d.explored_track = a.explored;
    track_tick_ = in.tick_index;
    Account(*track_);
  }
  return d;
}

TickLearning SeanPolicy::Observe(const TickInput& in, const TriggerDecision&, const TickOutcome& outcome) {
  TickLearning l;
  if (map_ && map_tick_ >= 0 && map_tick_ == in.tick_index) {
    const bool executed = outcome.mapped;
    const double r_off = map_reward_.OffReward(map_init_phase_, in.n_active_window);
    const double r = map_reward_.Compute(map_init_phase_, executed, outcome, in.n_active_window);
    map_->Reward(r, executed, r_off);
    l.reward_map = r;
    l.loss_map = map_->last_loss();
    idle_map_ = executed ? 0 : idle_map_ + 1;
    map_tick_ = -1;
  }
  if (track_ && track_tick_ >= 0 && track_tick_ == in.tick_index) {
    const bool executed = outcome.tracked;
    const double r_off = track_reward_.OffReward(in.n_active_window);
    const double r = track_reward_.Compute(executed, outcome, in.n_active_window);
    track_->Reward(r, executed, r_off);
    l.reward_track = r;
    l.loss_track = track_->last_loss();
    idle_track_ = executed ? 0 : idle_track_ + 1;
    track_tick_ = -1;
  }
  return l;
}

}  // namespace the_sean
