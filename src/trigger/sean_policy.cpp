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
    map_.agent = std::make_unique<SeanAgent>(options_.network, options_.learning, context.sensor_width,
                                             context.sensor_height, HashKeys(context.seed, kMapStream));
  }
  if (ScopeTracks(scope_)) {
    track_.agent = std::make_unique<SeanAgent>(options_.network, options_.learning, context.sensor_width,
                                               context.sensor_height, HashKeys(context.seed, kTrackStream));
  }
  share_encoding_ = !options_.network.learn_input_gain;
  map_.max_idle_ticks = options_.max_idle_ticks_map;
  track_.max_idle_ticks = options_.max_idle_ticks_track;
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
    last_train_ns_.push_back(a.last_train_ns());
  }
}

bool SeanPolicy::DecideAgent(Slot* slot, const std::shared_ptr<SeanCounts>& counts, int64_t tick_index,
                             AgentDecisionInfo* info) {
  SeanAgent& agent = *slot->agent;
  const bool force = slot->max_idle_ticks > 0 && slot->idle >= slot->max_idle_ticks;
  std::shared_ptr<const SeanState> state;
  if (share_encoding_) {
    if (!encoded_) {
      agent.network().Encode(*counts, 0.0, &encoded_trace_);
      encoded_ = true;
    }
    state = agent.MakeState(counts, IdleInput(slot->idle), encoded_trace_);
  } else {
    state = agent.MakeState(counts, IdleInput(slot->idle));
  }
  const SeanAgentDecision a = agent.Decide(std::move(state), force);
  info->q_on = a.q_on;
  info->q_off = a.q_off;
  info->epsilon = a.epsilon;
  info->explored = a.explored;
  slot->tick = tick_index;
  Account(agent);
  return a.on;
}

bool SeanPolicy::Awaits(const Slot& slot, int64_t tick_index) {
  return slot.agent && slot.tick >= 0 && slot.tick == tick_index;
}

void SeanPolicy::Learn(Slot* slot, double r, bool executed, double r_off, AgentLearningInfo* info) {
  slot->agent->Reward(r, executed, r_off);
  info->reward = r;
  info->loss = slot->agent->last_loss();
  slot->idle = executed ? 0 : slot->idle + 1;
  slot->tick = -1;
}

TriggerDecision SeanPolicy::Decide(const TickInput& in) {
  TriggerDecision d = fixed_.Decide(in);
  map_.tick = track_.tick = -1;
  last_train_ns_.clear();
  if (map_.agent) d.map = false;
  if (track_.agent) d.track = false;
  if (!map_.agent && !track_.agent) return d;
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

  encoded_ = false;  // new counts
  if (map_.agent) {
    d.map = DecideAgent(&map_, counts, in.tick_index, &d.map_agent);
    map_init_phase_ = !in.initialized;
  }
  if (track_.agent && in.initialized) d.track = DecideAgent(&track_, counts, in.tick_index, &d.track_agent);
  return d;
}

TickLearning SeanPolicy::Observe(const TickInput& in, const TriggerDecision&, const TickOutcome& outcome) {
  TickLearning l;
  if (Awaits(map_, in.tick_index)) {
    const bool executed = outcome.mapped;
    const double r_off = map_reward_.OffReward(map_init_phase_, in.n_active_window);
    const double r = map_reward_.Compute(map_init_phase_, executed, outcome, in.n_active_window);
    Learn(&map_, r, executed, r_off, &l.map_agent);
  }
  if (Awaits(track_, in.tick_index)) {
    const bool executed = outcome.tracked;
    const double r_off = track_reward_.OffReward(in.n_active_window);
    const double r = track_reward_.Compute(executed, outcome, in.n_active_window);
    Learn(&track_, r, executed, r_off, &l.track_agent);
  }
  return l;
}

}  // namespace the_sean
