#pragma once
/// \file
/// Operation counts of the estimator modules for the paper's Table IV (ops.csv of `run`).
///
/// Unit: as SEAN's counts (trigger/sean_cost.hpp): one OP is one floating-point or pixel-value
/// add, subtract, multiply, divide, compare, abs, sqrt or exp; a multiply-accumulate (MAC) is 2
/// OPs; integer index arithmetic, memory traffic, allocation and copies are not counted. Each
/// count follows the code path of the module per pixel / event / point, with the workload of the
/// call (image size, events, sampled points, iterations, matches) taken from what the call did.
/// Where a kernel is OpenCV's, its textbook cost is used (stated per function below).
///
///   ts        TimeSurfaceOps: per raw pixel 3 (never-test, age subtraction, LUT threshold
///             compare); median k x k (k = 3: the 19 compare-exchanges of the 9-element sorting
///             network = 38; k > 3: k^2 ceil(log2 k^2)); bilinear remap 8 per rectified pixel
///             (3 lerps of 2 and the weight pair); left camera only, the tracking maps: ESVO
///             Gaussian k x k separable 2k MAC = 4k, ESVO2 OS-TS box blur separable running sums 4 +
///             normalise 1 + zero test 1; negation 2 (convertTo a x + b); Sobel x and y 3x3
///             separable 5 each. A stereo render (mapping) renders the right TS too.
///   aa        AdaptiveAccumulationOps: pass 1 per event 8 (ns->s 1, |dt| 2, 1 + A dt 2, divide 1,
///             beta A + 1 2); pass 2 per accumulated event 8 + count 1 + check compare 1; bilinear
///             remap of the binary image 8 per rectified pixel.
///   tracking  TrackingOps: per point residual 56 (R p + t 18, projection 3 rows of 3 MAC + add =
///             21, divide + 2 multiplies 3, bounds 4, bilinear 8, Huber weight 2: compare, divide
///             + sqrt-free square 2); per point Jacobian 73 (D 18, 2 bilinear gradients 16, D^T g
///             9, R^T 15, cross 9, scale/negate 6); mini-batch (Eigen LM): per iteration one
///             Jacobian of the batch plus the QR of the n x 6 Jacobian (2 n 6^2 = 72 n) and nfev
///             residual batches; full LM: per linearisation residual + Jacobian + normal equations
///             (21 + 6 MAC + 6 weight products = 60) [+ 64 second-order term: Ju 2x6 26, slopes 16,
///             Ju^T Hi Ju 22]; both: the post-solve information pass over all sampled points
///             (residual + Jacobian + J^T J 42 + r^2 2). The 6x6 solves (< 300 OPs) are included
///             as 300 per iteration.
///   mapping   MappingOps: a model from the call's counters and options (the mapper does not count
///             itself): SGM initialisation 52 per pixel and disparity (Birchfield-Tomasi cost 8,
///             block sum 4, 5 aggregation paths of 7, sum 5) on the rectified pair; a step:
///             block matching per event N(5) for the left patch statistics (N = patch pixels) and
///             per disparity candidate 6 N + 15 (right sums and ZNCC), candidates = effective
///             disparity range / step + 2 (step - 1); ESVO depth refinement per match
///             refine_iterations x 2 residual patches (value + numeric derivative) x 26 N (two
///             bilinear patches 16, Student-t weight 10); fusion 150 per new point and per point
///             of the propagated map (transform 18, project 21, 4 neighbours x 27); regularisation
///             (2r + 1)^2 x 3 per map point. ESVO2 temporal stereo is not counted (MappingResult has
///             no counter of its points; it is off in the esvo2 presets).
///   sean_*    from SeanPolicy::cost() (sean_cost.hpp): forward per agent decision, backprop per
///             training step.

#include <cstdint>
#include <string>

#include "the_sean/mapping/mapper.hpp"
#include "the_sean/mapping/mapping_options.hpp"
#include "the_sean/representation/adaptive_accumulation.hpp"
#include "the_sean/representation/time_surface.hpp"
#include "the_sean/tracking/tracker.hpp"
#include "the_sean/tracking/tracking_options.hpp"

namespace the_sean {

struct ModuleOps {
  int64_t calls = 0;
  double ops = 0.0;
  void Add(double o) {
    ++calls;
    ops += o;
  }
};

/// The Table IV modules (paper: TS, AA, Tracking, Mapping, SEAN BP; plus SEAN forward).
struct OpsLedger {
  ModuleOps ts, aa, tracking, mapping, sean_forward, sean_backprop;
};

/// One TS render: left (+ right if stereo) from raw to rectified, the left tracking maps.
double TimeSurfaceOps(const TimeSurfaceOptions& o, int raw_width, int raw_height, int rect_width, int rect_height,
                      bool stereo);
/// One AA render of `events` events of which `accumulated` were accumulated.
double AdaptiveAccumulationOps(int64_t events, int64_t accumulated, int rect_width, int rect_height);
/// One tracking call from its result (iterations, evaluations, sampled points).
double TrackingOps(const TrackingOptions& o, const TrackingResult& r);
/// One mapping call (initialisation if `init`), focal length x baseline `fb` [px m].
double MappingOps(const MappingOptions& o, const MappingResult& r, bool init, int rect_width, int rect_height,
                  double fb);

}  // namespace the_sean
