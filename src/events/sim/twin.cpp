#include "the_sean/events/sim/twin.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/interrupt.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/parse.hpp"
#include "the_sean/util/radix_select.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/thread_pool.hpp"
#include "the_sean/util/time.hpp"
#include "the_sean/util/timer.hpp"

#ifndef TSB_SHARED_DATA_DIR
#define TSB_SHARED_DATA_DIR ""
#endif

namespace the_sean {

const EnumNames<TwinFormat>& TwinFormatNames() {
  static const EnumNames<TwinFormat> names = {
      {TwinFormat::kRpg, "rpg"}, {TwinFormat::kMvsec, "mvsec"}, {TwinFormat::kDsec, "dsec"}};
  return names;
}

const std::vector<TwinPreset>& TwinPresets() {
  static const std::vector<TwinPreset> presets = [] {
    std::vector<TwinPreset> p;
    const std::vector<std::string> rpg_calib = {"calib/rpg/left.yaml", "calib/rpg/right.yaml"};
    const struct { const char* name; const char* file; SceneKind kind; const char* what; } rpg[] = {
        {"rpg_box", "box", SceneKind::kRpgBox, "boxes on a table"},
        {"rpg_monitor", "monitor", SceneKind::kRpgMonitor, "monitor, keyboard and items on a desk"},
        {"rpg_bin", "bin", SceneKind::kRpgBin, "an open bin among boxes"},
        {"rpg_desk", "desk", SceneKind::kRpgDesk, "books, lamp, papers and a laptop on a desk"}};
    for (const auto& r : rpg) {
      TwinPreset t;
      t.name = r.name;
      t.description = std::string("RPG stereo DAVIS240C, ") + r.what + " (0.5-3 m); whole GT file";
      t.format = TwinFormat::kRpg;
      t.scene = r.kind;
      t.calibration = rpg_calib;
      t.trajectory = std::string("trajectories/rpg/") + r.file + ".txt";
      t.sequence_name = r.file;
      p.push_back(t);
    }
    // ESVO2's published windows relative to the first GT stamp (datasets.md 2.4).
    const double mv[3][2] = {{10.08, 35.91}, {45.06, 69.31}, {10.15, 35.10}};
    for (int k = 0; k < 3; ++k) {
      TwinPreset t;
      t.name = fmt::format("mvsec_indoor_flying{}", k + 1);
      t.description = fmt::format("MVSEC DAVIS346 indoor_flying{}, room with objects (1-6 m); GT +{:.2f}..+{:.2f} s",
                                  k + 1, mv[k][0], mv[k][1]);
      t.format = TwinFormat::kMvsec;
      t.scene = SceneKind::kMvsecRoom;
      t.calibration = {"calib/mvsec/camchain-imucam-indoor_flying.yaml"};
      t.trajectory = fmt::format("trajectories/mvsec/indoor_flying{}.txt", k + 1);
      t.window_start_s = mv[k][0];
      t.window_end_s = mv[k][1];
      t.sequence_name = fmt::format("indoor_flying{}", k + 1);
      p.push_back(t);
    }
    for (char s : std::string("abcde")) {
      TwinPreset t;
      t.name = fmt::format("dsec_zurich_city_04{}", s);
      t.description = fmt::format(
          "DSEC Prophesee Gen3.1 640x480 zurich_city_04_{}, street canyon (4-80 m); ES-PTAM window; 04_a calibration", s);
      t.format = TwinFormat::kDsec;
      t.scene = SceneKind::kDsecStreet;
      t.calibration = {"calib/dsec/zurich_city_04_a/cam_to_cam.yaml"};
      t.trajectory = "trajectories/dsec/zurich_city_04_cam0_10hz.txt";
      t.window_yaml = fmt::format("trajectories/dsec/zurich_city_04_{}_window.yaml", s);
      t.sequence_name = fmt::format("zurich_city_04_{}", s);
      p.push_back(t);
    }
    TwinPreset demo = p.front();
    demo.name = "demo";
    demo.description = "3 s of rpg_box (240x180): small and quick";
    demo.window_start_s = 1.0;
    demo.window_end_s = 4.0;
    p.push_back(demo);
    return p;
  }();
  return presets;
}

const TwinPreset& FindTwinPreset(const std::string& name) {
  std::string all;
  for (const auto& p : TwinPresets()) {
    if (p.name == name) return p;
    all += (all.empty() ? "" : "|") + p.name;
  }
  TSB_THROW(UsageError, "unknown twin preset '{}'; allowed presets are {}", name, all);
}

void TwinOutputOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, flush_events, 1000, 1 << 26);
  TSB_CHECK_RANGE(path, blosc_clevel, 1, 9);
}

void TwinOptions::Check(const std::string& path) const {
  CheckSceneOptionsForKind(scene, FindTwinPreset(preset).scene, JoinKey(path, "scene"));
  TSB_CHECK_GE(path, start_s, 0.0);
  TSB_CHECK_OPTION(duration_s < 0.0 || duration_s > 0.0, path, duration_s, "> 0 (or < 0 for the whole window)");
  TSB_CHECK_RANGE(path, threads, 1, 256);
  TSB_CHECK_GE(path, scene_seed, 0);
  TSB_CHECK_GE(path, texture_seed, 0);
  TSB_CHECK_GE(path, noise_seed, 0);
}

