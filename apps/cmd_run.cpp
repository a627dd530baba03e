// the_sean_bench run: stereo event VO on one sequence with a method preset; writes trajectory,
// metrics, per-tick decisions, timings and the resolved config into --out.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <limits>
#include <memory>

#include "commands.hpp"
#include "the_sean/eval/map_export.hpp"
#include "the_sean/eval/run_report.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/pipeline/presets.hpp"
#include "the_sean/pipeline/runner.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::apps {

CommandFn AddRunCommand(CLI::App& app) {
  struct Args {
    std::string seq, method = "esvo", out, gt, calib, format = "auto", sequence_config, data_root, sean;
    std::string oracle = "none";
    std::vector<std::string> configs, sets;
    double t_start = std::numeric_limits<double>::quiet_NaN(), t_end = std::numeric_limits<double>::quiet_NaN();
    double duration = std::numeric_limits<double>::quiet_NaN();
    uint64_t seed = 0;
    int threads = 1;
    bool quiet = false;
    bool save_maps = false;
    bool print_config = false;
    int maps_every = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("run", "run stereo event VO on a sequence (DSEC, MVSEC, RPG text or a twin)");
  sub->add_option("sequence", a->seq, "recording: DSEC folder, MVSEC *_data.hdf5 (or its folder), RPG text folder");
  sub->add_option("--method", a->method,
                  "esvo | esvo2 | ts-the-sean | aa-the-sean | ts-event-count | aa-event-count")
      ->capture_default_str();
  sub->add_option("--out", a->out, "output directory (required unless --print-config)");
  sub->add_option("--config", a->configs, "YAML overlay(s) of the resolved options (strict keys)");
  sub->add_option("--set", a->sets, "single override key.path=value (e.g. mapping.bm_zncc_threshold=0.2)");
  sub->add_option("--sean", a->sean, "which decisions SEAN takes: both|map|track|none (ablation, Table III)")
      ->check(CLI::IsMember({"both", "map", "track", "none"}));
  sub->add_option("--gt", a->gt, "ground truth TUM file (T_world_left); default: the dataset's or twin's own");
  sub->add_option("--calib", a->calib, "calibration override (cam_to_cam.yaml, camchain yaml, or folder with left/right.yaml)");
  sub->add_option("--format", a->format, "auto|dsec|mvsec|rpg")->capture_default_str();
  sub->add_option("--t-start", a->t_start, "start [s] relative to the first event (default: first event)")
      ->check(FiniteNumber());
  sub->add_option("--t-end", a->t_end, "end [s] relative to the first event (default: last event)")
      ->check(FiniteNumber());
  sub->add_option("--duration", a->duration, "process at most this many seconds from the start of the window [s]")
      ->check(FiniteNumber());
  sub->add_option("--sequence-config", a->sequence_config,
                  "configs/sequences entry (name or file): path, window and GT under --data-root");
  sub->add_option("--data-root", a->data_root, "root folder of the datasets for --sequence-config");
  sub->add_option("--seed", a->seed, "seed of every random choice (sampling, exploration)")
      ->check(SeedValidator())
      ->capture_default_str();
  sub->add_option("--threads", a->threads, "worker threads (results do not depend on it)")->capture_default_str();
  sub->add_flag("--quiet", a->quiet, "no progress output");
  sub->add_flag("--print-config", a->print_config,
                "print the resolved configuration (the config.yaml a run would write, with its sources) and exit "
                "without running");
  sub->add_flag("--save-maps", a->save_maps,
                "write each new tracking reference map as a PLY point cloud (world frame) and a PNG of its inverse depth over the time surface to OUT/maps/, indexed by maps.csv");
  sub->add_option("--maps-every", a->maps_every, "with --save-maps: write every N-th map only (1 = all)")
      ->capture_default_str();
  sub->add_option("--oracle", a->oracle,
                  "diagnostic: ground-truth poses (the twin's exact motion, else --gt) for mapping (map-poses), as "
                  "every tracking solve's start (track-init), or both; isolates tracking from map errors")
      ->check(CLI::IsMember({"none", "map-poses", "track-init", "both"}))
      ->capture_default_str();
  return [a]() {
    if (a->quiet) SetLogLevel(LogLevel::kQuiet);
    TSB_ENSURE(a->threads >= 1, UsageError, "--threads must be >= 1, got {}", a->threads);
    TSB_ENSURE(a->maps_every >= 1, UsageError, "--maps-every must be >= 1, got {}", a->maps_every);
    TSB_ENSURE(a->print_config || !a->out.empty(), UsageError, "--out is required (or --print-config)");
    OpenOptions open;
    open.format = EnumFromString<DatasetFormat, UsageError>(a->format, DatasetFormatNames(), "--format");
    open.calib = a->calib;
    open.gt = a->gt;
    std::string seq_path = a->seq;
    std::string seq_name;
    std::optional<SequenceConfig> sc;
    if (!a->sequence_config.empty()) {
      sc = LoadSequenceConfig(a->sequence_config);
      TSB_ENSURE(!a->data_root.empty(), UsageError, "--sequence-config needs --data-root");
      TSB_ENSURE(a->seq.empty(), UsageError, "give either a sequence path or --sequence-config, not both");
      seq_path = JoinPath(a->data_root, sc->path);
      if (open.gt.empty() && !sc->gt.empty()) open.gt = JoinPath(a->data_root, sc->gt);
      if (open.calib.empty() && !sc->calib.empty()) open.calib = JoinPath(a->data_root, sc->calib);
      seq_name = sc->name;
    }
    TSB_ENSURE(!seq_path.empty(), UsageError, "no sequence given (positional argument or --sequence-config)");
    const Sequence seq = OpenSequence(seq_path, open);
    if (seq_name.empty()) seq_name = seq.name;
    WarnOnPoorRectification(seq.rect_left, seq.rect_right, seq.calib_source);

    std::vector<std::string> sets = a->sets;
    if (!a->sean.empty()) sets.insert(sets.begin(), "trigger.sean_scope=" + a->sean);
    const ResolvedConfig cfg = ResolveRunOptions(a->method, DatasetFamily(seq.format), a->configs, sets);
    TSB_ENSURE(a->sean.empty() || cfg.options.trigger.policy == PolicyKind::kSean, UsageError,
               "--sean {} has no effect: method '{}' uses the trigger policy '{}'; --sean needs a SEAN method "
               "(ts-the-sean, aa-the-sean) or trigger.policy=sean",
               a->sean, a->method, EnumToString(cfg.options.trigger.policy, PolicyKindNames()));

    RunControl control;
    control.threads = a->threads;
    control.seed = a->seed;
    control.progress = !a->quiet;
    std::unique_ptr<StereoEventSource> probe = seq.OpenEvents();
    const int64_t t_first = std::max(probe->left_info().t_begin_ns, probe->right_info().t_begin_ns);
    probe.reset();
    if (sc && (sc->window_start_s != 0.0 || sc->window_end_s != 0.0)) {
      int64_t base = 0;
      if (!sc->window_absolute) {
        TSB_ENSURE(seq.gt.has_value(), DataError, "{}: window relative to the GT start needs ground truth", sc->name);
        base = seq.gt->t_begin_ns();
      }
      control.t_start_ns = base + SecToNs(sc->window_start_s);
      if (sc->window_end_s != 0.0) control.t_end_ns = base + SecToNs(sc->window_end_s);
    }
    if (a->t_start == a->t_start) control.t_start_ns = t_first + SecToNs(a->t_start);
    if (a->t_end == a->t_end) control.t_end_ns = t_first + SecToNs(a->t_end);
    if (a->duration == a->duration) {
      TSB_ENSURE(a->duration > 0.0, UsageError, "--duration must be > 0, got {}", a->duration);
      const int64_t begin = control.t_start_ns == std::numeric_limits<int64_t>::min() ? t_first : control.t_start_ns;
      control.t_end_ns = std::min(control.t_end_ns, begin + SecToNs(a->duration));
    }

    if (a->oracle != "none") {
      control.oracle_map_poses = a->oracle == "map-poses" || a->oracle == "both";
      control.oracle_track_init = a->oracle == "track-init" || a->oracle == "both";
      const std::string twin_dir = TwinDirOf(seq_path);
      if (!twin_dir.empty() && FileExists(JoinPath(twin_dir, "twin.yaml"))) {
        control.oracle_pose = TwinRectLeftPoses(std::make_shared<const TwinGroundTruth>(LoadTwinGroundTruth(twin_dir)));
      } else {
        TSB_ENSURE(seq.gt.has_value(), UsageError, "--oracle {} needs ground truth (--gt) or a digital twin", a->oracle);
        control.oracle_pose = TrajectoryRectLeftPoses(*seq.gt, seq.rig);
      }
    }

    const std::string config_yaml =
        fmt::format("# resolved configuration of: the_sean_bench run, sources applied in order:\n# {}\n"
                    "# sequence: {}  seed: {}  threads: {}{}\n",
                    fmt::join(cfg.sources, ", "), seq_path, a->seed, a->threads,
                    a->oracle == "none" ? "" : "  oracle: " + a->oracle) +
        OptionsToYaml(cfg.options);
    if (a->print_config) {
      std::fputs(config_yaml.c_str(), stdout);
      return 0;
    }
    // Every output is written to a temporary file and renamed into --out only after the run has
    // completed (config.yaml included): a run that fails leaves an earlier run's folder as it was.
    MakeDirs(a->out);
    DecisionsCsvWriter decisions(JoinPath(a->out, "decisions.csv"));
    control.on_tick = [&decisions](const TickRecord& r) { decisions.Write(r); };
    std::unique_ptr<MapExporter> maps;
    if (a->save_maps) {
      maps = std::make_unique<MapExporter>(JoinPath(a->out, "maps"), a->maps_every);
      maps->SetOverlay(seq.rig.P_left, cfg.options.mapping.inv_depth_min, cfg.options.mapping.inv_depth_max);
      control.on_map = [&maps](const ReferenceMap& m, const TimeSurfaceFrame* ts) { maps->Add(m, ts); };
    }
    const RunSummary summary = RunPipeline(seq, cfg.options, control);
    const RunMetrics m = ComputeRunMetrics(seq_name, cfg.options.method, summary, seq.gt, ApeOptions{});

    WriteFileAtomic(JoinPath(a->out, "config.yaml"), config_yaml);
    decisions.Commit();
    if (maps) maps->Commit();
    WriteTum(JoinPath(a->out, "trajectory.txt"), summary.trajectory_left);
    if (seq.gt.has_value()) {
      // The ground truth the APE was computed against, over the processed span (+-1 s), for plots.
      const Trajectory gt_span = seq.gt->Slice(summary.t_begin_ns - kNsPerSec, summary.t_end_ns + kNsPerSec);
      if (!gt_span.empty()) WriteTum(JoinPath(a->out, "groundtruth.txt"), gt_span);
    }
    WriteFileAtomic(JoinPath(a->out, "timing.csv"), summary.timer.ToCsv());
    WriteFileAtomic(JoinPath(a->out, "ops.csv"), OpsCsv(summary));
    WriteFileAtomic(JoinPath(a->out, "metrics.csv"), MetricsCsvHeader() + "\n" + MetricsCsvRow(m) + "\n");

    std::printf("%s on %s: %.2f s of events in %.2f s wall (RTF %.2f), peak RSS %.0f MB\n", m.method.c_str(),
                m.sequence.c_str(), m.duration_s, m.wall_s, m.rtf, m.peak_rss_mb);
    std::printf("  decisions %lld  tracks %lld (TTR %.1f %%)  maps %lld (MTR %.1f %%)  reinits %lld\n",
                static_cast<long long>(m.decisions), static_cast<long long>(m.tracks), m.ttr_pct,
                static_cast<long long>(m.maps), m.mtr_pct, static_cast<long long>(m.reinits));
    if (m.ape_rms_cm == m.ape_rms_cm) {
      std::printf("  APE (SE(3)-aligned, %d pairs): RMS %.2f cm  STD %.2f cm\n", m.ape_pairs, m.ape_rms_cm,
                  m.ape_std_cm);
    } else {
      std::printf("  APE: n/a (%s)\n", seq.gt ? "too few associated poses" : "no ground truth");
    }
    if (maps) {
      std::printf("  maps: %lld of %lld written to %s\n", static_cast<long long>(maps->written()),
                  static_cast<long long>(maps->seen()), JoinPath(a->out, "maps").c_str());
    }
    std::printf("  results in %s\n", a->out.c_str());
    return 0;
  };
}

}  // namespace the_sean::apps
