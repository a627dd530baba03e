#pragma once
/// \file
/// Digital twins of the paper's twelve sequences: the real calibration and ground-truth motion of
/// each sequence (../shared/data), a synthetic scene of the dataset's kind around the real path,
/// simulated stereo events written in the dataset's real layout, with exact ground truth.
///
/// Presets (evaluation windows as in datasets.md):
///  - rpg_box, rpg_monitor, rpg_bin, rpg_desk: calib/rpg ESVO yaml pair, trajectories/rpg/*.txt
///    (200 Hz mocap, left camera); the whole file is the window. Written as RPG text folders.
///  - mvsec_indoor_flying1..3: calib/mvsec Kalibr camchain, trajectories/mvsec/indoor_flying*.txt
///    (~90 Hz); windows relative to the first GT stamp (ESVO2's published results, datasets.md
///    2.4): flying1 +10.08..+35.91 s, flying2 +45.06..+69.31 s, flying3 +10.15..+35.10 s. Written as
///    <name>_data.hdf5 + <name>_gt.hdf5 + camchain-imucam-<name>.yaml.
///  - dsec_zurich_city_04a..e: calib/dsec/zurich_city_04_a/cam_to_cam.yaml for ALL five (only
///    04_a's calibration is available; the real recordings of one day share the rig),
///    trajectories/dsec/zurich_city_04_cam0_10hz.txt restricted to zurich_city_04_?_window.yaml
///    (ES-PTAM's windows, DSEC clock = seconds since UTC midnight). Written as DSEC folders
///    (events/{left,right}/events.h5 Blosc-zstd + rectify_map.h5, calibration/cam_to_cam.yaml,
///    t_offset = first render time in us on the DSEC clock).
///  - demo: 3 s of rpg_box (240 x 180), for the quick start.
/// Every twin folder also holds groundtruth.txt (TUM, T_world_left at the source stamps inside
/// the simulated span: identical to the source, 0 APE), twin_knots.txt (the spline knots, full
/// precision) and twin.yaml (preset, seeds, every parameter, the rig, the scene's planes and the
/// measured statistics); LoadTwinGroundTruth renders exact depth / disparity from them.

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "the_sean/events/sim/event_simulator.hpp"
#include "the_sean/events/sim/renderer.hpp"
#include "the_sean/events/sim/scene.hpp"
#include "the_sean/events/sim/spline.hpp"
#include "the_sean/events/sim/texture.hpp"
#include "the_sean/geometry/stereo_rig.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

enum class TwinFormat { kRpg, kMvsec, kDsec };
const EnumNames<TwinFormat>& TwinFormatNames();  // rpg|mvsec|dsec

/// Where a preset's real data comes from (paths relative to the shared data directory).
struct TwinPreset {
  std::string name;
  std::string description;
  TwinFormat format = TwinFormat::kRpg;
  SceneKind scene = SceneKind::kRpgBox;
  std::vector<std::string> calibration;  ///< ESVO pair, one camchain or one cam_to_cam.yaml
  std::string trajectory;                ///< TUM, left camera
  std::string window_yaml;               ///< DSEC window file (start_time_sec, end_time_sec), or empty
  double window_start_s = 0.0;           ///< relative to the first GT stamp (when no window_yaml)
  double window_end_s = -1.0;            ///< relative to the first GT stamp; < 0: to the last stamp
  std::string sequence_name;             ///< file stem of MVSEC outputs
};
const std::vector<TwinPreset>& TwinPresets();
/// The preset of that name (UsageError listing the names otherwise).
const TwinPreset& FindTwinPreset(const std::string& name);

struct TwinOutputOptions {
  static constexpr bool kIsOptions = true;
  bool compress = true;        ///< DSEC: Blosc-zstd as distributed (false: uncompressed HDF5)
  int flush_events = 1 << 20;  ///< events buffered per camera before a writer append
  int blosc_clevel = 1;        ///< DSEC: Blosc-zstd level (1: fastest; still real Blosc-zstd, ~5% larger than 5)

  template <class V>
  void Visit(V& v) {
    v("compress", compress);
    v("flush_events", flush_events);
    v("blosc_clevel", blosc_clevel);
  }
  void Check(const std::string& path) const;
};

/// Everything that defines a twin (recorded in twin.yaml).
struct TwinOptions {
  static constexpr bool kIsOptions = true;
  std::string preset;            ///< preset name
  std::string data_dir;          ///< shared data directory; empty: $TSB_SHARED_DATA_DIR or the build's ../shared/data
  double start_s = 0.0;          ///< simulated span start, from the window start [s]
  double duration_s = -1.0;      ///< simulated span length [s]; < 0: to the window end
  int64_t scene_seed = 1;        ///< scene layout
  int64_t texture_seed = 1;      ///< texture bank
  int64_t noise_seed = 1;        ///< threshold mismatch, leak, shot noise, hot pixels, initial references
  int threads = 2;               ///< worker threads (results do not depend on it)
  SceneOptions scene;
  TextureOptions texture;
  SensorOptions events;
  RenderOptions render;
  TwinOutputOptions output;

