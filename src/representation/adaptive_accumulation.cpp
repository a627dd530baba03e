#include "the_sean/representation/adaptive_accumulation.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <vector>

#include "the_sean/util/error.hpp"

namespace the_sean {

AdaptiveAccumulator::AdaptiveAccumulator(const AdaptiveAccumulationOptions& options, const RectificationMaps& maps)
    : options_(options), maps_(maps) {
  options_.Check("adaptive_accumulation");
  TSB_ENSURE(maps_.raw_width > 0 && maps_.raw_height > 0 && !maps_.rect_to_raw_x.empty(), DataError,
             "adaptive accumulation: rectification maps are empty");
  cell_w_ = (maps_.raw_width + options_.cells_x - 1) / options_.cells_x;
  cell_h_ = (maps_.raw_height + options_.cells_y - 1) / options_.cells_y;
  cv::convertMaps(maps_.rect_to_raw_x, maps_.rect_to_raw_y, remap1_, remap2_, CV_16SC2, false);
}

void AdaptiveAccumulator::Render(const EventArray& events, std::size_t begin, std::size_t end, int64_t t_ns,
                                 AdaptiveAccumulationFrame* frame) const {
  TSB_ASSERT(begin <= end && end <= events.size());
  const int w = maps_.raw_width, h = maps_.raw_height;
  const int n_cells = options_.cells_x * options_.cells_y;
  // Events after the render time are not part of this accumulation.
  while (end > begin && events.t_ns[end - 1] > t_ns) --end;

  frame->t_ns = t_ns;
  frame->count_raw = cv::Mat::zeros(h, w, CV_8U);
  cv::Mat binary = cv::Mat::zeros(h, w, CV_8U);
  frame->accumulated = 0;

  // Pass 1 (forward): reference activity per cell, A <- A / (1 + A dt) + 1 (ESVO2 eq. 2, eq. 1).
  std::vector<double> a_final(n_cells, 0.0), t_last(n_cells, 0.0);
  for (std::size_t i = begin; i < end; ++i) {
    const int c = CellOf(events.x[i], events.y[i]);
    const double t = static_cast<double>(events.t_ns[i]) * 1e-9;
    const double beta = 1.0 / (1.0 + a_final[c] * std::abs(t - t_last[c]));
    a_final[c] = beta * a_final[c] + 1.0;
    t_last[c] = t;
  }

  // Pass 2 (newest first): accumulate per cell while the reverse activity has not converged to
  // the reference one; the test runs every check_every_events accumulated events of the cell,
  // once a previous check exists.
  std::vector<double> a_rev(n_cells, 0.0), a_prev_check(n_cells, 0.0);
  std::fill(t_last.begin(), t_last.end(), 0.0);
  std::vector<int> since_check(n_cells, 0);
  std::vector<uint8_t> open(n_cells, 1);
  int n_converged = 0;
  for (std::size_t j = end; j > begin; --j) {
    const std::size_t i = j - 1;
    const int x = events.x[i], y = events.y[i];
    const int c = CellOf(x, y);
    if (!open[c]) continue;
    const double t = static_cast<double>(events.t_ns[i]) * 1e-9;
    const double beta = 1.0 / (1.0 + a_rev[c] * std::abs(t - t_last[c]));
    a_rev[c] = beta * a_rev[c] + 1.0;
    t_last[c] = t;
    uint8_t& cnt = frame->count_raw.at<uint8_t>(y, x);
    if (cnt < 255) ++cnt;  // saturating (ESVO2's uchar counter wraps)
    binary.at<uint8_t>(y, x) = 255;
    ++frame->accumulated;
    if (++since_check[c] >= options_.check_every_events) {
      if (a_prev_check[c] != 0.0 && std::abs(a_rev[c] - a_final[c]) < options_.convergence) {
        open[c] = 0;
        if (++n_converged == n_cells) break;
        continue;
      }
      a_prev_check[c] = a_rev[c];
      since_check[c] = 0;
    }
  }

  cv::remap(binary, frame->binary_rect, remap1_, remap2_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
}

}  // namespace the_sean
