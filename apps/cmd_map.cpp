// the_sean_bench map: mapping only, fed with ground-truth poses (ESVO's MVStereo harness), every
// published depth frame scored against the digital twin's exact rectified left depth.
//
// Schedule: decision ticks every scheduler.tick_ms from the start; mapping every
// trigger.fixed.map_every_ticks ticks (as the fixed-rate ESVO / ESVO2 pipelines). At a mapping
// tick the TS pair (and, for esvo2, the adaptive accumulation of the last tick's left events) is
// rendered at t; Initialize runs until it succeeds (world = the ground-truth world), then Step
// with T_world_obs = GT(t) and the per-event virtual views from the GT trajectory.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "the_sean/eval/depth_eval.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/pipeline/presets.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/interrupt.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/time.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean::apps {

namespace {

/// Diagnostics: one row per scored point of a published map (same lookup as ScoreDepthPoints).
void AppendPointsCsv(const ReferenceMap& ref, const cv::Mat& depth, const Mat34& P_left, std::string* csv) {
  for (std::size_t i = 0; i < ref.points_ref.size(); ++i) {
    const std::vector<Vec3> one{ref.points_ref[i]};
    const DepthPointErrors e = ScoreDepthPoints(one, depth, P_left, 2);
    if (e.rel_err.empty()) continue;
    const Vec3& p = ref.points_ref[i];
    const Vec3 h = P_left.leftCols<3>() * p + P_left.col(3);
    *csv += fmt::format("{},{:.2f},{:.2f},{:.4f},{:.4f},{:.5f},{},{:.5f},{}\n", FormatStampSec(ref.t_ns), h.x() / h.z(),
                        h.y() / h.z(), p.z(), e.z_gt[0], e.rel_err[0], e.near_edge[0],
                        i < ref.inv_depth_variance.size() ? std::sqrt(ref.inv_depth_variance[i]) : 0.0f,
                        i < ref.age.size() ? ref.age[i] : -1);
  }
}

}  // namespace