TwinOptions PresetOptions(const std::string& name) {
  const TwinPreset& p = FindTwinPreset(name);
  TwinOptions o;
  o.preset = name;
  switch (p.format) {
    case TwinFormat::kRpg:
      o.scene.near_m = 0.5;
      o.scene.num_objects = 6;
      // DAVIS240C rates (0.4-0.9 Mev/s per camera, conventions.md C.4): the defaults (log
      // contrast 0.8, features from 10 px, C = 0.2) gave 1.4 Mev/s on the demo window; with
      // these the four full RPG twins give 0.35-0.75 Mev/s (results/twins/realism.md).
      o.texture.log_contrast = 0.6;
      o.texture.min_feature_px = 16.0;
      o.events.contrast_pos = o.events.contrast_neg = 0.25;
      break;
    case TwinFormat::kMvsec:
      o.scene.near_m = 1.0;
      o.scene.num_objects = 10;
      break;
    case TwinFormat::kDsec:
      o.scene.near_m = 2.0;
      // Street surfaces: larger, lower-contrast features than tabletop objects, and a higher
      // threshold for the Prophesee Gen3.1 at DSEC's biases (not published; 0.3 keeps a driving
      // twin at a few Mev/s per camera, see results/twins/realism.md).
      o.texture.coverage = 0.8;
      o.texture.min_feature_px = 40.0;
      o.texture.log_contrast = 0.6;
      o.events.contrast_pos = o.events.contrast_neg = 0.3;
      break;
  }
  return o;
}

std::string ResolveDataDir(const TwinOptions& options) {
  if (!options.data_dir.empty()) return options.data_dir;
  if (const char* env = std::getenv("TSB_SHARED_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return TSB_SHARED_DATA_DIR;
}

namespace {

constexpr const char* kTwinYaml = "twin.yaml";
constexpr const char* kKnotsFile = "twin_knots.txt";
constexpr int kFormatVersion = 1;

std::string Fmt(double v) { return fmt::format("{}", v); }

// Full-precision TUM text (stamps exact, values shortest round-trip).
std::string KnotsText(const Trajectory& t) {
  std::string s = "# spline knots of a digital twin: t tx ty tz qx qy qz qw (T_world_left), full precision\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    Eigen::Quaterniond q(t.pose(i).linear());
    q.normalize();
    const Vec3 p = t.pose(i).translation();
    s += fmt::format("{} {} {} {} {} {} {} {}\n", FormatStampSec(t.stamp_ns(i)), p.x(), p.y(), p.z(), q.x(), q.y(), q.z(),
                     q.w());
  }
  return s;
}

int64_t ParseStamp(const YAML::Node& n, const std::string& file, const std::string& key) {
  TSB_ENSURE(n && n.IsScalar(), DataError, "{}: missing key '{}'", file, key);
  int64_t t = 0;
  TSB_ENSURE(ParseSecondsToNs(n.Scalar(), &t), DataError, "{}: key '{}' = '{}' is not a time in seconds", file, key,
             n.Scalar());
  return t;
}

struct Setup {
  const TwinPreset* preset = nullptr;
  std::string data_dir;
  std::vector<std::string> calib_files;
  StereoRig rig;
  std::string traj_file;
  int64_t w0 = 0, w1 = 0;  // evaluation window
  int64_t s0 = 0, s1 = 0;  // simulated span
  Trajectory knots;
  std::string knots_text;
  Se3Spline spline;
  std::vector<SimCamera> cams;
  Scene scene;
  int64_t a0 = 0, a1 = 0;  // anchor span (scene, survey)
};

StereoRig LoadPresetRig(const TwinPreset& p, const std::vector<std::string>& files) {
  switch (p.format) {
    case TwinFormat::kRpg:
      return LoadEsvoCalibration(files.at(0), files.at(1));
    case TwinFormat::kMvsec:
      return LoadKalibrCamchain(files.at(0));
    case TwinFormat::kDsec:
      return LoadDsecCamToCam(files.at(0));
  }
  TSB_ASSERT(false);
}

Setup MakeSetup(const TwinOptions& o) {
  CheckOptions(o, "");
  Setup s;
  s.preset = &FindTwinPreset(o.preset);
  const TwinPreset& p = *s.preset;
  s.data_dir = ResolveDataDir(o);
  TSB_ENSURE(DirExists(s.data_dir), IoError,
             "shared data directory '{}' not found (set data_dir or $TSB_SHARED_DATA_DIR)", s.data_dir);
  for (const auto& f : p.calibration) s.calib_files.push_back(JoinPath(s.data_dir, f));
  s.rig = LoadPresetRig(p, s.calib_files);
  s.traj_file = JoinPath(s.data_dir, p.trajectory);
  const Trajectory source = ReadTum(s.traj_file);
  if (!p.window_yaml.empty()) {
    const std::string wf = JoinPath(s.data_dir, p.window_yaml);
    const YAML::Node w = LoadYamlFile(wf);
    s.w0 = ParseStamp(w["start_time_sec"], wf, "start_time_sec");
    s.w1 = ParseStamp(w["end_time_sec"], wf, "end_time_sec");
  } else {
    s.w0 = source.t_begin_ns() + SecToNs(p.window_start_s);
    s.w1 = p.window_end_s < 0.0 ? source.t_end_ns() : source.t_begin_ns() + SecToNs(p.window_end_s);
  }
  s.w0 = std::max(s.w0, source.t_begin_ns());
  s.w1 = std::min(s.w1, source.t_end_ns());
  TSB_ENSURE(s.w1 > s.w0, DataError, "{}: the window of preset {} holds no motion", s.traj_file, p.name);
  s.s0 = s.w0 + SecToNs(o.start_s);
  s.s1 = o.duration_s < 0.0 ? s.w1 : std::min(source.t_end_ns(), s.s0 + SecToNs(o.duration_s));
  TSB_ENSURE(s.s1 > s.s0, ConfigError, "simulated span is empty: start_s = {} s is past the end of the {:.3f} s window",
             o.start_s, NsToSec(s.w1 - s.w0));
  if (o.duration_s > 0.0 && s.s1 < s.s0 + SecToNs(o.duration_s)) {
    LogInfo("simulate {}: duration_s = {} s runs past the end of the trajectory {}; simulating the {:.3f} s up to it",
            p.name, o.duration_s, s.traj_file, NsToSec(s.s1 - s.s0));
  }
  // Knots: the source around the union of window and span (+2 s and >= 10 poses each side); the
  // spline is built from their full-precision text, exactly as LoadTwinGroundTruth rebuilds it.
  s.a0 = std::min(s.w0, s.s0);
  s.a1 = std::max(s.w1, s.s1);
  const auto& st = source.stamps_ns();
  std::size_t i0 = static_cast<std::size_t>(std::lower_bound(st.begin(), st.end(), s.a0 - 2 * kNsPerSec) - st.begin());
  std::size_t ia = static_cast<std::size_t>(std::lower_bound(st.begin(), st.end(), s.a0) - st.begin());
  i0 = std::min(i0, ia >= 10 ? ia - 10 : 0);
  std::size_t i1 = static_cast<std::size_t>(std::upper_bound(st.begin(), st.end(), s.a1 + 2 * kNsPerSec) - st.begin());
  std::size_t ib = static_cast<std::size_t>(std::upper_bound(st.begin(), st.end(), s.a1) - st.begin());
  i1 = std::max(i1, std::min(st.size(), ib + 10));
  Trajectory slice;
  for (std::size_t i = i0; i < i1; ++i) slice.Push(st[i], source.pose(i));
  s.knots_text = KnotsText(slice);
  s.knots = ParseTum(s.knots_text, kKnotsFile);
  s.spline = Se3Spline(s.knots);
  // Cameras on their raw grids.
  SimCamera left, right;
  left.rays = RayTable::FromCamera(s.rig.left);
  right.rays = RayTable::FromCamera(s.rig.right);
  right.T_left_cam = s.rig.T_right_left.inverse();
  s.cams = {left, right};
  // Scene around the source poses of the anchor span (independent of the simulated sub-span).
  std::vector<SE3> path;
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (st[i] >= s.a0 && st[i] <= s.a1) path.push_back(source.pose(i));
  }
  path.insert(path.begin(), s.spline.Pose(s.a0));
  path.push_back(s.spline.Pose(s.a1));
  s.scene = BuildScene(p.scene, path, o.scene, static_cast<uint64_t>(o.scene_seed), o.texture.count);
  return s;
}

int SurveyStride(const RayTable& r) { return std::max(4, r.width / 80); }

int64_t SurveyStep(const Setup& s) {
  // At the ground-truth rate (mocap jitter included), at least every 40 ms.
  const int64_t dt = (s.knots.t_end_ns() - s.knots.t_begin_ns()) / static_cast<int64_t>(std::max<std::size_t>(1, s.knots.size() - 1));
  return std::clamp<int64_t>(dt, kNsPerMs, 40 * kNsPerMs);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::llround(q * (v.size() - 1)))];
}

