#pragma once
/// \file
/// Internal: per-format camera streams and auxiliary loaders (used by sequence.cpp, the tests and
/// the fuzz targets). Every function throws IoError/DataError with one line naming the file.

#include <cstddef>
#include <memory>
#include <string>

#include "camera_stream.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/geometry/trajectory.hpp"

namespace the_sean::internal {

/// DSEC events.h5: /events/{x,y,t,p}, /t_offset, /ms_to_idx. Absolute t = t_offset + t [us].
std::unique_ptr<CameraStream> OpenDsecStream(const std::string& events_h5, int width, int height,
                                             std::size_t read_chunk_events);
/// DSEC rectify_map.h5: /rectify_map (height, width, 2) float, [y, x] = (x_rect, y_rect).
/// Values are returned unclipped (no NaN).
RectLut LoadDsecRectifyMap(const std::string& path, int width, int height);

/// MVSEC <name>_data.hdf5 dataset `dataset` ("davis/left/events"): (N, 4) float [x, y, t s, p -1/+1].
std::unique_ptr<CameraStream> OpenMvsecStream(const std::string& data_h5, const std::string& dataset, int width,
                                              int height, std::size_t read_chunk_events);
/// MVSEC <name>_gt.hdf5: davis/left/pose (P, 4, 4) T_world_left + davis/left/pose_ts (P,) [s].
Trajectory LoadMvsecGt(const std::string& gt_h5);

/// RPG text events file: lines "t x y p" (t seconds as decimal text, x y integer pixels, p 0/1),
/// '#' comment lines and blank lines allowed.
std::unique_ptr<CameraStream> OpenRpgStream(const std::string& events_txt, int width, int height,
                                            std::size_t read_chunk_events);

/// Event source of an opened sequence, with or without rectified coordinates.
std::unique_ptr<StereoStreamSource> OpenSequenceEvents(const Sequence& seq, bool rectify);

/// Incremental parser of RPG event text. Feed it whole lines (Parse returns the position after
/// the last complete line it consumed); the line counter gives 1-based numbers in messages.
class RpgTextParser {
 public:
  RpgTextParser(std::string name, int width, int height) : name_(std::move(name)), width_(width), height_(height) {}
  /// Parses complete lines of [begin, end) ('\n'-terminated; if `final`, a last line without
  /// '\n' too) until `max_events` events were appended. Returns the end of the consumed text.
  const char* Parse(const char* begin, const char* end, bool final, std::size_t max_events, EventArray* out);
  int64_t line() const { return line_; }
  /// Forget the previous stamp (after a seek).
  void ResetOrder() { have_prev_ = false; }

 private:
  [[noreturn]] void Malformed(const char* line_begin, const char* line_end, const char* what) const;
  std::string name_;
  int width_, height_;
  int64_t line_ = 0;  ///< lines consumed so far
  int64_t prev_t_ = 0;
  bool have_prev_ = false;
};

}  // namespace the_sean::internal
