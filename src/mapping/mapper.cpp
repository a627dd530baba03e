#include "the_sean/mapping/mapper.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <deque>

#include "dynamic_batches.hpp"
#include "the_sean/mapping/block_matching.hpp"
#include "the_sean/mapping/depth_fusion.hpp"
#include "the_sean/mapping/depth_problem.hpp"
#include "the_sean/mapping/event_selection.hpp"
#include "the_sean/mapping/sgm_init.hpp"
#include "the_sean/mapping/temporal_stereo.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

namespace {

/// ESVO (esvo_Mapping) and ESVO2 (esvo2_Mapping, without IMU) mapping behind one class; the
/// variants differ in event selection, block matching and the depth problem (see mapper.hpp).
class StereoMapper final : public Mapper {
 public:
  StereoMapper(const MappingOptions& options, const StereoRig& rig, const RectificationMaps& left, ThreadPool* pool,
               StageTimer* timer);
  MappingResult Initialize(const MappingInput& in) override;
  MappingResult Step(const MappingInput& in) override;
  void Reset() override;
  const ReferenceMap* reference() const override { return has_ref_ ? &ref_ : nullptr; }

 private:
  bool esvo2() const { return o_.method == MappingMethod::kEsvo2; }
  void CheckInput(const MappingInput& in, const char* what) const;
  template <typename F>
  void ParallelFor(std::size_t n, F&& fn) {
    if (pool_ != nullptr) {
      pool_->ParallelFor(n, std::forward<F>(fn));
    } else {
      for (std::size_t i = 0; i < n; ++i) fn(i);
    }
  }
  /// ESVO: newest events of the window with their virtual-view poses (set->T_world_cam).
  void SelectEsvo(const MappingInput& in, std::vector<MappingEvent>* events, std::vector<int>* pose,
                  PointSet* set) const;
  /// ESVO2: contour points of the AA frame split into the static set (`events`) and the
  /// near-horizontal-edge set (`temporal`); false if fewer than min_step_points were sampled.
  bool SelectEsvo2(const MappingInput& in, std::vector<MappingEvent>* events, std::vector<MappingEvent>* temporal) const;
  /// ESVO2 temporal stereo of the near-horizontal-edge points against the newest past AA map
  /// far enough away; the point sets form their own fusion window, fused after regularisation.
  void TemporalStereo(const MappingInput& in, const std::vector<MappingEvent>& points, MappingResult* res);
  void RememberObservation(const MappingInput& in);
  std::vector<MappingEvent> ContourSample(const MappingInput& in) const;
  void BuildFrame(const SE3& T_world_obs, MappingResult* res);
  bool WindowFull() const;
  void Publish(const MappingInput& in);