RateStats Rates(const CameraSimStats& c, int64_t span_ns) {
  RateStats r;
  for (int64_t n : c.counts_10ms) r.events += n;
  // Full 10 ms windows only.
  const std::size_t full = static_cast<std::size_t>(span_ns / (10 * kNsPerMs));
  std::vector<double> v;
  for (std::size_t i = 0; i < std::min(full, c.counts_10ms.size()); ++i) v.push_back(static_cast<double>(c.counts_10ms[i]));
  while (v.size() < full) v.push_back(0.0);
  r.median_10ms = Quantile(v, 0.5);
  r.p05_10ms = Quantile(v, 0.05);
  r.p95_10ms = Quantile(v, 0.95);
  r.max_10ms = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  r.mean_rate_evs = span_ns > 0 ? static_cast<double>(r.events) / NsToSec(span_ns) : 0.0;
  return r;
}

// ---- YAML of the rig and the scene ---------------------------------------------------------
void EmitCamera(YAML::Emitter& y, const CameraIntrinsics& c) {
  y << YAML::BeginMap;
  y << YAML::Key << "width" << YAML::Value << c.width << YAML::Key << "height" << YAML::Value << c.height;
  y << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << YAML::BeginSeq << Fmt(c.fx) << Fmt(c.fy) << Fmt(c.cx)
    << Fmt(c.cy) << YAML::EndSeq;
  y << YAML::Key << "model" << YAML::Value << EnumToString(c.model, DistortionModelNames());
  y << YAML::Key << "dist" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double d : c.dist) y << Fmt(d);
  y << YAML::EndSeq << YAML::EndMap;
}

template <typename M>
void EmitMatrix(YAML::Emitter& y, const char* key, const M& m) {
  y << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int r = 0; r < m.rows(); ++r) {
    for (int c = 0; c < m.cols(); ++c) y << Fmt(m(r, c));
  }
  y << YAML::EndSeq;
}

std::vector<double> Doubles(const YAML::Node& n, const std::string& file, const std::string& key, std::size_t count) {
  TSB_ENSURE(n && n.IsSequence() && n.size() == count, DataError, "{}: key '{}' must list {} numbers", file, key, count);
  std::vector<double> v;
  for (const auto& x : n) {
    double d;
    TSB_ENSURE(x.IsScalar() && ParseDouble(x.Scalar(), &d), DataError, "{}: key '{}' holds a non-number", file, key);
    v.push_back(d);
  }
  return v;
}

