#pragma once
/// \file
/// Whole-recording statistics for `the_sean_bench info`: one validated pass over both event
/// streams (bounded memory), event rates over fixed bins.

#include <cstdint>

#include "the_sean/events/sequence.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {

struct StreamStats {
  int64_t events = 0;
  int64_t t_begin_ns = 0;  ///< first event
  int64_t t_end_ns = 0;    ///< last event
  /// events / (number of bins * bin length): bins of `bin_ns` from the camera's first event up to
  /// and including the bin of its last event [ev/s]; 0 without events.
  double mean_rate_evs = 0.0;
  /// max events in one bin / bin length [ev/s].
  double peak_rate_evs = 0.0;
};

struct SequenceStats {
  StreamStats left, right;
};

/// Reads every event of both cameras (validating them, without rectification) and bins them.
SequenceStats ComputeSequenceStats(const Sequence& seq, int64_t bin_ns = 10 * kNsPerMs);

}  // namespace the_sean
