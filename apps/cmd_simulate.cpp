// the_sean_bench simulate: write a digital twin of one of the paper's sequences (real calibration
// and ground-truth motion, synthetic scene, simulated events) in the dataset's real layout.

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::apps {

CommandFn AddSimulateCommand(CLI::App& app) {
  struct Args {
    std::string preset, out, config;
    double duration = -1.0, start = 0.0;
    int64_t seed = 0;
    int threads = 0;
    bool clean = false, list = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("simulate", "simulate a digital twin of a paper sequence");
  sub->add_option("--preset", a->preset, "twin preset (see --list)");
  sub->add_option("--out", a->out, "output folder (created)");
  CLI::Option* duration_opt =
      sub->add_option("--duration", a->duration, "simulated length [s] (default: to the end of the evaluation window)")
          ->check(FiniteNumber());
  sub->add_option("--start", a->start, "start, from the beginning of the evaluation window [s]")
      ->capture_default_str()
      ->check(FiniteNumber());
  CLI::Option* seed_opt =
      sub->add_option("--seed", a->seed, "one seed for scene, textures and noise (default: the preset's)")
          ->check(SeedValidator(INT64_MAX));  // twin.yaml stores seeds as int64
  sub->add_option("--config", a->config, "YAML file overlaid on the preset's options (keys of twin.yaml's 'options')");
  sub->add_flag("--clean", a->clean, "ideal sensor: no threshold mismatch, refractory period, leak, shot noise, hot pixels");
  CLI::Option* threads_opt =
      sub->add_option("--threads", a->threads, "worker threads (default: all cores; results do not depend on it)");
  sub->add_flag("--list", a->list, "list the presets with their duration and expected event count");
  return [a, duration_opt, seed_opt, threads_opt]() -> int {
    if (a->list) {
      std::printf("%-22s %-6s %-9s %10s %12s  %s\n", "preset", "format", "sensor", "duration_s", "exp_events",
                  "description");
      for (const auto& p : TwinPresets()) {
        const TwinEstimate e = EstimateTwin(PresetOptions(p.name));
        std::printf("%-22s %-6s %-9s %10.2f %10.1f M  %s\n", p.name.c_str(), EnumToString(p.format, TwinFormatNames()),
                    fmt::format("{}x{}", e.width, e.height).c_str(), e.duration_s, e.expected_events * 1e-6,
                    p.description.c_str());
      }
      std::printf("(expected events: both cameras, estimated from the mean image speed of a geometric survey and the\n"
                  " texture's log-intensity gradient over the contrast threshold, times a per-family factor fitted to\n"
                  " the measured counts of the full-length twins (0.8-1.26x of them); measured counts are in twin.yaml)\n");
      return 0;
    }
    TSB_ENSURE(!a->preset.empty(), UsageError, "simulate: --preset is required (see --list)");
    TSB_ENSURE(!a->out.empty(), UsageError, "simulate: --out is required");
    TwinOptions o = PresetOptions(a->preset);
    if (!a->config.empty()) {
      LoadOptionsFile(a->config, &o);
      TSB_ENSURE(o.preset == a->preset, UsageError, "simulate: --config sets preset '{}' but --preset is '{}'", o.preset,
                 a->preset);
    }
    o.start_s = a->start;
    if (duration_opt->count() > 0) {  // (a negative value used to mean "not given")
      TSB_ENSURE(a->duration > 0.0, UsageError, "simulate: --duration must be > 0, got {}", a->duration);
      o.duration_s = a->duration;
    }
    if (seed_opt->count() > 0) o.scene_seed = o.texture_seed = o.noise_seed = a->seed;
    if (a->clean) o.events.clean = true;
    TSB_ENSURE(threads_opt->count() == 0 || a->threads >= 1, UsageError, "simulate: --threads must be >= 1, got {}",
               a->threads);
    o.threads =
        threads_opt->count() > 0 ? a->threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const TwinResult r = SimulateTwin(o, a->out);
    std::printf("%s: %s, %.3f s simulated in %.1f s wall\n", r.preset.c_str(), r.dir.c_str(),
                NsToSec(r.t_end_ns - r.t_begin_ns), r.generation_s);
    std::printf("  left  %lld events (%.0f ev/s; per 10 ms: median %.0f, p95 %.0f, max %.0f)\n",
                static_cast<long long>(r.left.events), r.left.mean_rate_evs, r.left.median_10ms, r.left.p95_10ms,
                r.left.max_10ms);
    std::printf("  right %lld events (%.0f ev/s; per 10 ms: median %.0f, p95 %.0f, max %.0f)\n",
                static_cast<long long>(r.right.events), r.right.mean_rate_evs, r.right.median_10ms, r.right.p95_10ms,
                r.right.max_10ms);
    std::printf("  disparity %.2f .. %.2f px (p01 %.2f, median %.2f, p99 %.2f); depth %.2f .. %.2f m\n", r.disparity_min,
                r.disparity_max, r.disparity_p01, r.disparity_median, r.disparity_p99, r.depth_min_m, r.depth_max_m);
    std::printf("  %.1f MB in %zu files\n", r.bytes * 1e-6, r.files.size());
    return 0;
  };
}

}  // namespace the_sean::apps