CommandFn AddMapCommand(CLI::App& app) {
  struct Args {
    std::string seq, poses, method = "esvo", out, twin, calib, format = "auto", points_csv;
    std::vector<std::string> configs, sets;
    double t_start = 0.0, t_end = std::numeric_limits<double>::quiet_NaN();
    int threads = 1;
    bool quiet = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand(
      "map", "mapping only, with ground-truth poses, every published depth frame scored against the twin's depth");
  sub->add_option("sequence", a->seq, "twin recording: DSEC folder, MVSEC *_data.hdf5 (or its folder), RPG folder")
      ->required();
  sub->add_option("--poses", a->poses,
                  "ground-truth poses, TUM T_world_left (raw left camera); 'twin' = the twin's exact motion")
      ->required();
  sub->add_option("--method", a->method, "esvo | esvo2")->capture_default_str();
  sub->add_option("--out", a->out, "output directory (depth_eval.csv, summary.json, steps.csv, timing.csv)")
      ->required();
  sub->add_option("--config", a->configs, "YAML overlay(s) of the resolved options (strict keys)");
  sub->add_option("--set", a->sets, "single override key.path=value (e.g. mapping.bm_zncc_threshold=0.2)");
  sub->add_option("--twin", a->twin, "twin folder with twin.yaml (default: the sequence folder)");
  sub->add_option("--calib", a->calib, "calibration override");
  sub->add_option("--format", a->format, "auto|dsec|mvsec|rpg")->capture_default_str();
  sub->add_option("--t-start", a->t_start, "start [s] relative to the first event")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("--t-end", a->t_end, "end [s] relative to the first event (default: last event)")
      ->check(FiniteNumber());
  sub->add_option("--threads", a->threads, "worker threads (results do not depend on it)")->capture_default_str();
  sub->add_option("--points-csv", a->points_csv,
                  "also write every published point (t,u,v,z,z_gt,rel_err,near_edge,sigma,age) to this CSV (diagnostics)");
  sub->add_flag("--quiet", a->quiet, "no progress output");
  return [a]() {
    if (a->quiet) SetLogLevel(LogLevel::kQuiet);
    TSB_ENSURE(a->method == "esvo" || a->method == "esvo2", UsageError, "--method must be esvo or esvo2, got '{}'",
               a->method);
    TSB_ENSURE(a->threads >= 1, UsageError, "--threads must be >= 1, got {}", a->threads);
    OpenOptions open;
    open.format = EnumFromString<DatasetFormat, UsageError>(a->format, DatasetFormatNames(), "--format");
    open.calib = a->calib;
    const Sequence seq = OpenSequence(a->seq, open);
    WarnOnPoorRectification(seq.rect_left, seq.rect_right, seq.calib_source);
    const std::string twin_dir = a->twin.empty() ? TwinDirOf(a->seq) : a->twin;
    TSB_ENSURE(FileExists(JoinPath(twin_dir, "twin.yaml")), UsageError,
               "map scores against a digital twin's exact depth: no twin.yaml in {} (use --twin)", twin_dir);
    const auto twin = std::make_shared<const TwinGroundTruth>(LoadTwinGroundTruth(twin_dir));
    const ResolvedConfig cfg = ResolveRunOptions(a->method, DatasetFamily(seq.format), a->configs, a->sets);
    const RunOptions& o = cfg.options;

    const GtPoseFn pose_at =
        a->poses == "twin" ? TwinRectLeftPoses(twin) : TrajectoryRectLeftPoses(ReadTum(a->poses), seq.rig);

    std::unique_ptr<StereoEventSource> src = seq.OpenEvents();
    const int64_t t_first = std::max(src->left_info().t_begin_ns, src->right_info().t_begin_ns);
    const int64_t t_last = std::min(src->left_info().t_end_ns, src->right_info().t_end_ns);
    const int64_t t0 = t_first + SecToNs(a->t_start);
    const int64_t t1 = a->t_end == a->t_end ? std::min(t_last, t_first + SecToNs(a->t_end)) : t_last;
    TSB_ENSURE(t1 > t0, UsageError, "empty time window [{}, {}] s", a->t_start, NsToSec(t1 - t_first));
    // The TS needs the history of several decay times before the first tick.
    src->SeekTo(std::max(t_first, t0 - MsToNs(200.0)));

    ThreadPool pool(a->threads);
    StageTimer timer;
    const RectificationMaps& lm = seq.rect_left;
    const RectificationMaps& rm = seq.rect_right;
    std::unique_ptr<Mapper> mapper = Mapper::Create(o.mapping, seq.rig, lm, rm, &pool, &timer);
    TimeSurfaceBuilder ts_builder(o.time_surface, lm, rm);
    std::unique_ptr<AdaptiveAccumulator> aa;
    if (o.mapping.method == MappingMethod::kEsvo2) aa = std::make_unique<AdaptiveAccumulator>(o.adaptive_accumulation, lm);
    ActiveEventSurface sae_l(lm.raw_width, lm.raw_height), sae_r(rm.raw_width, rm.raw_height);
    EventArray buffer;  // recent rectified left events
    TimeSurfaceFrame frame;
    AdaptiveAccumulationFrame aa_frame;
    DepthEvaluation eval(2, seq.rig.FocalBaseline());
    std::string points_csv = "t,u,v,z,z_gt,rel_err,near_edge,sigma,age\n";
    std::string steps = "t,initialized,success,published,n_sgm,n_events,n_bm_matches,n_bm_valid,n_fused,map_size\n";

    const int64_t tick_ns = MsToNs(o.scheduler.tick_ms);
    const int every = std::max(1, o.trigger.fixed.map_every_ticks);
    const int64_t keep_ns = std::max<int64_t>(MsToNs(o.scheduler.event_buffer_ms), 2 * tick_ns);
    bool initialized = false;
    int n_maps = 0, n_published = 0;
    Progress progress("map");
    StereoEvents chunk;
    for (int64_t k = 0;; ++k) {
      const int64_t t = t0 + k * tick_ns;
      if (t > t1) break;
      ThrowIfInterrupted([] { return std::string("during map"); });
      chunk.clear();
      src->ReadUntil(t + 1, &chunk);  // events with time <= t
      sae_l.Update(chunk.left);
      sae_r.Update(chunk.right);
      buffer.Append(chunk.left, 0, chunk.left.size());
      const std::size_t old = buffer.LowerBound(t - keep_ns);
      if (old > 0) buffer.EraseFront(old);
      if (k % every != 0) continue;
      SE3 T_world_obs;
      if (!pose_at(t, &T_world_obs)) continue;
      {
        ScopedStage s(&timer, "ts_render");
        ts_builder.Build(sae_l, sae_r, t, &frame);
      }
      MappingInput in;
      in.t_ns = t;
      in.ts = &frame;
      in.left_events = &buffer;
      in.T_world_obs = T_world_obs;
      in.pose_at = pose_at;
      if (aa) {
        ScopedStage s(&timer, "aa_render");
        aa->Render(buffer, buffer.LowerBound(t - tick_ns + 1), buffer.LowerBound(t + 1), t, &aa_frame);
        in.aa = &aa_frame;
      }
      MappingResult r;
      {
        ScopedStage s(&timer, initialized ? "mapping" : "initialization");
        r = initialized ? mapper->Step(in) : mapper->Initialize(in);
      }
      if (!initialized && r.success) initialized = true;
      ++n_maps;
      steps += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", FormatStampSec(t), initialized ? 1 : 0, r.success ? 1 : 0,
                           r.published ? 1 : 0, r.n_sgm, r.n_events, r.n_bm_matches, r.n_bm_valid, r.n_fused,
                           r.map_size);
      if (r.published && mapper->reference() != nullptr) {
        const ReferenceMap& ref = *mapper->reference();
        cv::Mat depth;
        {
          ScopedStage s(&timer, "gt_depth");
          twin->RenderRectifiedDepth(ref.t_ns, &depth);
        }
        eval.Add(ref.t_ns, ref.points_ref, depth, seq.rig.P_left);
        if (!a->points_csv.empty()) AppendPointsCsv(ref, depth, seq.rig.P_left, &points_csv);
        ++n_published;
      }
      progress.Update(static_cast<double>(t - t0) / static_cast<double>(t1 - t0),
                      fmt::format("t={:.2f} s  maps {}  published {}", NsToSec(t - t_first), n_maps, n_published));
    }
    progress.Finish(fmt::format("{} mapping calls, {} published maps", n_maps, n_published));

    MakeDirs(a->out);
    WriteFileAtomic(JoinPath(a->out, "config.yaml"),
                    fmt::format("# resolved configuration of: the_sean_bench map, sources applied in order:\n# {}\n"
                                "# sequence: {}  poses: {}  window: [{}, {}] s  threads: {}\n",
                                fmt::join(cfg.sources, ", "), a->seq, a->poses, a->t_start, NsToSec(t1 - t_first), a->threads) +
                        OptionsToYaml(o));
    WriteFileAtomic(JoinPath(a->out, "depth_eval.csv"), eval.Csv());
    const std::string summary = eval.SummaryJson();
    WriteFileAtomic(JoinPath(a->out, "summary.json"), summary);
    WriteFileAtomic(JoinPath(a->out, "steps.csv"), steps);
    WriteFileAtomic(JoinPath(a->out, "timing.csv"), timer.ToCsv());
    if (!a->points_csv.empty()) WriteFileAtomic(a->points_csv, points_csv);

    const DepthErrorStats all = eval.Pooled();
    std::printf("%s mapping on %s with ground-truth poses, %.2f s: %d calls, %zu published depth frames\n",
                a->method.c_str(), seq.name.c_str(), NsToSec(t1 - t0), n_maps, eval.frames().size());
    std::printf("  relative depth error: median %.2f %%  p90 %.2f %%  within 5 %%: %.1f %%  within 10 %%: %.1f %%  "
                "outliers (> 20 %%): %.1f %%\n",
                100.0 * all.median_rel_err, 100.0 * all.p90_rel_err, all.within5_pct, all.within10_pct,
                all.outlier_pct);
    std::printf("  summary: %s", summary.c_str());
    std::printf("  results in %s\n", a->out.c_str());
    return 0;
  };
}

}  // namespace the_sean::apps
