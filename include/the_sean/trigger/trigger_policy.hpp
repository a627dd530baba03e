#pragma once
/// \file
/// Trigger policies decide, at each decision tick (every 10 ms of event time), whether to run
/// tracking and/or mapping (paper section III: a_t = {a_map, a_track}). The pipeline calls
/// Decide() before running the estimator and Observe() after it with what the estimator
/// reported, which is where learning policies compute rewards and train.

#include <cstdint>
#include <memory>
#include <string>

#include "the_sean/events/event_types.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

/// What a policy may look at when deciding (nothing from the future, no ground truth).
struct TickInput {
  int64_t t_ns = 0;              ///< tick time: the tick covers events with t in [t_ns - tick_ns, t_ns)
  int64_t tick_index = 0;        ///< 0, 1, 2, ... decision ticks
  int64_t tick_ns = 10'000'000;  ///< tick length [ns]
  /// Left events of this tick (t in [t_ns - tick_ns, t_ns)) are events[begin, end).
  const EventArray* events = nullptr;
  std::size_t begin = 0, end = 0;
  int64_t events_in_tick = 0;    ///< left + right events of this tick
  int64_t n_active_window = 0;   ///< N_e: left events in the last `active_window_ms` (paper: 30 ms)
  bool initialized = false;      ///< estimator has a map and tracks (else the map action means init)
};

/// Diagnostics of one learning agent's decision (NaN / false where not applicable).
struct AgentDecisionInfo {
  double q_on = 0.0 / 0.0, q_off = 0.0 / 0.0;
  double epsilon = 0.0 / 0.0;  ///< exploration rate of the decision
  bool explored = false;       ///< the random branch of epsilon-greedy chose the action
};

/// The actions, with diagnostics of learning policies per agent.
struct TriggerDecision {
  bool map = false;
  bool track = false;
  AgentDecisionInfo map_agent, track_agent;
};

/// What the estimator reported for this tick (the paper's self-supervised reward inputs).
struct TickOutcome {
  bool initializing = false;  ///< the map action was an initialisation attempt
  bool mapped = false;        ///< mapping (or initialisation) ran
  bool tracked = false;       ///< tracking ran
  bool init_success = false;
  int n_sgm = 0;              ///< N_SGM of the initialisation attempt
  int n_bm = 0;               ///< N_BM of the mapping step
  double i_track = 0.0;       ///< I_track of the tracking solve
  bool track_ok = true;
  bool lost = false;          ///< tracking lost -> re-initialisation
};

/// Reward and training diagnostics of one learning agent (NaN where not applicable).
struct AgentLearningInfo {
  double reward = 0.0 / 0.0;  ///< reward of the executed action
  double loss = 0.0 / 0.0;    ///< loss of the training step of this tick's decision
};

/// Rewards and training diagnostics written to decisions.csv, per agent.
struct TickLearning {
  AgentLearningInfo map_agent, track_agent;
};

class TriggerPolicy {
 public:
  virtual ~TriggerPolicy() = default;
  virtual std::string name() const = 0;
  virtual TriggerDecision Decide(const TickInput& in) = 0;
  virtual TickLearning Observe(const TickInput& in, const TriggerDecision& decision, const TickOutcome& outcome) = 0;
};

}  // namespace the_sean
