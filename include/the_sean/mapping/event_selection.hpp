#pragma once
/// \file
/// Which left events (or sampled contour points) a mapping step works on
/// (esvo.md 1.3, 3.2, 5.2; ESVO esvo_Mapping::dataTransferring / createDenoisingMask /
/// extractDenoisedEvents; ESVO2 esvo2_Mapping::AACallback / selectPoint).

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/representation/time_surface.hpp"

namespace the_sean {

/// A left event (or an ESVO2 pseudo-event) as mapping sees it.
struct MappingEvent {
  uint16_t x = 0, y = 0;   ///< raw pixel
  float xr = 0, yr = 0;    ///< rectified coordinate (NaN if none)
  int64_t t_ns = 0;
};

/// Events with t in (t_ns - window_ns, t_ns], newest first, at most max_count (needs rectified
/// coordinates in `events`).
std::vector<MappingEvent> RecentEvents(const EventArray& events, int64_t t_ns, int64_t window_ns, int max_count);

/// ESVO denoising: the binary raw-pixel image of `all` is median filtered (3x3); the events of
/// `candidates` (in order) whose raw pixel survives are kept, at most max_keep.
std::vector<MappingEvent> DenoiseEvents(const std::vector<MappingEvent>& all,
                                        const std::vector<MappingEvent>& candidates, int raw_width,
                                        int raw_height, int max_keep);

/// ESVO2 contour sampling from the adaptive-accumulation count image (raw pixels): per cell
/// (cells_x x cells_y, size ceil(W/cx) x ceil(H/cy)) the pixels with count > 0 are shuffled
/// (seeded; ESVO2 uses an unseeded random_shuffle) and stably sorted by count, descending; a cell
/// gives min(floor(n_points r_c), n_c / 2) pixels, r_c = 0.75 n_c / n_total; the remaining budget
/// is spread evenly over the cells (still capped at n_c / 2). Returned in sampling order (cell by
/// cell), with time t_ns and rectified coordinates from `maps`. `sort_key` (raw size, CV_8U):
/// sort by it instead of the count (not ESVO2; MappingOptions::aa_sort_recency).
std::vector<MappingEvent> SampleContourPoints(const cv::Mat& count_raw, int cells_x, int cells_y, int n_points,
                                              uint64_t seed, const RectificationMaps& maps, int64_t t_ns,
                                              const cv::Mat* sort_key = nullptr);

/// ESVO2 selectPoint: points 4 px inside a 4 px margin (raw and rectified) are split by the local
/// edge orientation from the negative-TS Sobel gradients at their rectified pixel:
/// |du| / |dv| (each floored to 0.1 when <= 0.01, in Sobel units) < eta -> near-horizontal edge
/// (temporal set), else static set.
void SplitByEdgeOrientation(const std::vector<MappingEvent>& points, const TrackingMaps& maps, double eta,
                            std::vector<MappingEvent>* static_set, std::vector<MappingEvent>* temporal_set);

}  // namespace the_sean