  MappingOptions o_;
  RectifiedCamera cam_;
  const RectificationMaps& left_maps_;
  ThreadPool* pool_;
  StageTimer* timer_;
  BlockMatcher matcher_;
  DepthProblemParams dp_;
  std::deque<PointSet> window_;
  DepthMap map_;
  ReferenceMap ref_;
  bool has_ref_ = false;
  bool initialized_ = false;
  cv::Mat bm_left_, bm_right_;
  struct PastObservation {
    int64_t t_ns;
    SE3 T_world;
    cv::Mat aa;  ///< rectified AA map
  };
  std::deque<PastObservation> history_;  ///< esvo2 temporal stereo: the last second of observations
  std::deque<PointSet> window_ln_;       ///< temporal point sets
};

BlockMatchingParams MakeBmParams(const MappingOptions& o, const RectifiedCamera& cam) {
  BlockMatchingParams p;
  p.patch_width = o.patch_width;
  p.patch_height = o.patch_height;
  // ESVO: [max(floor(f b rho_min), BM_min), min(ceil(f b rho_max), BM_max)], f = (fx + fy) / 2.
  p.min_disparity = std::max(static_cast<int>(std::floor(cam.fb * o.inv_depth_min)), o.bm_min_disparity);
  p.max_disparity = std::min(static_cast<int>(std::ceil(cam.fb * o.inv_depth_max)), o.bm_max_disparity);
  p.step = o.bm_step;
  p.threshold = o.bm_zncc_threshold;
  p.uniqueness = o.bm_uniqueness;
  p.lr_tolerance = o.bm_lr_tolerance;
  TSB_ENSURE(p.max_disparity >= p.min_disparity && p.max_disparity >= 1, ConfigError,
             "mapping: empty disparity range [{}, {}] (f b = {:.3f} px m, inv_depth [{}, {}], bm disparity [{}, {}])",
             p.min_disparity, p.max_disparity, cam.fb, o.inv_depth_min, o.inv_depth_max, o.bm_min_disparity,
             o.bm_max_disparity);
  return p;
}

DepthProblemParams MakeDpParams(const MappingOptions& o) {
  DepthProblemParams p;
  p.patch_width = o.patch_width;
  p.patch_height = o.patch_height;
  if (o.method == MappingMethod::kEsvo2) {
    // ESVO2 DepthProblemSolver: the residual patch is halved, rounded up to odd (15x7 -> 9x5).
    p.patch_width = (p.patch_width + 1) / 2;
    p.patch_height = (p.patch_height + 1) / 2;
    if (p.patch_width % 2 == 0) ++p.patch_width;
    if (p.patch_height % 2 == 0) ++p.patch_height;
  }
  p.nu = o.tdist_nu;
  p.scale = o.tdist_scale;
  return p;
}

StereoMapper::StereoMapper(const MappingOptions& options, const StereoRig& rig, const RectificationMaps& left,
                           ThreadPool* pool, StageTimer* timer)
    : o_(options),
      cam_(RectifiedCamera::FromRig(rig)),
      left_maps_(left),
      pool_(pool),
      timer_(timer),
      matcher_(MakeBmParams(options, cam_)),
      dp_(MakeDpParams(options)),
      map_(cam_.width, cam_.height) {
  CheckOptions(o_, "mapping");
  // StereoSGBM (minDisparity 0) matches only columns x >= numDisparities: with num_disparities >=
  // the width the initialisation finds no point and the run tracks nothing.
  TSB_ENSURE(o_.sgm.num_disparities < cam_.width, ConfigError,
             "invalid option mapping.sgm.num_disparities = {}: must be smaller than the rectified image width ({} px); "
             "StereoSGBM matches only the columns x >= num_disparities",
             o_.sgm.num_disparities, cam_.width);
  TSB_ENSURE(left_maps_.rect_width == cam_.width && left_maps_.rect_height == cam_.height, DataError,
             "mapping: rectification maps {}x{} do not match the rig's rectified size {}x{}", left_maps_.rect_width,
             left_maps_.rect_height, cam_.width, cam_.height);
}

void StereoMapper::Reset() {
  window_.clear();
  window_ln_.clear();
  history_.clear();
  map_.Clear();
  has_ref_ = false;
  initialized_ = false;
  ref_ = ReferenceMap();
}

void StereoMapper::CheckInput(const MappingInput& in, const char* what) const {
  TSB_ENSURE(in.ts != nullptr && in.left_events != nullptr, InternalError, "Mapper::{}: missing TS or events", what);
  TSB_ENSURE(in.ts->ts_left.type() == CV_8U && in.ts->ts_right.type() == CV_8U &&
                 in.ts->ts_left.cols == cam_.width && in.ts->ts_left.rows == cam_.height &&
                 in.ts->ts_right.size() == in.ts->ts_left.size(),
             InternalError, "Mapper::{}: the TS pair must be CV_8U {}x{}", what, cam_.width, cam_.height);
  TSB_ENSURE(!esvo2() || (in.aa != nullptr && !in.aa->count_raw.empty()), InternalError,
             "Mapper::{}: esvo2 mapping needs the adaptive-accumulation frame", what);
  TSB_ENSURE(!(esvo2() && o_.temporal_stereo) ||
                 (in.aa->binary_rect.type() == CV_8U && in.aa->binary_rect.size() == in.ts->ts_left.size()),
             InternalError, "Mapper::{}: temporal stereo needs the rectified AA map ({}x{} CV_8U)", what, cam_.width,
             cam_.height);
}

std::vector<MappingEvent> StereoMapper::ContourSample(const MappingInput& in) const {
  const uint64_t seed = HashKeys(static_cast<uint64_t>(o_.sampling_seed), static_cast<uint64_t>(in.t_ns));
  if (!o_.aa_sort_recency) {
    return SampleContourPoints(in.aa->count_raw, o_.aa_cells_x, o_.aa_cells_y, o_.aa_process_event_num, seed,
                               left_maps_, in.t_ns);
  }
  // The rectified left TS at each contour pixel: how recently it fired. ESVO2 matches every
  // point at the observation pose (no virtual views), so older contour pixels carry the motion
  // since their events (and TS trails) into the map; aa_sort_recency samples each cell newest
  // first (ESVO's newest-events rule) instead of by count.
  const cv::Mat& count = in.aa->count_raw;
  cv::Mat key = cv::Mat::zeros(count.size(), CV_8U);
  const cv::Mat& ts = in.ts->ts_left;
  for (int y = 0; y < count.rows; ++y) {
    const uint8_t* row = count.ptr<uint8_t>(y);
    uint8_t* k = key.ptr<uint8_t>(y);
    for (int x = 0; x < count.cols; ++x) {
      if (row[x] == 0) continue;
      float xr, yr;
      k[x] = left_maps_.RawToRect(x, y, &xr, &yr) ? ts.at<uint8_t>(static_cast<int>(yr), static_cast<int>(xr))
                                                   : static_cast<uint8_t>(0);
    }
  }
  return SampleContourPoints(count, o_.aa_cells_x, o_.aa_cells_y, o_.aa_process_event_num, seed, left_maps_, in.t_ns,
                             &key);
}

void StereoMapper::SelectEsvo(const MappingInput& in, std::vector<MappingEvent>* events, std::vector<int>* pose,
                              PointSet* set) const {
  const int64_t window_ns = MsToNs(o_.event_window_ms);
  const std::vector<MappingEvent> all = RecentEvents(*in.left_events, in.t_ns, window_ns, o_.max_involved_events);
  std::vector<MappingEvent> chosen;
  if (o_.denoising) {
    chosen = DenoiseEvents(all, all, left_maps_.raw_width, left_maps_.raw_height, o_.process_event_num);
  } else {
    chosen.assign(all.begin(), all.begin() + std::min<std::size_t>(all.size(), o_.process_event_num));
  }
  // Virtual views: the tracked pose sampled every virtual_view_step_ms over the window; each event
  // takes the first sample at or after its time (ESVO st_map_ + lower_bound).
  set->T_world_cam.clear();
  events->clear();
  pose->clear();
  if (!in.pose_at) {
    set->T_world_cam.push_back(in.T_world_obs);
    *events = chosen;
    pose->assign(events->size(), 0);
    return;
  }
  const int64_t step_ns = std::max<int64_t>(1, MsToNs(o_.virtual_view_step_ms));
  const int64_t t0 = in.t_ns - window_ns;
  std::vector<int64_t> stamps;
  for (int64_t t = t0; t <= in.t_ns; t += step_ns) {
    SE3 T;
    if (in.pose_at(t, &T)) {
      stamps.push_back(t);
      set->T_world_cam.push_back(T);
    }
  }
  for (const MappingEvent& e : chosen) {
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), e.t_ns);
    if (it == stamps.end()) continue;  // no pose at or after the event
    events->push_back(e);
    pose->push_back(static_cast<int>(it - stamps.begin()));
  }
}

