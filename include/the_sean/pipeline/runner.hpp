#pragma once
/// \file
/// The deterministic event-time scheduler: decision ticks every SchedulerOptions::tick_ms of
/// event time; at each tick the events of [t - tick, t) are fed to the estimator, the trigger
/// policy decides (a_map, a_track) from what it may see, the estimator runs tracking then mapping,
/// and the policy observes the outcome (rewards, training). Nothing depends on wall time or
/// thread scheduling, so the same inputs, options and seed give the same trajectory.

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "the_sean/events/sequence.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/pipeline/estimator.hpp"
#include "the_sean/pipeline/run_options.hpp"
#include "the_sean/trigger/trigger_policy.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

/// One row of decisions.csv.
struct TickRecord {
  int64_t t_ns = 0;
  int64_t tick_index = 0;
  int64_t events = 0;   ///< left + right events of the tick
  int64_t n_e = 0;      ///< N_e (left events in the active window)
  bool initialized_before = false;
  TriggerDecision decision;
  EstimatorTick estimator;
  TickLearning learning;
};

struct RunControl {
  int64_t t_start_ns = std::numeric_limits<int64_t>::min();  ///< absolute; default = first event
  int64_t t_end_ns = std::numeric_limits<int64_t>::max();    ///< absolute; default = last event
  int threads = 1;
  uint64_t seed = 0;
  bool progress = true;                                      ///< progress lines on stderr
  std::function<void(const TickRecord&)> on_tick;            ///< called after every tick
  /// Called after on_tick at every tick that set a new tracking reference: its map and the
  /// time-surface pair it was built from (nullptr if that tick rendered none at the map's time);
  /// both valid only during the call.
  std::function<void(const ReferenceMap&, const TimeSurfaceFrame*)> on_map;
  /// Oracle diagnostics (Estimator::SetOracle): ground-truth T_gtworld_rectleft(t) and its uses.
  Estimator::PoseFn oracle_pose;
  bool oracle_map_poses = false;
  bool oracle_track_init = false;
};

struct RunSummary {
  Trajectory trajectory_rect;  ///< T_world_rectleft, one pose per tracking (+ init pose)
  Trajectory trajectory_left;  ///< T_world_left (raw left camera), comparable to ground truth
  int64_t decisions = 0;       ///< N, number of decision ticks
  int64_t tracks = 0;          ///< ticks where tracking ran
  int64_t maps = 0;            ///< ticks where mapping or initialisation ran
  int64_t forced_tracks = 0;   ///< tracking runs added because mapping needed a pose
  int64_t reinits = 0;
  int64_t init_attempts = 0;
  int64_t events = 0;          ///< left + right events processed
  int64_t t_begin_ns = 0, t_end_ns = 0;  ///< processed span
  double wall_s = 0.0;
  StageTimer timer;
  std::string policy;
  /// OPs per module (ops_count.hpp): the estimator's, plus SEAN's forward/backprop from
  /// SeanPolicy::cost() when the policy is SEAN (zero calls otherwise).
  OpsLedger ops;
};

/// Runs the pipeline over [t_start, t_end] of `seq`. Throws on data errors.
RunSummary RunPipeline(const Sequence& seq, const RunOptions& options, const RunControl& control);

}  // namespace the_sean
