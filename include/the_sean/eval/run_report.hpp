#pragma once
/// \file
/// Metrics of one run (paper section V-A) and the files `run` writes:
///  - APE RMS/STD [cm] of T_world_left against the ground truth, evo-exact, SE(3) alignment;
///  - TTR = 100 * tracks / N and MTR = 100 * maps / N with N the number of decision ticks;
///  - metrics.csv, decisions.csv (one row per tick), timing.csv, trajectory.txt, config.yaml.

#include <optional>
#include <string>

#include "the_sean/eval/ape.hpp"
#include "the_sean/pipeline/runner.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {

struct RunMetrics {
  std::string sequence;
  std::string method;
  double ape_rms_cm = 0.0 / 0.0;
  double ape_std_cm = 0.0 / 0.0;
  int ape_pairs = 0;
  double ttr_pct = 0.0;
  double mtr_pct = 0.0;
  int64_t decisions = 0, tracks = 0, maps = 0, reinits = 0, events = 0;
  double duration_s = 0.0;  ///< processed sequence time
  double wall_s = 0.0;
  double rtf = 0.0;         ///< duration_s / wall_s
  double peak_rss_mb = 0.0;
};

/// TTR/MTR/counters from the summary; APE if `gt` is given and enough poses associate (else NaN).
RunMetrics ComputeRunMetrics(const std::string& sequence, const std::string& method, const RunSummary& summary,
                             const std::optional<Trajectory>& gt, const ApeOptions& ape);

/// ops.csv (paper Table IV): one row per module ts, aa, tracking, mapping, sean_forward,
/// sean_backprop with columns module,calls,ops_total,ops_per_call,ops_share_pct,time_ms,
/// time_share_pct. ops_share_pct = share of the per-call sum (as the paper's "Proportion");
/// time_ms = wall time of the module's top-level stages in timing.csv (ts_render, aa_render,
/// tracking, mapping + initialization, trigger_decide - sean_train, trigger_observe + sean_train;
/// the SEAN training step runs inside trigger_decide) and time_share_pct its share of their sum.
/// OP definitions: pipeline/ops_count.hpp and trigger/sean_cost.hpp.
std::string OpsCsv(const RunSummary& summary);

std::string MetricsCsvHeader();
std::string MetricsCsvRow(const RunMetrics& m);

/// Streams decisions.csv to a temporary file; Commit() renames it to its final name.
class DecisionsCsvWriter {
 public:
  explicit DecisionsCsvWriter(const std::string& path);
  void Write(const TickRecord& r);
  void Commit() { out_.Commit(); }
  static std::string Header();

 private:
  AtomicFileWriter out_;
};

}  // namespace the_sean