bool StereoMapper::SelectEsvo2(const MappingInput& in, std::vector<MappingEvent>* events,
                               std::vector<MappingEvent>* temporal) const {
  const std::vector<MappingEvent> sampled = ContourSample(in);
  // The pseudo-events are read newest first (reverse of their insertion order), at most
  // PROCESS_EVENT_NUM; fewer than min_step_points -> no step (ESVO2 dataTransferring).
  std::vector<MappingEvent> close(sampled.rbegin(), sampled.rbegin() + std::min<std::size_t>(sampled.size(), o_.process_event_num));
  if (static_cast<int>(close.size()) < o_.min_step_points) return false;
  std::vector<MappingEvent> static_set;
  SplitByEdgeOrientation(close, in.ts->tracking, o_.eta_select_points, &static_set, temporal);
  if (o_.denoising) {
    *events = DenoiseEvents(close, static_set, left_maps_.raw_width, left_maps_.raw_height, o_.process_event_num);
  } else {
    events->assign(static_set.begin(),
                   static_set.begin() + std::min<std::size_t>(static_set.size(), o_.process_event_num));
  }
  return true;
}

MappingResult StereoMapper::Initialize(const MappingInput& in) {
  CheckInput(in, "Initialize");
  MappingResult res;
  std::vector<MappingEvent> mask;
  {
    ScopedStage s(timer_, "event_selection");
    if (esvo2()) {
      // ESVO2: the sampled contour points of the AA render (oldest first), at most N + 1.
      mask = ContourSample(in);
      if (static_cast<int>(mask.size()) > o_.process_event_num + 1) mask.resize(o_.process_event_num + 1);
    } else {
      // ESVO: the newest <= PROCESS_EVENT_NUM + 1 events of the last mask window.
      mask = RecentEvents(*in.left_events, in.t_ns, MsToNs(o_.sgm.mask_window_ms), o_.process_event_num + 1);
    }
  }
  PointSet set;
  set.t_ns = in.t_ns;
  set.sgm = true;
  set.T_world_cam.push_back(in.T_world_obs);
  {
    ScopedStage s(timer_, "sgm_init");
    cv::Mat disparity;
    ComputeSgmDisparity(in.ts->ts_left, in.ts->ts_right, o_.sgm, &disparity);
    SgmPointParams sp;
    sp.rho_min = o_.inv_depth_min;
    sp.rho_max = o_.inv_depth_max;
    sp.variance = o_.sgm.variance;
    sp.nu = o_.tdist_nu;
    sp.age = o_.age_vis_threshold;
    res.n_sgm = SgmPoints(disparity, mask, cam_, sp, &set);
    res.n_events = static_cast<int>(mask.size());
    if (res.n_sgm < o_.sgm.min_points) return res;
    Reset();
    window_.push_back(std::move(set));
    map_.Clear();
    NaivePropagation(window_.back(), in.T_world_obs, cam_, &map_);
  }
  initialized_ = true;
  if (esvo2() && o_.temporal_stereo) RememberObservation(in);
  res.success = true;
  res.map_size = static_cast<int>(map_.size());
  Publish(in);
  res.published = true;
  return res;
}

