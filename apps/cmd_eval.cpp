// the_sean_bench eval: APE of an estimate against a reference, exactly as evo_ape computes it.

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "the_sean/eval/ape.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean::apps {

CommandFn AddEvalCommand(CLI::App& app) {
  struct Args {
    std::string ref, est, align = "se3";
    double t_max_diff = 0.01;
    double t_offset = 0.0;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* sub = app.add_subcommand("eval", "APE of an estimated trajectory against a reference (TUM files), as evo_ape");
  sub->add_option("--ref", args->ref, "reference trajectory (TUM)")->required();
  sub->add_option("--est", args->est, "estimated trajectory (TUM)")->required();
  sub->add_option("--align", args->align, "alignment: none|se3|sim3|origin (evo: -a = se3, -as = sim3, --align_origin)")
      ->capture_default_str();
  sub->add_option("--t-max-diff", args->t_max_diff, "max |dt| for associating poses [s]")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_option("--t-offset", args->t_offset, "constant offset added to the estimate's stamps [s]")
      ->capture_default_str()
      ->check(FiniteNumber());
  sub->add_flag("--json", args->json, "print one JSON object {pairs, rmse, mean, median, std, min, max} in metres (6 decimals, as evo prints)");
  return [args]() {
    ApeOptions options;
    options.alignment = EnumFromString<ApeAlignment, UsageError>(args->align, ApeAlignmentNames(), "--align");
    TSB_ENSURE(args->t_max_diff >= 0.0, UsageError, "--t-max-diff must be >= 0, got {}", args->t_max_diff);
    options.t_max_diff_s = args->t_max_diff;
    options.t_offset_s = args->t_offset;
    const Trajectory ref = ReadTum(args->ref);
    const Trajectory est = ReadTum(args->est);
    const ApeResult r = ComputeApe(ref, est, options);
    if (args->json) {
      std::printf("%s\n", fmt::format("{{\"pairs\": {}, \"rmse\": {:.6f}, \"mean\": {:.6f}, \"median\": {:.6f}, "
                                      "\"std\": {:.6f}, \"min\": {:.6f}, \"max\": {:.6f}}}",
                                      r.pairs, r.rmse, r.mean, r.median, r.std, r.min, r.max)
                              .c_str());
    } else {
      std::printf("APE w.r.t. translation part (m), alignment %s, %d pairs (t_max_diff %.4g s)\n", args->align.c_str(),
                  r.pairs, options.t_max_diff_s);
      std::printf("   rmse  %.6f\n   mean  %.6f\n median  %.6f\n    std  %.6f\n    min  %.6f\n    max  %.6f\n",
                  r.rmse, r.mean, r.median, r.std, r.min, r.max);
      if (options.alignment == ApeAlignment::kSim3) std::printf("  scale  %.6f\n", r.scale);
    }
    return 0;
  };
}

}  // namespace the_sean::apps