CameraIntrinsics ReadCamera(const YAML::Node& n, const std::string& file, const std::string& key) {
  TSB_ENSURE(n && n.IsMap(), DataError, "{}: missing key '{}'", file, key);
  CameraIntrinsics c;
  c.width = n["width"].as<int>();
  c.height = n["height"].as<int>();
  const auto k = Doubles(n["intrinsics"], file, key + ".intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  c.model = EnumFromString<DistortionModel, DataError>(n["model"].as<std::string>(), DistortionModelNames(), file + ": " + key + ".model");
  const auto d = Doubles(n["dist"], file, key + ".dist", 5);
  for (int i = 0; i < 5; ++i) c.dist[static_cast<std::size_t>(i)] = d[static_cast<std::size_t>(i)];
  return c;
}

template <int R, int C>
Eigen::Matrix<double, R, C> ReadMatrix(const YAML::Node& n, const std::string& file, const std::string& key) {
  const auto v = Doubles(n, file, key, static_cast<std::size_t>(R * C));
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) m(r, c) = v[static_cast<std::size_t>(r * C + c)];
  }
  return m;
}

void EmitRig(YAML::Emitter& y, const StereoRig& rig) {
  y << YAML::Key << "rig" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "left" << YAML::Value;
  EmitCamera(y, rig.left);
  y << YAML::Key << "right" << YAML::Value;
  EmitCamera(y, rig.right);
  EmitMatrix(y, "R_rect_left", rig.R_rect_left);
  EmitMatrix(y, "R_rect_right", rig.R_rect_right);
  EmitMatrix(y, "P_left", rig.P_left);
  EmitMatrix(y, "P_right", rig.P_right);
  EmitMatrix(y, "T_right_left", rig.T_right_left.matrix());
  y << YAML::Key << "rect_width" << YAML::Value << rig.rect_width << YAML::Key << "rect_height" << YAML::Value
    << rig.rect_height;
  y << YAML::Key << "source" << YAML::Value << rig.source;
  y << YAML::EndMap;
}

StereoRig ReadRig(const YAML::Node& n, const std::string& file) {
  TSB_ENSURE(n && n.IsMap(), DataError, "{}: missing key 'rig'", file);
  StereoRig rig;
  rig.left = ReadCamera(n["left"], file, "rig.left");
  rig.right = ReadCamera(n["right"], file, "rig.right");
  rig.R_rect_left = ReadMatrix<3, 3>(n["R_rect_left"], file, "rig.R_rect_left");
  rig.R_rect_right = ReadMatrix<3, 3>(n["R_rect_right"], file, "rig.R_rect_right");
  rig.P_left = ReadMatrix<3, 4>(n["P_left"], file, "rig.P_left");
  rig.P_right = ReadMatrix<3, 4>(n["P_right"], file, "rig.P_right");
  rig.T_right_left.matrix() = ReadMatrix<4, 4>(n["T_right_left"], file, "rig.T_right_left");
  rig.rect_width = n["rect_width"].as<int>();
  rig.rect_height = n["rect_height"].as<int>();
  if (n["source"]) rig.source = n["source"].as<std::string>();
  return rig;
}

void EmitScene(YAML::Emitter& y, const Scene& s) {
  y << YAML::Key << "scene" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "kind" << YAML::Value << s.kind;
  y << YAML::Key << "sky_log" << YAML::Value << Fmt(s.sky_log);
  y << YAML::Key << "near_m" << YAML::Value << Fmt(s.near_m);
  y << YAML::Key << "plane_fields" << YAML::Value
    << "name ox oy oz ux uy uz vx vy vz size_u size_v texture texel_m tex_u0 tex_v0 log_gain contrast";
  y << YAML::Key << "planes" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : s.planes) {
    y << YAML::Flow << YAML::BeginSeq << p.name;
    for (double v : {p.origin.x(), p.origin.y(), p.origin.z(), p.axis_u.x(), p.axis_u.y(), p.axis_u.z(), p.axis_v.x(),
                     p.axis_v.y(), p.axis_v.z(), p.size_u, p.size_v}) {
      y << Fmt(v);
    }
    y << p.texture;
    for (double v : {p.texel_m, p.tex_u0, p.tex_v0, p.log_gain, p.contrast}) y << Fmt(v);
    y << YAML::EndSeq;
  }
  y << YAML::EndSeq << YAML::EndMap;
}

Scene ReadScene(const YAML::Node& n, const std::string& file) {
  TSB_ENSURE(n && n.IsMap() && n["planes"] && n["planes"].IsSequence(), DataError, "{}: missing key 'scene.planes'", file);
  Scene s;
  s.kind = n["kind"].as<std::string>();
  ParseDouble(n["sky_log"].as<std::string>(), &s.sky_log);
  ParseDouble(n["near_m"].as<std::string>(), &s.near_m);
  std::size_t k = 0;
  for (const auto& row : n["planes"]) {
    TSB_ENSURE(row.IsSequence() && row.size() == 18, DataError, "{}: scene.planes[{}] must have 18 fields", file, k);
    double v[18];
    for (int i = 1; i < 18; ++i) {
      TSB_ENSURE(ParseDouble(row[i].Scalar(), &v[i]), DataError, "{}: scene.planes[{}][{}] is not a number", file, k, i);
    }
    ScenePlane p;
    p.name = row[0].Scalar();
    p.origin = Vec3(v[1], v[2], v[3]);
    p.axis_u = Vec3(v[4], v[5], v[6]);
    p.axis_v = Vec3(v[7], v[8], v[9]);
    p.size_u = v[10];
    p.size_v = v[11];
    p.texture = static_cast<int>(v[12]);
    p.texel_m = v[13];
    p.tex_u0 = v[14];
    p.tex_v0 = v[15];
    p.log_gain = v[16];
    p.contrast = v[17];
    s.planes.push_back(p);
    ++k;
  }
  return s;
}

