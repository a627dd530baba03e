#pragma once
/// \file
/// The resolved configuration of one `the_sean_bench run`: every component's options plus the
/// scheduler's. Written next to the results as config.yaml.

#include <string>

#include "the_sean/mapping/mapping_options.hpp"
#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/tracking/tracking_options.hpp"
#include "the_sean/trigger/policies.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

/// What a map action does at a tick where the policy did not ask for tracking: mapping needs the
/// pose of the observation it maps at.
enum class MapPose { kTrack, kLastPose };
const EnumNames<MapPose>& MapPoseNames();  // track|last_pose

struct SchedulerOptions {
  static constexpr bool kIsOptions = true;
  double tick_ms = 10.0;            ///< decision tick (the paper's decision chain) [ms]
  double active_window_ms = 30.0;   ///< N_e counts left events in this window [ms] (paper: 30 ms)
  double event_buffer_ms = 60.0;    ///< recent left events kept for mapping [ms]
  /// track: run (and count) tracking first so the map is built at a tracked pose (ESVO maps only
  /// at tracked TS); last_pose: map with the last tracked pose (zero-motion assumption).
  MapPose map_without_track = MapPose::kTrack;
  int min_map_points = 300;         ///< a published map with fewer points means lost (ESVO: BATCH_SIZE)
  /// On re-initialisation the new map is anchored at the last tracked pose, so the trajectory stays
  /// in one world frame (ESVO restarts at identity). false reproduces ESVO's restart.
  bool reinit_keep_pose = true;

  template <class V>
  void Visit(V& v) {
    v("tick_ms", tick_ms);
    v("active_window_ms", active_window_ms);
    v("event_buffer_ms", event_buffer_ms);
    v.Enum("map_without_track", map_without_track, MapPoseNames());
    v("min_map_points", min_map_points);
    v("reinit_keep_pose", reinit_keep_pose);
  }
  void Check(const std::string& path) const;
};

struct RunOptions {
  static constexpr bool kIsOptions = true;
  std::string method = "esvo";        ///< method label written to metrics.csv
  bool use_adaptive_accumulation = false;  ///< render AA for mapping (esvo2)
  SchedulerOptions scheduler;
  TimeSurfaceOptions time_surface;
  AdaptiveAccumulationOptions adaptive_accumulation;
  MappingOptions mapping;
  TrackingOptions tracking;
  TriggerOptions trigger;

  template <class V>
  void Visit(V& v) {
    v("method", method);
    v("use_adaptive_accumulation", use_adaptive_accumulation);
    v("scheduler", scheduler);
    v("time_surface", time_surface);
    v("adaptive_accumulation", adaptive_accumulation);
    v("mapping", mapping);
    v("tracking", tracking);
    v("trigger", trigger);
  }
  void Check(const std::string& path) const {}
};

}  // namespace the_sean
