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

/// The actions, with diagnostics of learning policies (NaN where not applicable).
struct TriggerDecision {
  bool map = false;
  bool track = false;
  double q_map_on = 0.0 / 0.0, q_map_off = 0.0 / 0.0;
  double q_track_on = 0.0 / 0.0, q_track_off = 0.0 / 0.0;
  double epsilon_map = 0.0 / 0.0, epsilon_track = 0.0 / 0.0;
  bool explored_map = false, explored_track = false;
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

/// Rewards and training diagnostics written to decisions.csv (NaN where not applicable).
struct TickLearning {
  double reward_map = 0.0 / 0.0;
  double reward_track = 0.0 / 0.0;
  double loss_map = 0.0 / 0.0;
  double loss_track = 0.0 / 0.0;
};

class TriggerPolicy {
 public:
  virtual ~TriggerPolicy() = default;
  virtual std::string name() const = 0;
  virtual TriggerDecision Decide(const TickInput& in) = 0;
  virtual TickLearning Observe(const TickInput& in, const TriggerDecision& decision, const TickOutcome& outcome) = 0;
};

}  // namespace the_sean