  template <class V>
  void Visit(V& v) {
    v("preset", preset);
    v("data_dir", data_dir);
    v("start_s", start_s);
    v("duration_s", duration_s);
    v("scene_seed", scene_seed);
    v("texture_seed", texture_seed);
    v("noise_seed", noise_seed);
    v("threads", threads);
    v("scene", scene);
    v("texture", texture);
    v("events", events);
    v("render", render);
    v("output", output);
  }
  void Check(const std::string& path) const;
};

/// Defaults of a preset (dataset-specific scene, texture and sensor parameters).
TwinOptions PresetOptions(const std::string& preset);
/// The shared data directory an options struct resolves to.
std::string ResolveDataDir(const TwinOptions& options);

/// Statistics of events in 10 ms windows of one camera.
struct RateStats {
  int64_t events = 0;
  double median_10ms = 0, p05_10ms = 0, p95_10ms = 0, max_10ms = 0;  ///< events per 10 ms window
  double mean_rate_evs = 0;  ///< events / span [ev/s]
};

struct TwinResult {
  std::string dir;
  std::string preset;
  int64_t t_begin_ns = 0, t_end_ns = 0;  ///< simulated span (first render, last render)
  SimStats sim;
  SurveyResult survey;
  RateStats left, right;
  double disparity_min = 0, disparity_p01 = 0, disparity_median = 0, disparity_p99 = 0, disparity_max = 0;
  double depth_min_m = 0, depth_max_m = 0;
  double generation_s = 0;  ///< wall time of the whole SimulateTwin
  uint64_t bytes = 0;       ///< size of the written files
  std::vector<std::string> files;
};

/// Simulates a twin into out_dir (created; existing twin files are replaced). Progress on stderr.
TwinResult SimulateTwin(const TwinOptions& options, const std::string& out_dir);
/// Convenience for tests of other layers: preset defaults overlaid with a YAML mapping of
/// TwinOptions keys, e.g. "duration_s: 0.5\nevents: {clean: true}".
TwinResult SimulateTwin(const std::string& preset, const std::string& out_dir, const std::string& overrides_yaml = "");

/// What `simulate --list` prints for a preset, from the trajectory and a geometric survey of the
/// scene (no events are simulated): duration and an estimate of the event count.
struct TwinEstimate {
  std::string preset;
  TwinFormat format = TwinFormat::kRpg;
  int width = 0, height = 0;
  double duration_s = 0;
  double mean_flow_px_s = 0;      ///< mean image speed over pixels and time
  double expected_events = 0;     ///< both cameras (raw_expected_events x calibration)
  double raw_expected_events = 0; ///< survey estimate: mean flow x texture gradient / threshold
  double calibration = 1.0;       ///< measured / raw of the dataset family's full-length twins
};
TwinEstimate EstimateTwin(const TwinOptions& options);

/// Exact ground truth of a written twin.
class TwinGroundTruth {
 public:
  const StereoRig& rig() const { return rig_; }
  const Scene& scene() const { return scene_; }
  const Se3Spline& spline() const { return spline_; }
  int64_t t_begin_ns() const { return t_begin_ns_; }  ///< simulated span
  int64_t t_end_ns() const { return t_end_ns_; }
  /// Left raw camera in the world at t (the simulated motion).
  SE3 PoseLeft(int64_t t_ns) const { return spline_.Pose(t_ns); }
  /// Rectified left camera in the world at t.
  SE3 PoseRectLeft(int64_t t_ns) const;
  /// Depth z in the rectified left camera frame (CV_64FC1, rect_height x rect_width, 0 = no hit)
  /// and optionally disparity f b / z (CV_64FC1, 0 where no hit), at any t in the spline's span.
  void RenderRectifiedDepth(int64_t t_ns, cv::Mat* depth, cv::Mat* disparity = nullptr) const;

 private:
  friend TwinGroundTruth LoadTwinGroundTruth(const std::string& twin_dir);
  StereoRig rig_;
  Scene scene_;
  Se3Spline spline_;
  RayTable rect_rays_;
  int64_t t_begin_ns_ = 0, t_end_ns_ = 0;
};

/// Loads twin.yaml and twin_knots.txt of a twin folder (DataError / IoError naming the file).
TwinGroundTruth LoadTwinGroundTruth(const std::string& twin_dir);

}  // namespace the_sean
