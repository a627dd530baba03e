#include "the_sean/pipeline/estimator.hpp"

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

Estimator::Estimator(const RunOptions& options, const StereoRig& rig, const RectificationMaps& left,
                     const RectificationMaps& right, ThreadPool* pool, StageTimer* timer, uint64_t seed)
    : options_(options),
      rig_(rig),
      left_maps_(left),
      right_maps_(right),
      timer_(timer),
      sae_left_(rig.left.width, rig.left.height),
      sae_right_(rig.right.width, rig.right.height),
      ts_builder_(options.time_surface, left, right) {
  if (options_.use_adaptive_accumulation) {
    aa_ = std::make_unique<AdaptiveAccumulator>(options_.adaptive_accumulation, left);
  }
  mapper_ = Mapper::Create(options_.mapping, rig_, left_maps_, right_maps_, pool, timer_);
  tracker_ = std::make_unique<Tracker>(options_.tracking, rig_, left_maps_.valid_mask, seed);
}

Estimator::~Estimator() = default;

void Estimator::AddEvents(const StereoEvents& events) {
  sae_left_.Update(events.left);
  sae_right_.Update(events.right);
  left_buffer_.Append(events.left, 0, events.left.size());
  // Keep the last event_buffer_ms of left events.
  if (!left_buffer_.empty()) {
    const int64_t keep_from = left_buffer_.t_ns.back() - MsToNs(options_.scheduler.event_buffer_ms);
    const std::size_t drop = left_buffer_.LowerBound(keep_from);
    if (drop > 0 && drop * 2 > left_buffer_.size()) left_buffer_.EraseFront(drop);
  }
}

const TimeSurfaceFrame& Estimator::LeftFrame(int64_t t_ns) {
  if (frame_t_ns_ != t_ns) {
    ScopedStage s(timer_, "ts_render");
    ts_builder_.BuildLeft(sae_left_, t_ns, &frame_);
    ops_.ts.Add(TimeSurfaceOps(options_.time_surface, sae_left_.width(), sae_left_.height(), left_maps_.rect_width,
                               left_maps_.rect_height, false));
    frame_t_ns_ = t_ns;
    frame_has_right_ = false;
  }
  return frame_;
}

const TimeSurfaceFrame& Estimator::StereoFrame(int64_t t_ns) {
  if (frame_t_ns_ != t_ns || !frame_has_right_) {
    ScopedStage s(timer_, "ts_render");
    ts_builder_.Build(sae_left_, sae_right_, t_ns, &frame_);
    ops_.ts.Add(TimeSurfaceOps(options_.time_surface, sae_left_.width(), sae_left_.height(), left_maps_.rect_width,
                               left_maps_.rect_height, true));
    frame_t_ns_ = t_ns;
    frame_has_right_ = true;
  }
  return frame_;
}

void Estimator::SetOracle(PoseFn pose, bool map_poses, bool track_init) {
  oracle_ = std::move(pose);
  oracle_map_poses_ = map_poses && oracle_ != nullptr;
  oracle_track_init_ = track_init && oracle_ != nullptr;
}

bool Estimator::OraclePose(int64_t t_ns, SE3* T_world_rectleft) const {
  SE3 T_gtworld_rectleft;
  if (!oracle_aligned_ || !oracle_(t_ns, &T_gtworld_rectleft)) return false;
  *T_world_rectleft = T_world_gtworld_ * T_gtworld_rectleft;
  return true;
}

bool Estimator::PoseAt(int64_t t_ns, SE3* T) const {
  if (trajectory_.empty()) return false;
  if (t_ns >= trajectory_.t_end_ns()) {
    *T = trajectory_.poses().back();
    return true;
  }
  if (t_ns <= trajectory_.t_begin_ns()) {
    *T = trajectory_.poses().front();
    return true;
  }
  return trajectory_.Interpolate(t_ns, T);
}

MappingInput Estimator::MakeMappingInput(int64_t t_ns, const SE3& T_world_obs) {
  MappingInput in;
  in.t_ns = t_ns;
  in.ts = &StereoFrame(t_ns);
  in.left_events = &left_buffer_;
  in.T_world_obs = T_world_obs;
  if (aa_) {
    ScopedStage s(timer_, "aa_render");
    // ESVO2 renders AA at every 10 ms tick from the events since its previous render; the map
    // step uses the latest render, i.e. the events of the last tick interval.
    const int64_t tick_ns = MsToNs(options_.scheduler.tick_ms);
    const std::size_t b = left_buffer_.LowerBound(t_ns - tick_ns);
    const std::size_t e = left_buffer_.LowerBound(t_ns);
    aa_->Render(left_buffer_, b, e, t_ns, &aa_frame_);
    ops_.aa.Add(AdaptiveAccumulationOps(static_cast<int64_t>(e - b), aa_frame_.accumulated, left_maps_.rect_width,
                                        left_maps_.rect_height));
    in.aa = &aa_frame_;
  }
  if (initialized_) {
    if (oracle_map_poses_ && oracle_aligned_) {
      in.pose_at = [this](int64_t t, SE3* T) { return OraclePose(t, T); };
    } else {
      in.pose_at = [this](int64_t t, SE3* T) { return PoseAt(t, T); };
    }
  }
  return in;
}

