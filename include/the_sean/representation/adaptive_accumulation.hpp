#pragma once
/// \file
/// ESVO2's adaptive accumulation (esvo.md 5.1). The image is split into cells_x x cells_y cells;
/// per cell an activity A is updated per event as A <- A / (1 + A dt) + 1 (dt = time since the
/// previous event of that cell). Pass 1 runs forward over the events since the previous render to
/// get A_final per cell; pass 2 runs newest to oldest, accumulating events per cell into a count
/// image (raw coordinates) and a binary image, while updating a reverse activity; every 10
/// accumulated events a cell stops once |A_rev - A_final| < 0.95; accumulation ends when all
/// cells converged.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>

#include "the_sean/events/event_types.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

struct AdaptiveAccumulationOptions {
  static constexpr bool kIsOptions = true;
  int cells_x = 8;                 ///< cells across the image (ESVO2 x_patches)
  int cells_y = 6;                 ///< cells down the image (ESVO2 y_patches)
  double convergence = 0.95;       ///< stop a cell when |A_rev - A_final| < this
  int check_every_events = 10;     ///< convergence test period [events per cell]

  template <class V>
  void Visit(V& v) {
    v("cells_x", cells_x);
    v("cells_y", cells_y);
    v("convergence", convergence);
    v("check_every_events", check_every_events);
  }
  void Check(const std::string& path) const;
};

struct AdaptiveAccumulationFrame {
  int64_t t_ns = 0;
  cv::Mat count_raw;    ///< CV_8U, raw coordinates: accumulated events per pixel (saturating)
  cv::Mat binary_rect;  ///< CV_8U, rectified (bilinear remap of the 0/255 binary image)
  int accumulated = 0;  ///< events accumulated over all cells
};

class AdaptiveAccumulator {
 public:
  AdaptiveAccumulator(const AdaptiveAccumulationOptions& options, const RectificationMaps& maps);
  /// Renders from the events [begin, end) of `events` (the events since the previous render);
  /// events with t > t_ns are ignored. Activities use dt in seconds (as ESVO2).
  void Render(const EventArray& events, std::size_t begin, std::size_t end, int64_t t_ns,
              AdaptiveAccumulationFrame* frame) const;
  const AdaptiveAccumulationOptions& options() const { return options_; }
  /// Cell of a raw pixel: (x / ceil(W / cells_x), y / ceil(H / cells_y)), row-major index.
  int CellOf(int x, int y) const { return (y / cell_h_) * options_.cells_x + x / cell_w_; }

 private:
  AdaptiveAccumulationOptions options_;
  const RectificationMaps& maps_;
  int cell_w_ = 1, cell_h_ = 1;
  cv::Mat remap1_, remap2_;  ///< fixed-point rect->raw maps
};

}  // namespace the_sean
