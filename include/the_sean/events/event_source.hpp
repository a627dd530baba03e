#pragma once
/// \file
/// Streaming access to a stereo event recording with bounded memory.

#include <cstdint>
#include <memory>
#include <string>

#include "the_sean/events/event_types.hpp"

namespace the_sean {

/// Per-camera stream statistics known without reading all events (from metadata or a scan).
struct StreamInfo {
  int64_t num_events = 0;
  int64_t t_begin_ns = 0;  ///< first event stamp
  int64_t t_end_ns = 0;    ///< last event stamp
};

/// Time-ordered stereo event stream. Implementations read in chunks (HDF5 hyperslabs, buffered
/// text) so memory does not grow with the recording length, validate every event (pixel inside
/// the sensor, allowed polarity, non-decreasing time: DataError naming the file and the first
/// offending index or line) and fill rectified coordinates when asked to.
class StereoEventSource {
 public:
  virtual ~StereoEventSource() = default;

  /// Appends to `out` every not yet returned event with t < t_end_ns, for both cameras.
  /// Returns false once both streams are exhausted (nothing appended).
  virtual bool ReadUntil(int64_t t_end_ns, StereoEvents* out) = 0;

  /// Skips (discards) all events with t < t_ns. Sources with a time index (DSEC ms_to_idx,
  /// binary search on HDF5 time columns) seek without reading the skipped events.
  virtual void SeekTo(int64_t t_ns) = 0;

  virtual const StreamInfo& left_info() const = 0;
  virtual const StreamInfo& right_info() const = 0;
};

}  // namespace the_sean
