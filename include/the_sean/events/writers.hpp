#pragma once
/// \file
/// Writers for the three real layouts (used by the simulator and the round-trip tests).
/// Each writer streams: events are appended in time order, chunk by chunk, and files are
/// finalised by Close(). Writing goes to a temporary name first, renamed on Close, so a failed
/// run never leaves a truncated file under the final name.

#include <cstdint>
#include <memory>
#include <string>

#include "the_sean/events/event_types.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/geometry/trajectory.hpp"

namespace the_sean {

class StereoEventWriter {
 public:
  virtual ~StereoEventWriter() = default;
  /// Appends events (each camera's events in time order, later calls later in time).
  virtual void Append(const StereoEvents& events) = 0;
  /// Finishes all files (indices, metadata) and moves them to their final names.
  virtual void Close() = 0;
};

struct DsecWriteOptions {
  bool compress = true;          ///< Blosc (filter 32001) with zstd, as DSEC distributes
  int blosc_clevel = 5;          ///< compression level
  int chunk_events = 16384;      ///< HDF5 chunk size [events] (DSEC's files use 16384? see notes)
  int64_t t_offset_us = 0;       ///< absolute time of t = 0 [us]; events are stored t - t_offset
  bool write_rectify_map = true; ///< rectify_map.h5 beside each events.h5 from the rig
};

/// DSEC sequence folder: <dir>/events/{left,right}/events.h5 (+ rectify_map.h5) and
/// <dir>/calibration/cam_to_cam.yaml.
/// events.h5: /events/x,y u16, /events/t u32 = floor(t_ns / 1000) - t_offset_us (DSEC keeps
/// microseconds; events outside [t_offset, t_offset + 2^32 us) are a DataError), /events/p u8,
/// /ms_to_idx u64 (ms_to_idx[ms] = first index with t >= 1000 ms, for ms = 0 .. floor(t_last/1000)+1,
/// the last entry = N), /t_offset i64 scalar. All chunked (chunk_events); with `compress`, Blosc
/// filter 32001, cd_values {0,0,0,0,clevel,1 (byte shuffle),5 (zstd)} as hdf5plugin.Blosc writes it
/// (IoError naming Debian's hdf5-filter-plugin-blosc-serial if the plugin cannot be loaded).
/// rectify_map.h5: /rectify_map (h, w, 2) float32 [y, x] = (x_rect, y_rect), unclipped, from the
/// rig (CameraIntrinsics::UndistortToNormalized, R_rect, P(:, 0:3)).
/// Events are validated (pixel inside the sensor, p in {0,1}, non-decreasing t): DataError.
std::unique_ptr<StereoEventWriter> MakeDsecWriter(const std::string& dir, const StereoRig& rig,
                                                  const DsecWriteOptions& options);

/// MVSEC: <dir>/<name>_data.hdf5 (davis/{left,right}/events N x 4 float64 x,y,t[s],p=-1/+1) and
/// a Kalibr camchain yaml <dir>/camchain-imucam-<name>.yaml. Ground truth via WriteMvsecGt.
/// The event datasets are chunked (16384 rows, uncompressed) so they can be streamed; MVSEC's own
/// converter writes the same rows contiguous. t [s] is the double nearest to t_ns / 1e9: exact
/// round trip for stamps below ~2e6 s, within 120 ns for UNIX-epoch stamps (float64 spacing).
std::unique_ptr<StereoEventWriter> MakeMvsecWriter(const std::string& dir, const std::string& name,
                                                   const StereoRig& rig);
/// <path> = <dir>/<name>_gt.hdf5 with davis/left/pose (P x 4 x 4), pose_ts, odometry, odometry_ts
/// (odometry = pose). Written to a temporary name, renamed when complete.
void WriteMvsecGt(const std::string& path, const Trajectory& T_world_left);

/// RPG text: <dir>/events_left.txt, events_right.txt ("t x y p", t seconds with 9 decimals, after
/// one '#' header line), <dir>/calib/{left,right}.yaml (ESVO camera_info layout; the rig must
/// have rectified size = raw size). groundtruth.txt (TUM) is written by the caller (WriteTum).
std::unique_ptr<StereoEventWriter> MakeRpgWriter(const std::string& dir, const StereoRig& rig);

}  // namespace the_sean