bool StereoMapper::WindowFull() const {
  if (o_.fusion_strategy == FusionStrategy::kConstFrames) {
    return static_cast<int>(window_.size()) == o_.max_fusion_frames;
  }
  std::size_t total = 0;
  for (const PointSet& s : window_) total += s.points.size();
  return static_cast<double>(total) > 0.5 * o_.max_fusion_points;
}

void StereoMapper::BuildFrame(const SE3& T_world_obs, MappingResult* res) {
  // Window of point sets (ESVO MappingAtTime).
  if (o_.fusion_strategy == FusionStrategy::kConstPoints) {
    auto total = [this] {
      std::size_t n = 0;
      for (const PointSet& s : window_) n += s.points.size();
      return n;
    };
    while (!window_.empty() && static_cast<double>(total()) > 1.5 * o_.max_fusion_points) window_.pop_front();
  } else {
    while (static_cast<int>(window_.size()) > o_.max_fusion_frames) window_.pop_front();
  }
  // A new frame at the observation pose: sets newest first; large_scale (ESVO2 DSEC) skips 3
  // sets after each fused one.
  map_.Clear();
  int n_fused = 0;
  for (int i = static_cast<int>(window_.size()) - 1; i >= 0; --i) {
    n_fused += FuseSet(window_[i], T_world_obs, cam_, o_.fusion_radius, &map_);
    if (esvo2() && o_.large_scale) {
      for (int k = 0; k < 3 && i > 0; ++k) --i;
    }
  }
  res->n_fused = n_fused;
  bool sgm_in_window = false;
  for (const PointSet& s : window_) sgm_in_window |= s.sgm;
  if (static_cast<int>(window_.size()) >= o_.max_fusion_frames || (o_.clean_after_sgm_leaves && !sgm_in_window)) {
    CleanMap(o_.stdvar_vis_threshold * o_.stdvar_vis_threshold, o_.age_vis_threshold, o_.inv_depth_min,
             o_.inv_depth_max, &map_);
  }
}

