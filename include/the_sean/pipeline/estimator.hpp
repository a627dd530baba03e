#pragma once
/// \file
/// The ESVO-style estimator driven tick by tick: it keeps the event surfaces and a buffer of
/// recent rectified left events, renders the representations on demand at the tick time, and runs
/// the initialisation state machine, tracking and mapping when asked.
///
/// State machine (esvo.md 1.4, made deterministic):
///   kInitializing --map action, SGM >= threshold--> kTracking (world = rect_left at that tick, or
///   the last tracked pose after a re-initialisation) --tracking fails or the published map is too
///   small--> kInitializing (counted as a re-initialisation).
/// Within a tick, tracking runs before mapping; a map action at a tick without a track action
/// runs tracking first (SchedulerOptions::map_without_track = track) or uses the last pose.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/pipeline/ops_count.hpp"
#include "the_sean/pipeline/run_options.hpp"
#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/tracking/tracker.hpp"
#include "the_sean/trigger/trigger_policy.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

/// Everything the estimator did in one tick (a superset of TickOutcome).
struct EstimatorTick {
  TickOutcome outcome;
  bool initialized_after = false;  ///< state after the tick
  bool reinitialized = false;      ///< tracking was lost in this tick
  bool forced_track = false;       ///< tracking ran because mapping needed a pose
  bool reference_changed = false;  ///< a new tracking reference was set (initialisation or published map)
  int map_size = 0;                ///< points of the current reference map
  TrackingResult tracking;         ///< valid if outcome.tracked
  MappingResult mapping;           ///< valid if outcome.mapped
};

class Estimator {
 public:
  Estimator(const RunOptions& options, const StereoRig& rig, const RectificationMaps& left,
            const RectificationMaps& right, ThreadPool* pool, StageTimer* timer, uint64_t seed);
  ~Estimator();

  /// Feeds new events (time-ordered, later than all previous ones, left events rectified).
  void AddEvents(const StereoEvents& events);
  /// Runs the requested actions at tick time t_ns (all added events have t < t_ns).
  EstimatorTick Tick(int64_t t_ns, bool map, bool track);

  bool initialized() const { return initialized_; }
  /// Tracked poses of rect_left in the world (one per tracking, plus the initialisation pose).
  const Trajectory& trajectory() const { return trajectory_; }
  const EventArray& left_buffer() const { return left_buffer_; }
  /// The current tracking reference (the map of the last tick with reference_changed), nullptr
  /// before the first initialisation.
  const ReferenceMap* reference_map() const { return initialized_ ? mapper_->reference() : nullptr; }
  /// The time-surface pair rendered at t_ns in this tick, nullptr if none was rendered at t_ns.
  const TimeSurfaceFrame* time_surface_at(int64_t t_ns) const { return frame_t_ns_ == t_ns ? &frame_ : nullptr; }
  int reinitializations() const { return reinits_; }
  /// Operation counts of the TS, AA, tracking and mapping calls so far (ops_count.hpp).
  const OpsLedger& ops() const { return ops_; }

  /// Ground-truth pose provider T_gtworld_rectleft(t) for the oracle diagnostics (false outside it).
  using PoseFn = std::function<bool(int64_t, SE3*)>;
  /// Oracle diagnostics (off unless set): map_poses feeds mapping the ground-truth poses instead of
  /// the tracked ones; track_init starts every tracking solve at the ground-truth pose. Ground truth
  /// is expressed in the estimator's world by T_world_gtworld = T_world_init * T_gtworld_init^-1,
  /// fixed at each (re-)initialisation. Isolates tracking error from map error (README, issue 6).
  void SetOracle(PoseFn pose, bool map_poses, bool track_init);

 private:
  const TimeSurfaceFrame& LeftFrame(int64_t t_ns);
  const TimeSurfaceFrame& StereoFrame(int64_t t_ns);
  TrackingResult RunTracking(int64_t t_ns);
  MappingInput MakeMappingInput(int64_t t_ns, const SE3& T_world_obs);
  void Lose(int64_t t_ns, EstimatorTick* tick);
  bool PoseAt(int64_t t_ns, SE3* T) const;
  bool OraclePose(int64_t t_ns, SE3* T_world_rectleft) const;

  RunOptions options_;
  const StereoRig& rig_;
  const RectificationMaps& left_maps_;
  const RectificationMaps& right_maps_;
  StageTimer* timer_;
  ActiveEventSurface sae_left_, sae_right_;
  TimeSurfaceBuilder ts_builder_;
  std::unique_ptr<AdaptiveAccumulator> aa_;
  std::unique_ptr<Mapper> mapper_;
  std::unique_ptr<Tracker> tracker_;
  EventArray left_buffer_;            ///< recent left events (event_buffer_ms)
  std::size_t aa_begin_ = 0;          ///< first left-buffer event not yet accumulated by AA
  int64_t last_aa_t_ns_ = INT64_MIN;  ///< time of the previous AA render
  AdaptiveAccumulationFrame aa_frame_;
  TimeSurfaceFrame frame_;
  int64_t frame_t_ns_ = INT64_MIN;
  bool frame_has_right_ = false;
  bool initialized_ = false;
  SE3 T_world_cur_ = SE3::Identity();
  SE3 T_world_anchor_ = SE3::Identity();  ///< pose the next initialisation is anchored at
  int64_t t_cur_ns_ = 0;
  SE3 T_world_prev_ = SE3::Identity();    ///< pose of the tracking before the last (motion prior)
  int64_t t_prev_ns_ = 0;                 ///< its time; == t_cur_ns_ when there is none
  Trajectory trajectory_;
  int reinits_ = 0;
  PoseFn oracle_;
  bool oracle_map_poses_ = false, oracle_track_init_ = false;
  bool oracle_aligned_ = false;
  SE3 T_world_gtworld_ = SE3::Identity();
  OpsLedger ops_;
};

}  // namespace the_sean
