#include "the_sean/events/sequence_stats.hpp"

#include <algorithm>
#include <limits>

#include "formats.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/interrupt.hpp"

namespace the_sean {
namespace {

/// Running per-camera bin counts; bins are [t0 + k bin, t0 + (k+1) bin) from the first event.
struct Binner {
  explicit Binner(int64_t bin) : bin_ns(bin) {}
  int64_t bin_ns;
  int64_t t0 = 0;
  int64_t bin = 0;      ///< index of the current bin
  int64_t in_bin = 0;   ///< events in the current bin
  int64_t peak = 0;
  StreamStats s;

  void Add(const EventArray& e) {
    for (std::size_t i = 0; i < e.size(); ++i) {
      const int64_t t = e.t_ns[i];
      if (s.events == 0) {
        t0 = t;
        s.t_begin_ns = t;
      }
      const int64_t b = (t - t0) / bin_ns;
      if (b != bin) {
        peak = std::max(peak, in_bin);
        bin = b;
        in_bin = 0;
      }
      ++in_bin;
      ++s.events;
      s.t_end_ns = t;
    }
  }

  StreamStats Finish() {
    peak = std::max(peak, in_bin);
    if (s.events > 0) {
      const double bin_s = static_cast<double>(bin_ns) * 1e-9;
      s.mean_rate_evs = static_cast<double>(s.events) / (static_cast<double>(bin + 1) * bin_s);
      s.peak_rate_evs = static_cast<double>(peak) / bin_s;
    }
    return s;
  }
};

}  // namespace

SequenceStats ComputeSequenceStats(const Sequence& seq, int64_t bin_ns) {
  TSB_ENSURE(bin_ns > 0, InternalError, "ComputeSequenceStats: bin_ns must be > 0");
  std::unique_ptr<internal::StereoStreamSource> src = internal::OpenSequenceEvents(seq, /*rectify=*/false);
  Binner left(bin_ns), right(bin_ns);
  // Windows of 16 bins starting at the next pending event: memory bounded by the event rate, and
  // gaps in the recording are skipped in one step.
  const int64_t step = 16 * bin_ns;
  StereoEvents ev;
  for (;;) {
    ThrowIfInterrupted([&] { return "while reading " + seq.name; });
    const int64_t next = src->NextTimeNs();
    if (next == std::numeric_limits<int64_t>::max()) break;
    ev.clear();
    src->ReadUntil(next > std::numeric_limits<int64_t>::max() - step ? std::numeric_limits<int64_t>::max() : next + step,
                   &ev);
    left.Add(ev.left);
    right.Add(ev.right);
  }
  return {left.Finish(), right.Finish()};
}

}  // namespace the_sean
