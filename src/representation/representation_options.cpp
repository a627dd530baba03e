#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean {

const EnumNames<TimeSurfaceMode>& TimeSurfaceModeNames() {
  static const EnumNames<TimeSurfaceMode> names = {{TimeSurfaceMode::kEsvo, "esvo"},
                                                   {TimeSurfaceMode::kEsvo2, "esvo2"}};
  return names;
}

void TimeSurfaceOptions::Check(const std::string& path) const {
  TSB_CHECK_GT(path, decay_ms, 0.0);
  TSB_CHECK_OPTION(median_blur_kernel >= 1 && median_blur_kernel % 2 == 1, path, median_blur_kernel, "odd and >= 1");
  TSB_CHECK_OPTION(tracking_blur_kernel >= 1 && tracking_blur_kernel % 2 == 1, path, tracking_blur_kernel,
                   "odd and >= 1");
  TSB_CHECK_GE(path, os_ts_blur_size, 1);
}

void AdaptiveAccumulationOptions::Check(const std::string& path) const {
  TSB_CHECK_GE(path, cells_x, 1);
  TSB_CHECK_GE(path, cells_y, 1);
  TSB_CHECK_GT(path, convergence, 0.0);
  TSB_CHECK_GE(path, check_every_events, 1);
}

}  // namespace the_sean
