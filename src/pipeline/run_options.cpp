#include "the_sean/pipeline/run_options.hpp"

namespace the_sean {

const EnumNames<MapPose>& MapPoseNames() {
  static const EnumNames<MapPose> names = {{MapPose::kTrack, "track"}, {MapPose::kLastPose, "last_pose"}};
  return names;
}

void SchedulerOptions::Check(const std::string& path) const {
  TSB_CHECK_GT(path, tick_ms, 0.0);
  TSB_CHECK_GT(path, active_window_ms, 0.0);
  TSB_CHECK_OPTION(event_buffer_ms >= 12.0, path, event_buffer_ms, ">= 12 (mapping reads the last 10 ms)");
  TSB_CHECK_GE(path, min_map_points, 1);
}

}  // namespace the_sean
