#include "the_sean/eval/run_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

RunMetrics ComputeRunMetrics(const std::string& sequence, const std::string& method, const RunSummary& s,
                             const std::optional<Trajectory>& gt, const ApeOptions& ape) {
  RunMetrics m;
  m.sequence = sequence;
  m.method = method;
  m.decisions = s.decisions;
  m.tracks = s.tracks;
  m.maps = s.maps;
  m.reinits = s.reinits;
  m.events = s.events;
  m.ttr_pct = s.decisions > 0 ? 100.0 * s.tracks / s.decisions : 0.0;
  m.mtr_pct = s.decisions > 0 ? 100.0 * s.maps / s.decisions : 0.0;
  m.duration_s = NsToSec(s.t_end_ns - s.t_begin_ns);
  m.wall_s = s.wall_s;
  m.rtf = s.wall_s > 0 ? m.duration_s / s.wall_s : 0.0;
  m.peak_rss_mb = PeakRssMb();
  if (gt.has_value() && s.trajectory_left.size() >= 3) {
    try {
      const ApeResult r = ComputeApe(*gt, s.trajectory_left, ape);
      m.ape_rms_cm = 100.0 * r.rmse;
      m.ape_std_cm = 100.0 * r.std;
      m.ape_pairs = r.pairs;
    } catch (const DataError&) {
      // No association / degenerate alignment: APE stays NaN and is reported as empty.
    }
  }
  return m;
}

std::string MetricsCsvHeader() {
  return "sequence,method,ape_rms_cm,ape_std_cm,ttr_pct,mtr_pct,decisions,tracks,maps,reinits,events,duration_s,"
         "wall_s,rtf,peak_rss_mb";
}

namespace {
std::string Num(double v, int decimals) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, decimals) : ""; }
}  // namespace

std::string MetricsCsvRow(const RunMetrics& m) {
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", m.sequence, m.method, Num(m.ape_rms_cm, 3),
                     Num(m.ape_std_cm, 3), Num(m.ttr_pct, 2), Num(m.mtr_pct, 2), m.decisions, m.tracks, m.maps,
                     m.reinits, m.events, Num(m.duration_s, 3), Num(m.wall_s, 3), Num(m.rtf, 3),
                     Num(m.peak_rss_mb, 1));
}

std::string OpsCsv(const RunSummary& s) {
  struct Stage {
    const char* name;
    double sign;
  };
  struct Row {
    const char* module;
    const ModuleOps* ops;
    std::vector<Stage> stages;
  };
  // The SEAN training steps run inside trigger_decide (its sub-stage sean_train), so their time
  // moves from the forward row to the back-propagation row.
  const std::vector<Row> rows = {{"ts", &s.ops.ts, {{"ts_render", 1}}},
                                 {"aa", &s.ops.aa, {{"aa_render", 1}}},
                                 {"tracking", &s.ops.tracking, {{"tracking", 1}}},
                                 {"mapping", &s.ops.mapping, {{"mapping", 1}, {"initialization", 1}}},
                                 {"sean_forward", &s.ops.sean_forward, {{"trigger_decide", 1}, {"sean_train", -1}}},
                                 {"sean_backprop", &s.ops.sean_backprop, {{"trigger_observe", 1}, {"sean_train", 1}}}};
  double per_call_sum = 0.0, time_sum = 0.0;
  std::vector<double> time_ms;
  for (const Row& r : rows) {
    if (r.ops->calls > 0) per_call_sum += r.ops->ops / static_cast<double>(r.ops->calls);
    double t = 0.0;
    for (const Stage& st : r.stages) t += st.sign * s.timer.TotalMs(st.name);
    time_ms.push_back(t);
    time_sum += t;
  }
  std::string out = "module,calls,ops_total,ops_per_call,ops_share_pct,time_ms,time_share_pct\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const ModuleOps& m = *rows[i].ops;
    const double per_call = m.calls > 0 ? m.ops / static_cast<double>(m.calls) : 0.0;
    out += fmt::format("{},{},{:.0f},{:.0f},{},{},{}\n", rows[i].module, m.calls, m.ops, per_call,
                       Num(per_call_sum > 0 ? 100.0 * per_call / per_call_sum : 0.0, 2), Num(time_ms[i], 3),
                       Num(time_sum > 0 ? 100.0 * time_ms[i] / time_sum : 0.0, 2));
  }
  return out;
}

DecisionsCsvWriter::DecisionsCsvWriter(const std::string& path) : out_(path) { out_.Write(Header() + "\n"); }

std::string DecisionsCsvWriter::Header() {
  return "t,events,n_e,initialized,a_track,a_map,tracked,mapped,reinit,i_track,n_sgm,n_bm,n_fused,map_size,"
         "q_map_on,q_map_off,q_track_on,q_track_off,eps_map,eps_track,reward_map,reward_track,loss_map,loss_track";
}

void DecisionsCsvWriter::Write(const TickRecord& r) {
  const auto& o = r.estimator.outcome;
  const auto& d = r.decision;
  const auto& l = r.learning;
  const std::string line = fmt::format(
      "{},{},{},{:d},{:d},{:d},{:d},{:d},{:d},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", FormatStampSec(r.t_ns),
      r.events, r.n_e, r.initialized_before, d.track, d.map, o.tracked, o.mapped, r.estimator.reinitialized,
      o.tracked ? fmt::format("{:.6g}", o.i_track) : "", o.initializing ? std::to_string(o.n_sgm) : "",
      (o.mapped && !o.initializing) ? std::to_string(o.n_bm) : "",
      (o.mapped && !o.initializing) ? std::to_string(r.estimator.mapping.n_fused) : "", r.estimator.map_size,
      Num(d.map_agent.q_on, 6), Num(d.map_agent.q_off, 6), Num(d.track_agent.q_on, 6), Num(d.track_agent.q_off, 6),
      Num(d.map_agent.epsilon, 4), Num(d.track_agent.epsilon, 4), Num(l.map_agent.reward, 6),
      Num(l.track_agent.reward, 6), Num(l.map_agent.loss, 6), Num(l.track_agent.loss, 6));
  out_.Write(line);
}

}  // namespace the_sean
