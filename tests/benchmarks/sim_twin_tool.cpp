// tsb_sim_twin: measurement helper for the simulator (not installed; links only the events layer,
// so it builds when other layers are mid-change). Same options as `the_sean_bench simulate`:
//   tsb_sim_twin PRESET OUT [--duration S] [--start S] [--seed N] [--threads N] [--clean] [--set YAML]
//   tsb_sim_twin PRESET --estimate      (what `simulate --list` prints for the preset)
// Prints the generated event counts and the process CPU time (user + sys) on stdout.
// Errors: one line on stderr, exit 1.

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <yaml-cpp/yaml.h>

#include "the_sean/events/sim/twin.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/time.hpp"

namespace {
double CpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

int main(int argc, char** argv) {
  using namespace the_sean;
  try {
    TSB_ENSURE(argc >= 3, UsageError, "usage: tsb_sim_twin PRESET OUT [--duration S] [--start S] [--seed N] [--threads N] [--clean]");
    TwinOptions o = PresetOptions(argv[1]);
    const std::string out = argv[2];
    if (out == "--estimate") {
      const TwinEstimate e = EstimateTwin(o);
      std::printf("%s %.2f s: expected events %.1f M (mean flow %.1f px/s)\n", e.preset.c_str(), e.duration_s,
                  e.expected_events * 1e-6, e.mean_flow_px_s);
      return 0;
    }
    o.threads = 1;
    for (int i = 3; i < argc; ++i) {
      const std::string a = argv[i];
      auto next = [&]() -> const char* {
        TSB_ENSURE(i + 1 < argc, UsageError, "{} needs a value", a);
        return argv[++i];
      };
      if (a == "--duration") {
        o.duration_s = std::atof(next());
      } else if (a == "--start") {
        o.start_s = std::atof(next());
      } else if (a == "--seed") {
        o.scene_seed = o.texture_seed = o.noise_seed = std::strtoull(next(), nullptr, 10);
      } else if (a == "--threads") {
        o.threads = std::atoi(next());
      } else if (a == "--set") {  // YAML mapping of TwinOptions keys, e.g. "render: {step_fraction: 1.0}"
        const YAML::Node n = YAML::Load(next());
        LoadOptions(n, &o);
      } else if (a == "--clean") {
        o.events.clean = true;
      } else {
        TSB_ENSURE(false, UsageError, "unknown argument {}", a);
      }
    }
    SetLogLevel(LogLevel::kQuiet);
    const TwinResult r = SimulateTwin(o, out);
    const double cpu = CpuSeconds();
    const double ev = static_cast<double>(r.left.events + r.right.events);
    std::printf("%s %.3f s: events %lld + %lld, cpu %.2f s, %.3f M ev per cpu s, wall %.2f s\n", r.preset.c_str(),
                NsToSec(r.t_end_ns - r.t_begin_ns), static_cast<long long>(r.left.events),
                static_cast<long long>(r.right.events), cpu, ev * 1e-6 / cpu, r.generation_s);
    int64_t pixels = 0, cand = 0;
    for (const auto& c : r.sim.cameras) pixels += c.pixel_renders, cand += c.candidate_tests;
    std::printf("  %lld steps, %lld tile renders, %.1f pixel renders per event, %.2f candidate planes per pixel render\n",
                static_cast<long long>(r.sim.steps), static_cast<long long>(r.sim.tile_renders),
                static_cast<double>(pixels) / std::max(1.0, ev), static_cast<double>(cand) / std::max<int64_t>(1, pixels));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tsb_sim_twin: %s\n", e.what());
    return 1;
  }
}
