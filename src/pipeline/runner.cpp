#include "the_sean/pipeline/runner.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "the_sean/trigger/policies.hpp"
#include "the_sean/trigger/sean_policy.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/interrupt.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

RunSummary RunPipeline(const Sequence& seq, const RunOptions& options, const RunControl& control) {
  CheckOptions(options);
  RunSummary summary;
  std::unique_ptr<StereoEventSource> source = seq.OpenEvents();
  const StreamInfo& li = source->left_info();
  const StreamInfo& ri = source->right_info();
  TSB_ENSURE(li.num_events > 0 && ri.num_events > 0, DataError, "{}: no events in one of the cameras", seq.path);
  const int64_t t_first = std::max(li.t_begin_ns, ri.t_begin_ns);
  const int64_t t_last = std::min(li.t_end_ns, ri.t_end_ns);
  const int64_t t0 = std::max(t_first, control.t_start_ns);
  const int64_t t1 = std::min(t_last, control.t_end_ns);
  TSB_ENSURE(t1 > t0, UsageError, "empty time window: [{:.3f}, {:.3f}] s does not overlap the events [{:.3f}, {:.3f}] s",
             NsToSec(control.t_start_ns == std::numeric_limits<int64_t>::min() ? t_first : control.t_start_ns),
             NsToSec(control.t_end_ns == std::numeric_limits<int64_t>::max() ? t_last : control.t_end_ns),
             NsToSec(t_first), NsToSec(t_last));
  if (t0 > std::min(li.t_begin_ns, ri.t_begin_ns)) source->SeekTo(t0);

  ThreadPool pool(control.threads);
  Estimator estimator(options, seq.rig, seq.rect_left, seq.rect_right, &pool, &summary.timer, control.seed);
  if (control.oracle_pose) estimator.SetOracle(control.oracle_pose, control.oracle_map_poses, control.oracle_track_init);
  PolicyContext ctx;
  ctx.sensor_width = seq.rig.left.width;
  ctx.sensor_height = seq.rig.left.height;
  ctx.seed = control.seed;
  std::unique_ptr<TriggerPolicy> policy = MakeTriggerPolicy(options.trigger, ctx);
  summary.policy = policy->name();
  const auto* sean = dynamic_cast<const SeanPolicy*>(policy.get());

  const int64_t tick_ns = MsToNs(options.scheduler.tick_ms);
  const int64_t window_ns = MsToNs(options.scheduler.active_window_ms);
  const int64_t wall0 = WallNs();
  Progress progress(fmt::format("run {}", options.method));
  StereoEvents chunk;
  summary.t_begin_ns = t0;
  summary.t_end_ns = t0;
  for (int64_t k = 0;; ++k) {
    const int64_t t = t0 + (k + 1) * tick_ns;
    if (t > t1) break;
    ThrowIfInterrupted([&] { return fmt::format("at {:.2f} of {:.2f} s", NsToSec(t - t0), NsToSec(t1 - t0)); });
    chunk.clear();
    {
      ScopedStage s(&summary.timer, "read_events");
      source->ReadUntil(t, &chunk);
    }
    const int64_t n_tick = static_cast<int64_t>(chunk.left.size() + chunk.right.size());
    summary.events += n_tick;
    {
      ScopedStage s(&summary.timer, "event_update");
      estimator.AddEvents(chunk);
    }
    const EventArray& buf = estimator.left_buffer();
    TickInput in;
    in.t_ns = t;
    in.tick_index = k;
    in.tick_ns = tick_ns;
    in.events = &buf;
    in.end = buf.LowerBound(t);
    in.begin = buf.LowerBound(t - tick_ns);
    in.events_in_tick = n_tick;
    in.n_active_window = static_cast<int64_t>(in.end - buf.LowerBound(t - window_ns));
    in.initialized = estimator.initialized();

    TickRecord rec;
    rec.t_ns = t;
    rec.tick_index = k;
    rec.events = n_tick;
    rec.n_e = in.n_active_window;
    rec.initialized_before = in.initialized;
    {
      ScopedStage s(&summary.timer, "trigger_decide");
      rec.decision = policy->Decide(in);
    }
    if (sean != nullptr) {
      // The SEAN training steps run inside Decide (they need the transition that this tick's
      // state completes): a sub-stage of trigger_decide, one sample per step.
      for (int64_t ns : sean->last_train_ns()) summary.timer.Add("sean_train", ns);
    }
    rec.estimator = estimator.Tick(t, rec.decision.map, rec.decision.track);
    {
      ScopedStage s(&summary.timer, "trigger_observe");
      rec.learning = policy->Observe(in, rec.decision, rec.estimator.outcome);
    }
    ++summary.decisions;
    summary.tracks += rec.estimator.outcome.tracked ? 1 : 0;
    summary.maps += rec.estimator.outcome.mapped ? 1 : 0;
    summary.forced_tracks += rec.estimator.forced_track ? 1 : 0;
    summary.init_attempts += rec.estimator.outcome.initializing ? 1 : 0;
    summary.t_end_ns = t;
    if (control.on_tick) control.on_tick(rec);
    if (control.on_map && rec.estimator.reference_changed && estimator.reference_map() != nullptr) {
      const ReferenceMap& map = *estimator.reference_map();
      control.on_map(map, estimator.time_surface_at(map.t_ns));
    }
    if (control.progress) {
      const double seq_s = NsToSec(t - t0);
      const double wall_s = (WallNs() - wall0) * 1e-9;
      progress.Update(static_cast<double>(t - t0) / static_cast<double>(t1 - t0),
                      fmt::format("t={:.2f} s  {:.2f} Mev/s  RTF {:.2f}  tracks {} maps {} reinits {}", seq_s,
                                  summary.events / std::max(wall_s, 1e-9) * 1e-6, seq_s / std::max(wall_s, 1e-9),
                                  summary.tracks, summary.maps, estimator.reinitializations()));
    }
  }
  summary.wall_s = (WallNs() - wall0) * 1e-9;
  summary.reinits = estimator.reinitializations();
  summary.trajectory_rect = estimator.trajectory();
  summary.ops = estimator.ops();
  if (sean != nullptr) {
    const SeanCostTotals& c = sean->cost();
    summary.ops.sean_forward.calls = c.decisions;
    summary.ops.sean_forward.ops = c.forward_ops;
    summary.ops.sean_backprop.calls = c.train_steps;
    summary.ops.sean_backprop.ops = c.train_ops;
  }
  // T_world_left = T_world_rectleft * T_rectleft_left.
  summary.trajectory_left = summary.trajectory_rect.RightMultiplied(seq.rig.T_left_rectleft().inverse());
  if (control.progress) {
    progress.Finish(fmt::format("{} ticks, {} tracks, {} maps, {} reinits, {:.1f} s sequence in {:.1f} s wall",
                                summary.decisions, summary.tracks, summary.maps, summary.reinits,
                                NsToSec(summary.t_end_ns - summary.t_begin_ns), summary.wall_s));
  }
  return summary;
}

}  // namespace the_sean
