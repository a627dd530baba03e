#include "the_sean/mapping/event_selection.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {

std::vector<MappingEvent> RecentEvents(const EventArray& events, int64_t t_ns, int64_t window_ns, int max_count) {
  std::vector<MappingEvent> out;
  if (events.empty() || max_count <= 0) return out;
  TSB_ENSURE(events.rectified(), InternalError, "mapping: left events must carry rectified coordinates");
  const std::size_t end = events.LowerBound(t_ns + 1);          // t <= t_ns
  const std::size_t begin = events.LowerBound(t_ns - window_ns + 1);  // t > t_ns - window
  out.reserve(std::min<std::size_t>(end - std::min(begin, end), static_cast<std::size_t>(max_count)));
  for (std::size_t j = end; j > begin && static_cast<int>(out.size()) < max_count; --j) {
    const std::size_t i = j - 1;
    out.push_back({events.x[i], events.y[i], events.xr[i], events.yr[i], events.t_ns[i]});
  }
  return out;
}

std::vector<MappingEvent> DenoiseEvents(const std::vector<MappingEvent>& all,
                                        const std::vector<MappingEvent>& candidates, int raw_width,
                                        int raw_height, int max_keep) {
  cv::Mat map = cv::Mat::zeros(raw_height, raw_width, CV_8U);
  for (const MappingEvent& e : all) map.at<uint8_t>(e.y, e.x) = 255;
  cv::Mat mask;
  cv::medianBlur(map, mask, 3);
  std::vector<MappingEvent> out;
  out.reserve(std::min<std::size_t>(candidates.size(), static_cast<std::size_t>(std::max(0, max_keep))));
  for (const MappingEvent& e : candidates) {
    if (static_cast<int>(out.size()) >= max_keep) break;
    if (mask.at<uint8_t>(e.y, e.x) == 255) out.push_back(e);
  }
  return out;
}

std::vector<MappingEvent> SampleContourPoints(const cv::Mat& count_raw, int cells_x, int cells_y, int n_points,
                                              uint64_t seed, const RectificationMaps& maps, int64_t t_ns,
                                              const cv::Mat* sort_key) {
  TSB_ASSERT(count_raw.type() == CV_8U && cells_x > 0 && cells_y > 0);
  TSB_ASSERT(sort_key == nullptr || (sort_key->type() == CV_8U && sort_key->size() == count_raw.size()));
  const int H = count_raw.rows, W = count_raw.cols;
  const int cw = (W + cells_x - 1) / cells_x, ch = (H + cells_y - 1) / cells_y;
  const int n_cells = cells_x * cells_y;
  struct Px {
    int count;
    uint16_t x, y;
  };
  std::vector<std::vector<Px>> cells(n_cells);
  int n_total = 0;
  for (int y = 0; y < H; ++y) {
    const uint8_t* row = count_raw.ptr<uint8_t>(y);
    const uint8_t* key = sort_key != nullptr ? sort_key->ptr<uint8_t>(y) : row;
    for (int x = 0; x < W; ++x) {
      if (row[x] == 0) continue;
      cells[(y / ch) * cells_x + x / cw].push_back({key[x], static_cast<uint16_t>(x), static_cast<uint16_t>(y)});
      ++n_total;
    }
  }
  std::vector<MappingEvent> out;
  if (n_total == 0) return out;
  Rng rng(seed);
  std::vector<double> ratio(n_cells, 0.0);
  std::vector<std::size_t> taken(n_cells, 0);
  for (int c = 0; c < n_cells; ++c) {
    std::vector<Px>& v = cells[c];
    // Fisher-Yates with the project's RNG, then a stable sort: ties in count keep a random order.
    for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.UniformInt(i)]);
    std::stable_sort(v.begin(), v.end(), [](const Px& a, const Px& b) { return a.count > b.count; });
    ratio[c] = static_cast<double>(v.size()) / n_total * 0.75;
  }
  auto emit = [&](const Px& p) {
    float xr = std::numeric_limits<float>::quiet_NaN(), yr = xr;
    maps.RawToRect(p.x, p.y, &xr, &yr);
    out.push_back({p.x, p.y, xr, yr, t_ns});
  };
  for (int c = 0; c < n_cells; ++c) {
    const std::size_t quota = std::min(static_cast<std::size_t>(n_points * ratio[c]), cells[c].size() / 2);
    for (; taken[c] < quota; ++taken[c]) emit(cells[c][taken[c]]);
  }
  const int empty = n_points - static_cast<int>(out.size());
  if (empty > 0) {
    // ESVO2 restarts each cell at the index of its last taken pixel (duplicating it); we continue
    // after it.
    for (int c = 0; c < n_cells; ++c) {
      const std::size_t quota =
          std::min(static_cast<std::size_t>(n_points * ratio[c]) + static_cast<std::size_t>(empty / n_cells),
                   cells[c].size() / 2);
      for (; taken[c] < quota; ++taken[c]) emit(cells[c][taken[c]]);
    }
  }
  return out;
}

void SplitByEdgeOrientation(const std::vector<MappingEvent>& points, const TrackingMaps& maps, double eta,
                            std::vector<MappingEvent>* static_set, std::vector<MappingEvent>* temporal_set) {
  const int H = maps.grad_x.rows, W = maps.grad_x.cols;
  const int m = 4;  // ESVO2 "redundant"
  static_set->clear();
  temporal_set->clear();
  for (const MappingEvent& e : points) {
    // ESVO2 tests the raw coordinate against the rectified image size first, then the rectified one.
    if (e.y - m < m || e.y + m >= H || e.x - m < m || e.x + m >= W) continue;
    if (!(e.yr - m >= m && e.yr + m < H && e.xr - m >= m && e.xr + m < W)) continue;
    const int r = static_cast<int>(e.yr), c = static_cast<int>(e.xr);
    // TrackingMaps holds Sobel / 8; ESVO2's floor of 0.01 applies to raw Sobel values.
    double du = std::abs(8.0 * maps.grad_x.at<float>(r, c));
    double dv = std::abs(8.0 * maps.grad_y.at<float>(r, c));
    du = du <= 0.01 ? 0.1 : du;
    dv = dv <= 0.01 ? 0.1 : dv;
    if (du / dv < eta) {
      temporal_set->push_back(e);
    } else {
      static_set->push_back(e);
    }
  }
}

}  // namespace the_sean