void EmitSurvey(YAML::Emitter& y, const SurveyResult& r) {
  y << YAML::Key << "survey" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "frames" << YAML::Value << r.frames;
  for (const auto& [k, v] : std::vector<std::pair<const char*, double>>{{"min_depth_m", r.min_depth_m},
                                                                         {"p01_depth_m", r.p01_depth_m},
                                                                         {"median_depth_m", r.median_depth_m},
                                                                         {"p99_depth_m", r.p99_depth_m},
                                                                         {"max_depth_m", r.max_depth_m},
                                                                         {"max_nohit_fraction", r.max_nohit_fraction},
                                                                         {"mean_nohit_fraction", r.mean_nohit_fraction},
                                                                         {"max_flow_px_s", r.max_flow_px_s},
                                                                         {"p99_frame_max_flow_px_s", r.p99_flow_px_s},
                                                                         {"median_flow_px_s", r.median_flow_px_s},
                                                                         {"mean_flow_px_s", r.mean_flow_px_s}}) {
    y << YAML::Key << k << YAML::Value << Fmt(v);
  }
  y << YAML::EndMap;
}

void EmitRates(YAML::Emitter& y, const char* key, const RateStats& r, const CameraSimStats& c) {
  y << YAML::Key << key << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "events" << YAML::Value << r.events;
  y << YAML::Key << "signal_events" << YAML::Value << c.signal_events;
  y << YAML::Key << "noise_events" << YAML::Value << c.noise_events;
  y << YAML::Key << "refractory_dropped" << YAML::Value << c.refractory_dropped;
  y << YAML::Key << "mean_rate_evs" << YAML::Value << Fmt(r.mean_rate_evs);
  y << YAML::Key << "events_per_10ms" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "p05"
    << YAML::Value << Fmt(r.p05_10ms) << YAML::Key << "median" << YAML::Value << Fmt(r.median_10ms) << YAML::Key << "p95"
    << YAML::Value << Fmt(r.p95_10ms) << YAML::Key << "max" << YAML::Value << Fmt(r.max_10ms) << YAML::EndMap;
  y << YAML::Key << "pixel_renders" << YAML::Value << c.pixel_renders;
  y << YAML::Key << "aliased_pixel_renders" << YAML::Value << c.aliased_renders;
  y << YAML::Key << "max_texel_px" << YAML::Value << Fmt(c.max_texel_px);
  y << YAML::EndMap;
}

uint64_t DirBytes(const std::string& dir, std::vector<std::string>* files) {
  uint64_t total = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    total += e.file_size();
    files->push_back(std::filesystem::relative(e.path(), dir).string());
  }
  std::sort(files->begin(), files->end());
  return total;
}

void RectDepth(const Scene& scene, const RayTable& rays, const SE3& T_world_rect, cv::Mat* depth, cv::Mat* disparity,
               double fb, ThreadPool* pool) {
  std::vector<double> z;
  RenderDepth(scene, rays, T_world_rect, &z, nullptr, pool);
  depth->create(rays.height, rays.width, CV_64FC1);
  std::copy(z.begin(), z.end(), depth->ptr<double>(0));
  if (disparity != nullptr) {
    disparity->create(rays.height, rays.width, CV_64FC1);
    double* d = disparity->ptr<double>(0);
    for (std::size_t i = 0; i < z.size(); ++i) d[i] = z[i] > 0.0 ? fb / z[i] : 0.0;
  }
}

RayTable RectRays(const StereoRig& rig) {
  return RayTable::Pinhole(rig.rect_width, rig.rect_height, rig.P_left(0, 0), rig.P_left(1, 1), rig.P_left(0, 2),
                           rig.P_left(1, 2));
}

}  // namespace

TwinResult SimulateTwin(const std::string& preset, const std::string& out_dir, const std::string& overrides_yaml) {
  TwinOptions o = PresetOptions(preset);
  if (!overrides_yaml.empty()) {
    YAML::Node n;
    try {
      n = YAML::Load(overrides_yaml);
    } catch (const YAML::Exception& e) {
      TSB_THROW(ConfigError, "twin overrides are not valid YAML: {}", e.what());
    }
    LoadOptions(n, &o);
    TSB_ENSURE(o.preset == preset, ConfigError, "twin overrides must not change the preset ({} -> {})", preset, o.preset);
  }
  return SimulateTwin(o, out_dir);
}

