#pragma once
/// \file
/// A recording on disk in one of the supported real layouts, opened with its calibration and
/// (optional) ground truth. Format detection from the path:
///  - DSEC: a folder with events/left/events.h5 (calibration at <seq>/calibration/cam_to_cam.yaml,
///    or <seq>_calibration/cam_to_cam.yaml beside it, or --calib);
///  - MVSEC: a *_data.hdf5 file, or a folder holding exactly one (gt from *_gt.hdf5 beside it;
///    calibration from camchain-imucam-*.yaml or left.yaml/right.yaml beside it, or --calib);
///  - RPG text: a folder with events_left.txt, events_right.txt, calib/left.yaml, calib/right.yaml,
///    optional groundtruth.txt.

#include <memory>
#include <optional>
#include <string>

#include "the_sean/events/event_source.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

enum class DatasetFormat { kAuto, kDsec, kMvsec, kRpg };
const EnumNames<DatasetFormat>& DatasetFormatNames();  // auto|dsec|mvsec|rpg

struct OpenOptions {
  DatasetFormat format = DatasetFormat::kAuto;
  std::string calib;     ///< calibration override (file, or folder with left.yaml/right.yaml)
  std::string gt;        ///< ground-truth TUM override
  bool rectify = true;   ///< fill EventArray::xr/yr
  int64_t read_chunk_events = 1 << 18;  ///< events per HDF5 hyperslab / text block
};

struct Sequence {
  DatasetFormat format = DatasetFormat::kAuto;
  std::string path;   ///< as given
  std::string name;   ///< sequence name (folder or file stem)
  StereoRig rig;
  RectificationMaps rect_left, rect_right;
  /// Ground truth, left raw camera in world (T_world_left), if available.
  std::optional<Trajectory> gt;
  std::string gt_source;  ///< file it came from

  std::string events_left;   ///< resolved left events file (DSEC events.h5, MVSEC _data.hdf5, RPG txt)
  std::string events_right;  ///< resolved right events file (MVSEC: the same _data.hdf5)
  std::string calib_source;  ///< calibration file(s) the rig was loaded from
  /// DSEC: rectify_map.h5 files used for xr/yr (empty: the calibration's LUT is used).
  std::string rectify_map_left, rectify_map_right;

  /// A fresh event stream from the beginning of the recording.
  std::unique_ptr<StereoEventSource> OpenEvents() const;

  OpenOptions options;
};

/// Detects the format (unless forced), loads calibration, maps and ground truth. Throws
/// IoError/DataError with one line naming the file and the problem.
///
/// DSEC: when rectify_map.h5 lies beside an events.h5 it defines the rectified coordinates
/// (camRect0 / camRect3): it must agree with the calibration's LUT to 0.5 px wherever both are
/// defined (DataError otherwise: wrong calibration for the sequence) and then replaces
/// rect_*.raw_to_rect_* (NaN outside [0, w-1] x [0, h-1] as BuildRectificationMaps).
/// Ground truth: options.gt (TUM) if given; else the dataset's own (MVSEC <name>_gt.hdf5
/// davis/left/pose, RPG groundtruth.txt); else groundtruth.txt (TUM) in the sequence folder.
Sequence OpenSequence(const std::string& path, const OpenOptions& options = {});
/// Format of a path (DataError naming the path and the expected layouts if none matches).
DatasetFormat DetectFormat(const std::string& path);

/// Loads a calibration given explicitly (OpenOptions::calib): a folder with left.yaml/right.yaml
/// (ESVO), with cam_to_cam.yaml (DSEC) or with exactly one camchain-*.yaml (Kalibr); or one file,
/// recognised by name (cam_to_cam*, camchain*) or by its top-level keys.
StereoRig LoadCalibrationAuto(const std::string& path);

}  // namespace the_sean