TrackingResult Estimator::RunTracking(int64_t t_ns) {
  const TimeSurfaceFrame& f = LeftFrame(t_ns);
  SE3 T_init = PredictInitialPose(options_.tracking.motion_prior, T_world_prev_, t_prev_ns_, T_world_cur_, t_cur_ns_,
                                  t_ns, MsToNs(options_.tracking.prior_max_extrapolation_ms));
  if (oracle_track_init_) OraclePose(t_ns, &T_init);
  TrackingResult r;
  {
    ScopedStage st(timer_, "tracking");
    r = tracker_->Track(f.tracking, t_ns, T_init);
  }
  ops_.tracking.Add(TrackingOps(options_.tracking, r));
  return r;
}

void Estimator::Lose(int64_t t_ns, EstimatorTick* tick) {
  initialized_ = false;
  mapper_->Reset();
  ++reinits_;
  tick->reinitialized = true;
  tick->outcome.lost = true;
  T_world_anchor_ = options_.scheduler.reinit_keep_pose ? T_world_cur_ : SE3::Identity();
  t_prev_ns_ = t_cur_ns_;  // no previous pose: the next tracking starts from the anchor
}

EstimatorTick Estimator::Tick(int64_t t_ns, bool map, bool track) {
  EstimatorTick tick;
  if (!initialized_) {
    if (map) {
      tick.outcome.initializing = true;
      tick.outcome.mapped = true;
      MappingInput in = MakeMappingInput(t_ns, T_world_anchor_);
      {
        ScopedStage s(timer_, "initialization");
        tick.mapping = mapper_->Initialize(in);
      }
      ops_.mapping.Add(MappingOps(options_.mapping, tick.mapping, true, left_maps_.rect_width, left_maps_.rect_height,
                                  rig_.FocalBaseline()));
      tick.outcome.n_sgm = tick.mapping.n_sgm;
      tick.outcome.init_success = tick.mapping.success;
      const ReferenceMap* ref = mapper_->reference();
      if (tick.mapping.success && ref != nullptr &&
          static_cast<int>(ref->points_ref.size()) >= options_.scheduler.min_map_points) {
        initialized_ = true;
        T_world_cur_ = T_world_anchor_;
        SE3 T_gtworld_init;
        oracle_aligned_ = oracle_ != nullptr && oracle_(t_ns, &T_gtworld_init);
        if (oracle_aligned_) T_world_gtworld_ = T_world_anchor_ * T_gtworld_init.inverse();
        t_cur_ns_ = t_prev_ns_ = t_ns;
        tracker_->SetReference(*ref);
        tick.reference_changed = true;
        if (trajectory_.empty() || t_ns > trajectory_.t_end_ns()) trajectory_.Push(t_ns, T_world_cur_);
      } else if (tick.mapping.success) {
        tick.outcome.init_success = false;
        mapper_->Reset();
      }
    }
    tick.initialized_after = initialized_;
    tick.map_size = mapper_->reference() != nullptr ? static_cast<int>(mapper_->reference()->points_ref.size()) : 0;
    return tick;
  }

  const bool need_track = track || (map && options_.scheduler.map_without_track == MapPose::kTrack);
  // A tick that tracks and maps renders the stereo pair once: tracking uses its left TS (the same
  // image BuildLeft gives), instead of a left render for tracking and a second left + right render
  // for mapping.
  if (need_track && map) StereoFrame(t_ns);
  if (need_track) {
    tick.forced_track = !track;
    tick.outcome.tracked = true;
    tick.tracking = RunTracking(t_ns);
    tick.outcome.i_track = tick.tracking.i_track;
    tick.outcome.track_ok = tick.tracking.ok;
    if (!tick.tracking.ok) {
      Lose(t_ns, &tick);
      tick.initialized_after = false;
      return tick;
    }
    T_world_prev_ = T_world_cur_;
    t_prev_ns_ = t_cur_ns_;
    T_world_cur_ = tick.tracking.T_world_cur;
    t_cur_ns_ = t_ns;
    if (t_ns > trajectory_.t_end_ns()) trajectory_.Push(t_ns, T_world_cur_);
  }

  if (map) {
    tick.outcome.mapped = true;
    SE3 T_world_obs = T_world_cur_;
    if (oracle_map_poses_) OraclePose(t_ns, &T_world_obs);
    MappingInput in = MakeMappingInput(t_ns, T_world_obs);
    {
      ScopedStage s(timer_, "mapping");
      tick.mapping = mapper_->Step(in);
    }
    ops_.mapping.Add(MappingOps(options_.mapping, tick.mapping, false, left_maps_.rect_width, left_maps_.rect_height,
                                rig_.FocalBaseline()));
    tick.outcome.n_bm = tick.mapping.n_bm_valid;
    if (tick.mapping.published && mapper_->reference() != nullptr) {
      const ReferenceMap& ref = *mapper_->reference();
      if (static_cast<int>(ref.points_ref.size()) < options_.scheduler.min_map_points) {
        Lose(t_ns, &tick);
        tick.initialized_after = false;
        return tick;
      }
      tracker_->SetReference(ref);
      tick.reference_changed = true;
    }
  }
  tick.initialized_after = initialized_;
  tick.map_size = mapper_->reference() != nullptr ? static_cast<int>(mapper_->reference()->points_ref.size()) : 0;
  return tick;
}

}  // namespace the_sean