TwinResult SimulateTwin(const TwinOptions& options, const std::string& out_dir) {
  const int64_t wall0 = WallNs();
  Setup s = MakeSetup(options);
  const TwinPreset& p = *s.preset;
  ThreadPool pool(options.threads);
  TwinResult res;
  res.dir = out_dir;
  res.preset = p.name;
  res.t_begin_ns = s.s0;
  res.t_end_ns = s.s1;
  LogInfo("simulate {}: {} x {} stereo, span {} .. {} ({:.2f} s), {} planes", p.name, s.rig.left.width,
          s.rig.left.height, FormatStampSec(s.s0), FormatStampSec(s.s1), NsToSec(s.s1 - s.s0), s.scene.planes.size());
  // Geometric survey of the anchor span: nearest distance of every plane (texture scales),
  // depth range, visibility, image speed.
  LogDebug("simulate {}: setup {:.2f} s", p.name, NsToSec(WallNs() - wall0));
  const auto setting_up = [&] { return "while setting up " + p.name; };
  ThrowIfInterrupted(setting_up);
  res.survey = SurveyScene(s.scene, s.cams, s.spline, s.a0, s.a1, SurveyStep(s), SurveyStride(s.cams[0].rays), &pool);
  ThrowIfInterrupted(setting_up);
  LogDebug("simulate {}: survey ({} frames) done at {:.2f} s", p.name, res.survey.frames, NsToSec(WallNs() - wall0));
  const double alpha_min = std::min(s.cams[0].rays.alpha_min, s.cams[1].rays.alpha_min);
  const int tex_n = 1 << options.texture.size_log2;
  // Distances observed at sampled instants can dip in between: 10% margin.
  std::vector<double> near = res.survey.plane_near_m;
  for (double& d : near) d *= 0.9;
  AssignTextureScales(&s.scene, near, alpha_min, options.texture.texel_px, tex_n,
                      std::max(options.scene.near_m, res.survey.median_depth_m));
  std::vector<Texture> textures;
  for (int k = 0; k < options.texture.count; ++k) {
    textures.push_back(Texture::Generate(options.texture, HashKeys(static_cast<uint64_t>(options.texture_seed), static_cast<uint64_t>(k)), &pool));
    ThrowIfInterrupted(setting_up);
  }
  LogDebug("simulate {}: textures done at {:.2f} s", p.name, NsToSec(WallNs() - wall0));
  const double z_near = std::max(0.02, 0.8 * res.survey.min_depth_m);
  EventSimulator sim(s.scene, &textures, s.spline, s.cams, options.events, options.render, options.texture.texel_px,
                     z_near, static_cast<uint64_t>(options.noise_seed), options.threads);
  // Writer of the dataset's layout.
  MakeDirs(out_dir);
  std::unique_ptr<StereoEventWriter> writer;
  switch (p.format) {
    case TwinFormat::kRpg:
      writer = MakeRpgWriter(out_dir, s.rig);
      break;
    case TwinFormat::kMvsec:
      writer = MakeMvsecWriter(out_dir, p.sequence_name, s.rig);
      break;
    case TwinFormat::kDsec: {
      DsecWriteOptions w;
      w.compress = options.output.compress;
      w.blosc_clevel = options.output.blosc_clevel;
      w.t_offset_us = s.s0 / kNsPerUs;
      writer = MakeDsecWriter(out_dir, s.rig, w);
      break;
    }
  }
  StereoEvents buffer;
  auto flush = [&]() {
    if (buffer.left.empty() && buffer.right.empty()) return;
    writer->Append(buffer);
    buffer.clear();
  };
  Progress progress("simulate " + p.name);
  const double span_s = NsToSec(s.s1 - s.s0);
  sim.Run(
      s.s0, s.s1,
      [&](const std::vector<EventArray>& chunk) {
        ThrowIfInterrupted([&] { return "while simulating " + p.name; });
        buffer.left.Append(chunk[0], 0, chunk[0].size());
        buffer.right.Append(chunk[1], 0, chunk[1].size());
        if (static_cast<int>(std::max(buffer.left.size(), buffer.right.size())) >= options.output.flush_events) flush();
      },
      [&](int64_t t, const SimStats& st) {
        int64_t n = 0;
        for (const auto& c : st.cameras) {
          for (int64_t v : c.counts_10ms) n += v;
        }
        const double done = NsToSec(t - s.s0);
        progress.Update(done / span_s, fmt::format("t = {:.2f} / {:.2f} s  {:.2f} M events  {:.2f} Mev/s wall", done,
                                                   span_s, n * 1e-6, n * 1e-6 / std::max(1e-9, NsToSec(WallNs() - wall0))));
      });
  flush();
  writer->Close();
  LogDebug("simulate {}: events done at {:.2f} s", p.name, NsToSec(WallNs() - wall0));
  res.sim = sim.stats();
  res.left = Rates(res.sim.cameras[0], s.s1 - s.s0);
  res.right = Rates(res.sim.cameras[1], s.s1 - s.s0);
  // Ground truth: the source poses inside the span (the spline passes through them exactly); a
  // span shorter than the GT period gets the bracketing source poses too.
  Trajectory gt;
  std::size_t g0 = s.knots.size(), g1 = 0;
  for (std::size_t i = 0; i < s.knots.size(); ++i) {
    if (s.knots.stamp_ns(i) >= s.s0 && s.knots.stamp_ns(i) <= s.s1) {
      g0 = std::min(g0, i);
      g1 = std::max(g1, i + 1);
    }
  }
  if (g0 >= g1 || g1 - g0 < 2) {
    const auto& st = s.knots.stamps_ns();
    g0 = static_cast<std::size_t>(std::upper_bound(st.begin(), st.end(), s.s0) - st.begin());
    g0 = g0 > 0 ? g0 - 1 : 0;
    g1 = std::min(st.size(), static_cast<std::size_t>(std::lower_bound(st.begin(), st.end(), s.s1) - st.begin()) + 1);
  }
  for (std::size_t i = g0; i < g1; ++i) gt.Push(s.knots.stamp_ns(i), s.spline.Pose(s.knots.stamp_ns(i)));
  TSB_ENSURE(gt.size() >= 2, DataError, "simulated span {} .. {} holds fewer than 2 ground-truth poses",
             FormatStampSec(s.s0), FormatStampSec(s.s1));
  WriteTum(JoinPath(out_dir, "groundtruth.txt"), gt);
  if (p.format == TwinFormat::kMvsec) WriteMvsecGt(JoinPath(out_dir, p.sequence_name + "_gt.hdf5"), gt);
  WriteFileAtomic(JoinPath(out_dir, kKnotsFile), s.knots_text);
  // Disparity range from the rectified ground truth (every 100 ms, every 2nd pixel): exact order
  // statistics by radix selection over passes that render the same depth maps again, so memory
  // does not grow with the span (SelectRanks).
  {
    const RayTable rect = RectRays(s.rig);
    const double fb = s.rig.FocalBaseline();
    const SE3 T_left_rect = s.rig.T_left_rectleft();
    res.depth_min_m = std::numeric_limits<double>::infinity();
    auto disparities = [&](auto&& f) {
      cv::Mat depth;
      for (int64_t t = s.s0; t <= s.s1; t += 100 * kNsPerMs) {
        RectDepth(s.scene, rect, s.spline.Pose(t) * T_left_rect, &depth, nullptr, fb, &pool);
        for (int y = 0; y < depth.rows; y += 2) {
          for (int x = 0; x < depth.cols; x += 2) {
            const double z = depth.at<double>(y, x);
            if (z <= 0.0) continue;
            const double d = fb / z;
            res.depth_min_m = std::min(res.depth_min_m, z);  // the same on every pass
            res.depth_max_m = std::max(res.depth_max_m, z);
            f(d);
          }
        }
      }
    };
    // Ranks of the sorted samples: p01 = [0.01 (n - 1)], median = [n / 2], p99 = [0.99 (n - 1)].
    const RankSelection sel = SelectRanks(disparities, [](uint64_t n) {
      if (n == 0) return std::vector<uint64_t>{};
      return std::vector<uint64_t>{static_cast<uint64_t>(0.01 * static_cast<double>(n - 1)), n / 2,
                                   static_cast<uint64_t>(0.99 * static_cast<double>(n - 1))};
    });
    if (sel.count > 0) {
      // fb / z is decreasing in z and the rounded division keeps that order, so the extreme
      // disparities are exactly those of the extreme depths.
      res.disparity_min = fb / res.depth_max_m;
      res.disparity_max = fb / res.depth_min_m;
      res.disparity_p01 = sel.values[0];
      res.disparity_median = sel.values[1];
      res.disparity_p99 = sel.values[2];
    }
  }
  res.generation_s = NsToSec(WallNs() - wall0);
  // twin.yaml: everything needed to reproduce and to score against the twin.
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "format_version" << YAML::Value << kFormatVersion;
  y << YAML::Key << "preset" << YAML::Value << p.name;
  y << YAML::Key << "description" << YAML::Value << p.description;
  y << YAML::Key << "format" << YAML::Value << EnumToString(p.format, TwinFormatNames());
  y << YAML::Key << "options" << YAML::Value << YAML::Load(OptionsToYaml(options));
  y << YAML::Key << "source" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "calibration" << YAML::Value << YAML::Flow << s.calib_files;
  y << YAML::Key << "trajectory" << YAML::Value << s.traj_file;
  y << YAML::Key << "window_begin_s" << YAML::Value << FormatStampSec(s.w0);
  y << YAML::Key << "window_end_s" << YAML::Value << FormatStampSec(s.w1);
  y << YAML::EndMap;
  y << YAML::Key << "simulated" << YAML::Value << YAML::BeginMap;
  y << YAML::Key << "t_begin_s" << YAML::Value << FormatStampSec(s.s0);
  y << YAML::Key << "t_end_s" << YAML::Value << FormatStampSec(s.s1);
  y << YAML::Key << "anchor_begin_s" << YAML::Value << FormatStampSec(s.a0);
  y << YAML::Key << "anchor_end_s" << YAML::Value << FormatStampSec(s.a1);
  if (p.format == TwinFormat::kDsec) y << YAML::Key << "t_offset_us" << YAML::Value << (s.s0 / kNsPerUs);
  y << YAML::Key << "knots" << YAML::Value << kKnotsFile;
  y << YAML::Key << "groundtruth" << YAML::Value << "groundtruth.txt";
  y << YAML::Key << "groundtruth_poses" << YAML::Value << static_cast<int64_t>(gt.size());
  y << YAML::Key << "texture_period_texels" << YAML::Value << tex_n;
  y << YAML::Key << "z_near_bound_m" << YAML::Value << Fmt(z_near);
  y << YAML::EndMap;
  EmitRig(y, s.rig);
  EmitScene(y, s.scene);
  EmitSurvey(y, res.survey);
  y << YAML::Key << "stats" << YAML::Value << YAML::BeginMap;
  EmitRates(y, "left", res.left, res.sim.cameras[0]);
  EmitRates(y, "right", res.right, res.sim.cameras[1]);
  y << YAML::Key << "render_steps" << YAML::Value << res.sim.steps;
  y << YAML::Key << "tile_renders" << YAML::Value << res.sim.tile_renders;
  y << YAML::Key << "max_flow_bound_px_s" << YAML::Value << Fmt(res.sim.max_flow_bound_px_s);
  y << YAML::Key << "disparity_px" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value
    << Fmt(res.disparity_min) << YAML::Key << "p01" << YAML::Value << Fmt(res.disparity_p01) << YAML::Key << "median"
    << YAML::Value << Fmt(res.disparity_median) << YAML::Key << "p99" << YAML::Value << Fmt(res.disparity_p99)
    << YAML::Key << "max" << YAML::Value << Fmt(res.disparity_max) << YAML::EndMap;
  y << YAML::Key << "rect_depth_m" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "min" << YAML::Value
    << Fmt(res.depth_min_m) << YAML::Key << "max" << YAML::Value << Fmt(res.depth_max_m) << YAML::EndMap;
  y << YAML::Key << "simulation_wall_s" << YAML::Value << Fmt(res.sim.wall_s);
  y << YAML::Key << "generation_wall_s" << YAML::Value << Fmt(res.generation_s);
  y << YAML::Key << "threads" << YAML::Value << options.threads;
  y << YAML::EndMap;
  y << YAML::EndMap;
  WriteFileAtomic(JoinPath(out_dir, kTwinYaml), std::string(y.c_str()) + "\n");
  res.bytes = DirBytes(out_dir, &res.files);
  progress.Finish(fmt::format("{} + {} events, {:.1f} MB in {}", res.left.events, res.right.events, res.bytes * 1e-6,
                              out_dir));
  return res;
}