MappingResult StereoMapper::Step(const MappingInput& in) {
  TSB_ENSURE(initialized_, InternalError, "Mapper::Step called before a successful Initialize");
  CheckInput(in, "Step");
  MappingResult res;
  PointSet set;
  set.t_ns = in.t_ns;
  std::vector<MappingEvent> events, temporal;
  std::vector<int> pose;
  {
    ScopedStage s(timer_, "event_selection");
    if (esvo2()) {
      if (!SelectEsvo2(in, &events, &temporal)) {
        RememberObservation(in);
        return res;
      }
      set.T_world_cam.push_back(in.T_world_obs);  // ESVO2: no virtual views
      pose.assign(events.size(), 0);
    } else {
      SelectEsvo(in, &events, &pose, &set);
    }
  }
  res.n_events = static_cast<int>(events.size());

  // Block matching (per-event outputs; order-preserving compaction afterwards).
  std::vector<BlockMatch> bm(events.size());
  std::vector<uint8_t> matched(events.size(), 0);
  {
    ScopedStage s(timer_, "block_matching");
    if (o_.smooth_time_surface) {
      cv::GaussianBlur(in.ts->ts_left, bm_left_, cv::Size(5, 5), 0.0);
      cv::GaussianBlur(in.ts->ts_right, bm_right_, cv::Size(5, 5), 0.0);
    } else {
      bm_left_ = in.ts->ts_left;
      bm_right_ = in.ts->ts_right;
    }
    const cv::Mat& mask = left_maps_.valid_mask;
    ParallelFor(events.size(), [&](std::size_t i) {
      const BmStatus st = esvo2() ? matcher_.MatchEsvo2(bm_left_, bm_right_, mask, events[i].xr, events[i].yr, &bm[i])
                                  : matcher_.MatchEsvo(bm_left_, bm_right_, mask, events[i].xr, events[i].yr, &bm[i]);
      matched[i] = st == BmStatus::kMatched;
    });
  }
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (matched[i]) idx.push_back(i);
  }
  res.n_bm_matches = static_cast<int>(idx.size());

  // Inverse depth per match: LM refinement (esvo) or variance-only evaluation (esvo2).
  std::vector<DepthEstimate> est(idx.size());
  std::vector<uint8_t> solved(idx.size(), 0);
  {
    ScopedStage s(timer_, "depth_refinement");
    const SE3 T_obs_world = in.T_world_obs.inverse();
    const double fxb = cam_.fx * cam_.baseline;
    // Per-match problems, batches handed out dynamically (LM cost varies a lot between events).
    auto solve = [&](std::size_t b, std::size_t e, DepthProblem& problem) {
      for (std::size_t k = b; k < e; ++k) {
        const std::size_t i = idx[k];
        const double rho0 = (bm[i].disparity + (esvo2() && o_.bm_subpixel ? bm[i].subpixel : 0.0)) / fxb;
        problem.Set(Vec2(bm[i].x_left, bm[i].y_left), T_obs_world * set.T_world_cam[pose[i]]);
        if (esvo2()) {
          EvaluateInverseDepthVariance(problem, rho0, &est[k]);
          solved[k] = 1;
        } else {
          solved[k] = RefineInverseDepth(problem, rho0, o_.refine_iterations, &est[k]);
        }
      }
    };
    mapping_detail::DynamicBatches(
        pool_, idx.size(), 32, [&](int) { return DepthProblem(dp_, cam_, bm_left_, bm_right_); }, solve);
    // Culling (ESVO pointCulling); the cost threshold uses the full BM patch area in both variants.
    const double var_max = o_.stdvar_vis_threshold * o_.stdvar_vis_threshold;
    const double cost_max = o_.residual_vis_threshold * o_.residual_vis_threshold * o_.patch_width * o_.patch_height;
    set.points.reserve(idx.size());
    for (std::size_t k = 0; k < idx.size(); ++k) {
      if (!solved[k]) continue;
      const DepthEstimate& d = est[k];
      if (!(d.variance <= var_max && d.residual <= cost_max && d.inv_depth >= o_.inv_depth_min &&
            d.inv_depth <= o_.inv_depth_max)) {
        continue;
      }
      const std::size_t i = idx[k];
      DepthPoint p;
      p.x = Vec2(bm[i].x_left, bm[i].y_left);
      p.inv_depth = d.inv_depth;
      p.variance = d.variance;
      p.nu = o_.tdist_nu;
      p.scale2 = d.variance * (o_.tdist_nu - 2.0) / o_.tdist_nu;
      p.residual = d.residual;
      p.age = 0;
      p.p_cam = cam_.Backproject(p.x, p.inv_depth);
      p.pose = pose[i];
      set.points.push_back(p);
    }
  }
  res.n_bm_valid = static_cast<int>(set.points.size());

  {
    ScopedStage s(timer_, "fusion");
    window_.push_back(std::move(set));
    BuildFrame(in.T_world_obs, &res);
  }
  if (o_.regularization) {
    ScopedStage s(timer_, "regularization");
    RegularizationParams rp;
    rp.radius = o_.regularization_radius;
    rp.min_neighbours = o_.regularization_min_neighbours;
    rp.min_close = o_.regularization_min_close;
    rp.update_map = o_.regularization_updates_map;
    RegularizeMap(rp, cam_, pool_, &map_);
  }
  if (esvo2() && o_.temporal_stereo) {
    TemporalStereo(in, temporal, &res);
    RememberObservation(in);
  }
  res.map_size = static_cast<int>(map_.size());
  res.success = true;
  if (WindowFull() || (o_.publish_min_points > 0 && res.map_size >= o_.publish_min_points)) {
    Publish(in);
    res.published = true;
  }
  return res;
}

