#pragma once
/// \file
/// Shared helpers of the dataset I/O tests: the real calibrations of the three datasets, seeded
/// synthetic event streams, writing a whole sequence, reading it back, and error expectations.

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/stereo_rig.hpp"

namespace the_sean::testing {

/// Real rigs from ../shared/data/calib: DSEC zurich_city_04_a (640x480), MVSEC indoor_flying
/// camchain (346x260), RPG ESVO yaml (240x180).
StereoRig DsecRig();
StereoRig MvsecRig();
StereoRig RpgRig();

struct EventSpec {
  uint64_t seed = 1;
  std::size_t n_per_camera = 20000;
  int64_t t0_ns = 0;
  int64_t mean_dt_ns = 20000;  ///< mean gap between consecutive events of one camera
  int64_t quantum_ns = 1000;   ///< stamps are t0 + k * quantum (DSEC: 1 us); 0 gaps happen
};
/// Random pixels (uniform, plus bursts on a few rows), random polarity, non-decreasing stamps.
StereoEvents MakeEvents(const EventSpec& spec, const StereoRig& rig);

/// Appends `all` to `w` in time slices of `slice_ns` (both cameras), then closes it.
void WriteAll(StereoEventWriter* w, const StereoEvents& all, int64_t slice_ns);

/// Reads the whole stream with ReadUntil in windows of `window_ns` from the first event.
StereoEvents ReadAll(StereoEventSource* src, int64_t window_ns);

/// x, y, t, p equal (and xr, yr if `with_rect`), with the first mismatch in the failure message.
::testing::AssertionResult SameEvents(const EventArray& a, const EventArray& b, bool with_rect = false);

/// Runs `fn`; expects a DataError (or subclass) whose one-line message contains every string in
/// `parts`.
::testing::AssertionResult ThrowsDataError(const std::function<void()>& fn, const std::vector<std::string>& parts);

/// Runs a shell command; returns the exit status and fills stdout / stderr.
int RunCommand(const std::string& cmd, std::string* out, std::string* err);

/// Bytes of a file / writes bytes.
std::string ReadBytes(const std::string& path);
void WriteBytes(const std::string& path, const std::string& bytes);

}  // namespace the_sean::testing