TwinEstimate EstimateTwin(const TwinOptions& options) {
  Setup s = MakeSetup(options);
  TwinEstimate e;
  e.preset = s.preset->name;
  e.format = s.preset->format;
  e.width = s.rig.left.width;
  e.height = s.rig.left.height;
  e.duration_s = NsToSec(s.s1 - s.s0);
  // Texel sizes from a coarse survey of the anchor span (as SimulateTwin, coarser), then a
  // survey of the span weighting the image speed with the texture gradient at the sampled level.
  const int stride = 2 * SurveyStride(s.cams[0].rays);
  const SurveyResult near = SurveyScene(s.scene, s.cams, s.spline, s.a0, s.a1, 100 * kNsPerMs, stride);
  std::vector<double> nd = near.plane_near_m;
  for (double& d : nd) d *= 0.9;
  const double alpha_min = std::min(s.cams[0].rays.alpha_min, s.cams[1].rays.alpha_min);
  AssignTextureScales(&s.scene, nd, alpha_min, options.texture.texel_px, 1 << options.texture.size_log2,
                      std::max(options.scene.near_m, near.median_depth_m));
  // Per-level gradient of a proxy texture: the same options in a smaller period (same texel
  // statistics up to the largest features).
  TextureOptions proxy = options.texture;
  proxy.size_log2 = std::min(proxy.size_log2, 9);
  proxy.max_feature_frac =
      std::min(0.5, proxy.max_feature_frac * std::ldexp(1.0, options.texture.size_log2 - proxy.size_log2));
  const Texture t = Texture::Generate(proxy, HashKeys(static_cast<uint64_t>(options.texture_seed), 0));
  std::vector<double> g;
  for (int k = 0; k < t.levels(); ++k) g.push_back(t.MeanGradient(k));
  const SurveyResult r = SurveyScene(s.scene, s.cams, s.spline, s.s0, s.s1, 50 * kNsPerMs, stride, nullptr, &g,
                                     options.texture.texel_px);
  e.mean_flow_px_s = r.mean_flow_px_s;
  const SensorOptions sensor = options.events.Effective();
  const double c = 0.5 * (sensor.contrast_pos + sensor.contrast_neg);
  const double pixels = static_cast<double>(e.width) * e.height;
  const double per_cam = pixels * e.duration_s *
                             (r.mean_flow_gradient / (options.texture.texel_px * c) + sensor.shot_noise_hz + sensor.leak_hz) +
                         sensor.hot_pixels * 0.5 * (sensor.hot_pixel_hz_min + sensor.hot_pixel_hz_max) * e.duration_s;
  e.raw_expected_events = 2.0 * per_cam;
  // The survey's "log-intensity change / threshold" counts every texture ripple, but a pixel only
  // fires when the change since its last event reaches the threshold, so sub-threshold ripples
  // (small low-contrast features, C = 0.25 in RPG) give fewer events. Empirical factor per
  // dataset family: geometric mean of measured / raw over the full-length twins of seed 1 on disk
  // on 2026-12-15 (counts of `the_sean_bench info`, /work/tw/full; results/twins/README.md):
  // RPG box/monitor/bin/desk 0.441 0.326 0.359 0.405, MVSEC 1/2/3 0.502 0.555 0.527, DSEC 04a/b/e
  // 0.594 0.737 0.466. Calibrated estimate / measured over those twins: 0.80 .. 1.26.
  switch (s.preset->format) {
    case TwinFormat::kRpg: e.calibration = 0.380; break;
    case TwinFormat::kMvsec: e.calibration = 0.528; break;
    case TwinFormat::kDsec: e.calibration = 0.589; break;
  }
  e.expected_events = e.calibration * e.raw_expected_events;
  return e;
}