void StereoMapper::RememberObservation(const MappingInput& in) {
  if (!(esvo2() && o_.temporal_stereo)) return;
  history_.push_back({in.t_ns, in.T_world_obs, in.aa->binary_rect.clone()});
  // ESVO2 searches its TS history (TS_HISTORY_LENGTH 100 at 100 Hz: 1 s).
  while (!history_.empty() && history_.front().t_ns < in.t_ns - 1'000'000'000) history_.pop_front();
}

void StereoMapper::TemporalStereo(const MappingInput& in, const std::vector<MappingEvent>& points,
                                  MappingResult* res) {
  ScopedStage s(timer_, "temporal_stereo");
  // The newest past observation whose camera is more than distance_from_last_frame away.
  const PastObservation* last = nullptr;
  for (auto it = history_.rbegin(); it != history_.rend(); ++it) {
    if ((it->T_world.translation() - in.T_world_obs.translation()).norm() > o_.temporal_min_distance_m) {
      last = &*it;
      break;
    }
  }
  PointSet set;
  set.t_ns = in.t_ns;
  set.T_world_cam.push_back(in.T_world_obs);
  if (last != nullptr && !points.empty()) {
    const SE3 T_last_now = last->T_world.inverse() * in.T_world_obs;
    TemporalStereoParams tp;
    tp.patch_rows = o_.temporal_patch_rows;
    tp.patch_cols = o_.temporal_patch_cols;
    tp.threshold = o_.bm_zncc_threshold;
    std::vector<TemporalMatch> m(points.size());
    std::vector<uint8_t> ok(points.size(), 0);
    ParallelFor(points.size(), [&](std::size_t i) {
      ok[i] = MatchTemporal(tp, cam_, bm_left_, last->aa, left_maps_.valid_mask, T_last_now,
                            Vec2(points[i].xr, points[i].yr), &m[i]) == BmStatus::kMatched;
    });
    // Variance of the temporal problem: current AA against the past AA through T_last_now
    // (ESVO2's dpSolver_ln_; its T_last_now is uninitialised there, we pass the real one).
    Mat34 P2;
    P2.leftCols<3>() = cam_.P_left.leftCols<3>() * T_last_now.linear();
    P2.col(3) = cam_.P_left.leftCols<3>() * T_last_now.translation();
    const double var_max = o_.stdvar_vis_threshold_ln * o_.stdvar_vis_threshold_ln;
    const double cost_max =
        o_.residual_vis_threshold_ln * o_.residual_vis_threshold_ln * o_.patch_width * o_.patch_height;
    DepthProblem problem(dp_, cam_, in.aa->binary_rect, last->aa);
    problem.SetSecondView(P2);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (!ok[i]) continue;
      ++res->n_bm_matches;
      const Vec2 x(points[i].xr, points[i].yr);
      DepthEstimate e;
      problem.Set(x, SE3::Identity());
      EvaluateInverseDepthVariance(problem, 1.0 / m[i].depth, &e);
      // ESVO2 culls temporal points only in large_scale mode.
      if (o_.large_scale && !(e.variance <= var_max && e.residual <= cost_max && e.inv_depth >= o_.inv_depth_min &&
                              e.inv_depth <= o_.inv_depth_max)) {
        continue;
      }
      DepthPoint p;
      p.x = x;
      p.inv_depth = e.inv_depth;
      p.variance = e.variance;
      p.nu = o_.tdist_nu;
      p.scale2 = e.variance * (o_.tdist_nu - 2.0) / o_.tdist_nu;
      p.residual = e.residual;
      p.p_cam = cam_.Backproject(x, e.inv_depth);
      set.points.push_back(p);
    }
  }
  res->n_bm_valid += static_cast<int>(set.points.size());
  // ESVO2 keeps this window only in CONST_FRAMES mode (so rpg/upenn never fuse temporal points);
  // we keep it in both modes, bounded by max_fusion_frames_ln sets.
  window_ln_.push_back(std::move(set));
  while (static_cast<int>(window_ln_.size()) > o_.max_fusion_frames_ln) window_ln_.pop_front();
  for (auto it = window_ln_.rbegin(); it != window_ln_.rend(); ++it) {
    res->n_fused += FuseSet(*it, in.T_world_obs, cam_, o_.fusion_radius, &map_);
  }
}

void StereoMapper::Publish(const MappingInput& in) {
  ref_.t_ns = in.t_ns;
  ref_.T_world_ref = in.T_world_obs;
  ref_.points_ref.clear();
  ref_.inv_depth_variance.clear();
  ref_.age.clear();
  ref_.points_ref.reserve(map_.size());
  ref_.inv_depth_variance.reserve(map_.size());
  // ESVO publishes p_cam of every element of the depth frame.
  for (const DepthPoint& p : map_.points()) {
    ref_.points_ref.push_back(p.p_cam);
    ref_.inv_depth_variance.push_back(static_cast<float>(p.variance));
    ref_.age.push_back(p.age);
  }
  has_ref_ = true;
}

}  // namespace

std::unique_ptr<Mapper> Mapper::Create(const MappingOptions& options, const StereoRig& rig,
                                       const RectificationMaps& left, const RectificationMaps& right,
                                       ThreadPool* pool, StageTimer* timer) {
  (void)right;  // the right camera enters through the rig's P_right and the right TS
  return std::make_unique<StereoMapper>(options, rig, left, pool, timer);
}

}  // namespace the_sean
