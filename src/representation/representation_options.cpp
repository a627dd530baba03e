#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean {

const EnumNames<TimeSurfaceMode>& TimeSurfaceModeNames() {
  static const EnumNames<TimeSurfaceMode> names = {{TimeSurfaceMode::kEsvo, "esvo"},
                                                   {TimeSurfaceMode::kEsvo2, "esvo2"}};
  return names;
}

void TimeSurfaceOptions::Check(const std::string& path) const {
  TSB_CHECK_OPTION(decay_ms > 0.0 && decay_ms <= kMaxTimeSurfaceDecayMs, path, decay_ms, "in (0, 1000] ms");
  // Upper bounds here and below: far beyond every published setting, and below the sizes at which
  // OpenCV's filters or our buffers fail (each found by running with the largest int).
  TSB_CHECK_ODD_RANGE(path, median_blur_kernel, 1, 31);
  TSB_CHECK_ODD_RANGE(path, tracking_blur_kernel, 1, 31);
  TSB_CHECK_RANGE(path, os_ts_blur_size, 1, 63);
}

void AdaptiveAccumulationOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, cells_x, 1, 1024);
  TSB_CHECK_RANGE(path, cells_y, 1, 1024);
  TSB_CHECK_GT(path, convergence, 0.0);
  TSB_CHECK_GE(path, check_every_events, 1);
}

}  // namespace the_sean