SE3 TwinGroundTruth::PoseRectLeft(int64_t t_ns) const { return spline_.Pose(t_ns) * rig_.T_left_rectleft(); }

void TwinGroundTruth::RenderRectifiedDepth(int64_t t_ns, cv::Mat* depth, cv::Mat* disparity) const {
  RectDepth(scene_, rect_rays_, PoseRectLeft(t_ns), depth, disparity, rig_.FocalBaseline(), nullptr);
}

TwinGroundTruth LoadTwinGroundTruth(const std::string& twin_dir) {
  const std::string file = JoinPath(twin_dir, kTwinYaml);
  TSB_ENSURE(FileExists(file), IoError, "{}: not a twin folder (no {})", twin_dir, kTwinYaml);
  YAML::Node n;
  try {
    n = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    TSB_THROW(DataError, "{}: invalid YAML: {}", file, e.what());
  }
  TSB_ENSURE(n["format_version"] && n["format_version"].as<int>() == kFormatVersion, DataError,
             "{}: unsupported twin format_version (expected {})", file, kFormatVersion);
  TwinGroundTruth g;
  try {
    g.rig_ = ReadRig(n["rig"], file);
    g.scene_ = ReadScene(n["scene"], file);
    g.t_begin_ns_ = ParseStamp(n["simulated"]["t_begin_s"], file, "simulated.t_begin_s");
    g.t_end_ns_ = ParseStamp(n["simulated"]["t_end_s"], file, "simulated.t_end_s");
  } catch (const YAML::Exception& e) {
    TSB_THROW(DataError, "{}: {}", file, e.what());
  }
  g.spline_ = Se3Spline(ReadTum(JoinPath(twin_dir, kKnotsFile)));
  g.rect_rays_ = RectRays(g.rig_);
  return g;
}

}  // namespace the_sean
