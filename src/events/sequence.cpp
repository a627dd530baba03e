// OpenSequence: format detection, calibration and ground-truth search, rectification maps, and
// the per-format event sources (layouts: README "Dataset layouts", datasets.md sections 1-3).

#include "the_sean/events/sequence.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "formats.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/log.hpp"

namespace the_sean {

namespace fs = std::filesystem;

namespace {

constexpr const char* kDataSuffix = "_data.hdf5";
/// Max |rectify_map.h5 - calibration LUT| [px] tolerated where both are defined.
constexpr double kRectifyMapTolPx = 0.5;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string StripSlash(std::string p) {
  while (p.size() > 1 && p.back() == '/') p.pop_back();
  return p;
}

std::string BaseName(const std::string& p) { return fs::path(StripSlash(p)).filename().string(); }

std::string ParentDir(const std::string& p) {
  const fs::path parent = fs::path(StripSlash(p)).parent_path();
  return parent.empty() ? "." : parent.string();
}

/// Files in `dir` whose names start with `prefix` and end with `suffix`, sorted.
std::vector<std::string> ListFiles(const std::string& dir, const std::string& prefix, const std::string& suffix) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file(ec) && name.size() >= prefix.size() + suffix.size() && name.rfind(prefix, 0) == 0 &&
        EndsWith(name, suffix)) {
      out.push_back(entry.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string JoinNames(const std::vector<std::string>& files) {
  std::string s;
  for (const auto& f : files) s += (s.empty() ? "" : ", ") + BaseName(f);
  return s;
}

/// The single *_data.hdf5 of an MVSEC folder.
std::string FindMvsecData(const std::string& dir) {
  const std::vector<std::string> data = ListFiles(dir, "", kDataSuffix);
  TSB_ENSURE(!data.empty(), DataError, "{}: no MVSEC *{} file in this folder", dir, kDataSuffix);
  TSB_ENSURE(data.size() == 1, DataError, "{}: {} MVSEC *{} files ({}); pass the one to use", dir, data.size(),
             kDataSuffix, JoinNames(data));
  return data[0];
}

std::string FormatName(DatasetFormat f) { return EnumToString(f, DatasetFormatNames()); }

StereoRig LoadCalibrationFile(const std::string& file) {
  const std::string base = BaseName(file);
  if (base.rfind("cam_to_cam", 0) == 0) return LoadDsecCamToCam(file);
  if (base.rfind("camchain", 0) == 0) return LoadKalibrCamchain(file);
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::BadFile&) {
    TSB_THROW(IoError, "{}: cannot open calibration file", file);
  } catch (const YAML::Exception& e) {
    TSB_THROW(DataError, "{}: invalid YAML: {}", file, e.what());
  }
  if (root.IsMap() && root["intrinsics"] && root["extrinsics"]) return LoadDsecCamToCam(file);
  if (root.IsMap() && root["cam0"] && root["cam1"]) return LoadKalibrCamchain(file);
  TSB_THROW(DataError,
            "{}: cannot tell the calibration format (expected a DSEC cam_to_cam.yaml with 'intrinsics'/'extrinsics', a "
            "Kalibr camchain with 'cam0'/'cam1', or a folder with left.yaml and right.yaml)",
            file);
}

/// rectify_map.h5 values as a RectificationMaps LUT: NaN outside [0, w-1] x [0, h-1] and where
/// not finite (the convention of BuildRectificationMaps). Checks agreement with `calib`.
void ApplyRectifyMap(const std::string& map_file, const std::string& calib_source, RectificationMaps* maps) {
  const internal::RectLut lut = internal::LoadDsecRectifyMap(map_file, maps->raw_width, maps->raw_height);
  const float nan_f = std::numeric_limits<float>::quiet_NaN();
  const double w1 = maps->rect_width - 1, h1 = maps->rect_height - 1;
  double max_diff = 0.0;
  std::size_t worst = 0;
  std::vector<float> xs(lut.x.size()), ys(lut.y.size());
  for (std::size_t i = 0; i < lut.x.size(); ++i) {
    const double xr = lut.x[i], yr = lut.y[i];
    const bool inside = xr >= 0.0 && xr <= w1 && yr >= 0.0 && yr <= h1;
    xs[i] = inside ? lut.x[i] : nan_f;
    ys[i] = inside ? lut.y[i] : nan_f;
    const float cx = maps->raw_to_rect_x[i], cy = maps->raw_to_rect_y[i];
    if (inside && std::isfinite(cx) && std::isfinite(cy)) {
      const double d = std::max(std::abs(xr - cx), std::abs(yr - cy));
      if (d > max_diff) {
        max_diff = d;
        worst = i;
      }
    }
  }
  const int wx = static_cast<int>(worst % static_cast<std::size_t>(maps->raw_width));
  const int wy = static_cast<int>(worst / static_cast<std::size_t>(maps->raw_width));
  TSB_ENSURE(max_diff <= kRectifyMapTolPx, DataError,
             "{}: disagrees with the calibration {} by {:.3f} px at raw pixel ({}, {}) (tolerance {} px): wrong "
             "calibration for this sequence?",
             map_file, calib_source, max_diff, wx, wy, kRectifyMapTolPx);
  LogDebug("{}: max |rectify_map - calibration LUT| = {:.2e} px", map_file, max_diff);
  maps->raw_to_rect_x = std::move(xs);
  maps->raw_to_rect_y = std::move(ys);
}

std::shared_ptr<const internal::RectLut> ToLut(const RectificationMaps& m) {
  auto lut = std::make_shared<internal::RectLut>();
  lut->width = m.raw_width;
  lut->height = m.raw_height;
  lut->x = m.raw_to_rect_x;
  lut->y = m.raw_to_rect_y;
  TSB_ASSERT(lut->x.size() == static_cast<std::size_t>(m.raw_width) * m.raw_height && lut->y.size() == lut->x.size());
  return lut;
}

}  // namespace

const EnumNames<DatasetFormat>& DatasetFormatNames() {
  static const EnumNames<DatasetFormat> names = {{DatasetFormat::kAuto, "auto"},
                                                 {DatasetFormat::kDsec, "dsec"},
                                                 {DatasetFormat::kMvsec, "mvsec"},
                                                 {DatasetFormat::kRpg, "rpg"}};
  return names;
}

DatasetFormat DetectFormat(const std::string& path) {
  const std::string p = StripSlash(path);
  if (FileExists(p) && !DirExists(p)) {
    if (EndsWith(p, kDataSuffix)) return DatasetFormat::kMvsec;
    TSB_THROW(DataError,
              "{}: cannot detect the dataset format of this file (an MVSEC recording is given as its *{} file; DSEC "
              "and RPG as their sequence folder)",
              p, kDataSuffix);
  }
  TSB_ENSURE(DirExists(p), IoError, "{}: no such file or directory", p);
  if (FileExists(JoinPath(p, "events/left/events.h5"))) return DatasetFormat::kDsec;
  if (FileExists(JoinPath(p, "events_left.txt"))) return DatasetFormat::kRpg;
  const std::vector<std::string> data = ListFiles(p, "", kDataSuffix);
  if (data.size() == 1) return DatasetFormat::kMvsec;
  TSB_ENSURE(data.empty(), DataError, "{}: {} MVSEC *{} files ({}); pass the one to use", p, data.size(), kDataSuffix,
             JoinNames(data));
  TSB_THROW(DataError,
            "{}: cannot detect the dataset format: expected a DSEC folder (events/left/events.h5), an MVSEC folder or "
            "file (*{}) or an RPG text folder (events_left.txt); or force it with --format dsec|mvsec|rpg",
            p, kDataSuffix);
}

StereoRig LoadCalibrationAuto(const std::string& path) {
  const std::string p = StripSlash(path);
  if (DirExists(p)) {
    const std::string l = JoinPath(p, "left.yaml"), r = JoinPath(p, "right.yaml");
    if (FileExists(l) && FileExists(r)) return LoadEsvoCalibration(l, r);
    if (FileExists(JoinPath(p, "cam_to_cam.yaml"))) return LoadDsecCamToCam(JoinPath(p, "cam_to_cam.yaml"));
    const std::vector<std::string> chains = ListFiles(p, "camchain", ".yaml");
    if (chains.size() == 1) return LoadKalibrCamchain(chains[0]);
    TSB_THROW(DataError,
              "{}: no calibration in this folder (expected left.yaml + right.yaml, cam_to_cam.yaml, or one "
              "camchain-*.yaml; found {} camchain files)",
              p, chains.size());
  }
  TSB_ENSURE(FileExists(p), IoError, "{}: calibration file not found", p);
  return LoadCalibrationFile(p);
}

Sequence OpenSequence(const std::string& path_in, const OpenOptions& options) {
  TSB_ENSURE(options.read_chunk_events > 0, ConfigError, "read_chunk_events must be > 0, got {}",
             options.read_chunk_events);
  const std::string path = StripSlash(path_in);
  Sequence seq;
  seq.path = path_in;
  seq.options = options;
  seq.format = options.format == DatasetFormat::kAuto ? DetectFormat(path) : options.format;
  TSB_ENSURE(FileExists(path) || DirExists(path), IoError, "{}: no such file or directory", path);

  std::string dir;           // folder holding the recording
  std::string default_gt;    // the dataset's own ground truth, if any
  bool default_gt_is_tum = true;
  std::vector<std::string> calib_tried;
  auto try_calib = [&](const std::string& f) {
    calib_tried.push_back(f);
    return FileExists(f);
  };

  switch (seq.format) {
    case DatasetFormat::kDsec: {
      TSB_ENSURE(DirExists(path), DataError, "{}: a DSEC sequence is a folder with events/{{left,right}}/events.h5",
                 path);
      dir = path;
      seq.name = BaseName(path);
      seq.events_left = JoinPath(dir, "events/left/events.h5");
      seq.events_right = JoinPath(dir, "events/right/events.h5");
      if (options.calib.empty()) {
        const std::string a = JoinPath(dir, "calibration/cam_to_cam.yaml");
        const std::string b = JoinPath(ParentDir(path), seq.name + "_calibration/cam_to_cam.yaml");
        if (try_calib(a)) {
          seq.calib_source = a;
        } else if (try_calib(b)) {
          seq.calib_source = b;
        }
        if (!seq.calib_source.empty()) seq.rig = LoadDsecCamToCam(seq.calib_source);
      }
      break;
    }
    case DatasetFormat::kMvsec: {
      std::string data = path;
      if (DirExists(path)) data = FindMvsecData(path);
      TSB_ENSURE(EndsWith(data, kDataSuffix), DataError, "{}: an MVSEC recording is a *{} file (or its folder)", data,
                 kDataSuffix);
      dir = ParentDir(data);
      const std::string base = BaseName(data);
      seq.name = base.substr(0, base.size() - std::string(kDataSuffix).size());
      seq.events_left = data;
      seq.events_right = data;
      const std::string gt = JoinPath(dir, seq.name + "_gt.hdf5");
      if (FileExists(gt)) {
        default_gt = gt;
        default_gt_is_tum = false;
      }
      if (options.calib.empty()) {
        const std::vector<std::string> chains = ListFiles(dir, "camchain-imucam-", ".yaml");
        TSB_ENSURE(chains.size() <= 1, DataError, "{}: {} camchain-imucam-*.yaml files ({}); pass one with --calib",
                   dir, chains.size(), JoinNames(chains));
        calib_tried.push_back(JoinPath(dir, "camchain-imucam-*.yaml"));
        if (chains.size() == 1) {
          seq.calib_source = chains[0];
          seq.rig = LoadKalibrCamchain(chains[0]);
        } else {
          const std::string l = JoinPath(dir, "left.yaml"), r = JoinPath(dir, "right.yaml");
          calib_tried.push_back(l + " + right.yaml");
          if (FileExists(l) && FileExists(r)) {
            seq.calib_source = l + " + " + r;
            seq.rig = LoadEsvoCalibration(l, r);
          }
        }
      }
      break;
    }
    case DatasetFormat::kRpg: {
      TSB_ENSURE(DirExists(path), DataError, "{}: an RPG text sequence is a folder with events_left.txt", path);
      dir = path;
      seq.name = BaseName(path);
      seq.events_left = JoinPath(dir, "events_left.txt");
      seq.events_right = JoinPath(dir, "events_right.txt");
      const std::string gt = JoinPath(dir, "groundtruth.txt");
      if (FileExists(gt)) default_gt = gt;
      if (options.calib.empty()) {
        const std::string l = JoinPath(dir, "calib/left.yaml"), r = JoinPath(dir, "calib/right.yaml");
        calib_tried.push_back(l + " + right.yaml");
        if (FileExists(l) && FileExists(r)) {
          seq.calib_source = l + " + " + r;
          seq.rig = LoadEsvoCalibration(l, r);
        }
      }
      break;
    }
    case DatasetFormat::kAuto: TSB_ASSERT(false);
  }

  if (!options.calib.empty()) {
    seq.rig = LoadCalibrationAuto(options.calib);
    seq.calib_source = options.calib;
  }
  if (seq.calib_source.empty()) {
    std::string tried;
    for (const auto& f : calib_tried) tried += (tried.empty() ? "" : ", ") + f;
    TSB_THROW(DataError, "{}: no calibration found for this {} sequence (looked for {}); pass --calib FILE", path,
              FormatName(seq.format), tried);
  }
  seq.rig.Validate(seq.calib_source);
  for (const std::string& f : {seq.events_left, seq.events_right}) {
    TSB_ENSURE(FileExists(f), IoError, "{}: missing events file of the {} sequence {}", f, FormatName(seq.format), path);
  }

  seq.rect_left = BuildLeftMaps(seq.rig);
  seq.rect_right = BuildRightMaps(seq.rig);
  if (seq.format == DatasetFormat::kDsec) {
    const std::string ml = JoinPath(ParentDir(seq.events_left), "rectify_map.h5");
    const std::string mr = JoinPath(ParentDir(seq.events_right), "rectify_map.h5");
    if (FileExists(ml)) {
      ApplyRectifyMap(ml, seq.calib_source, &seq.rect_left);
      seq.rectify_map_left = ml;
    }
    if (FileExists(mr)) {
      ApplyRectifyMap(mr, seq.calib_source, &seq.rect_right);
      seq.rectify_map_right = mr;
    }
  }

  if (!options.gt.empty()) {
    seq.gt = ReadTum(options.gt);
    seq.gt_source = options.gt;
  } else if (!default_gt.empty()) {
    seq.gt = default_gt_is_tum ? ReadTum(default_gt) : internal::LoadMvsecGt(default_gt);
    seq.gt_source = default_gt;
  } else if (FileExists(JoinPath(dir, "groundtruth.txt"))) {
    seq.gt = ReadTum(JoinPath(dir, "groundtruth.txt"));
    seq.gt_source = JoinPath(dir, "groundtruth.txt");
  }
  return seq;
}

namespace internal {

std::unique_ptr<StereoStreamSource> OpenSequenceEvents(const Sequence& seq, bool rectify) {
  const std::size_t chunk = static_cast<std::size_t>(seq.options.read_chunk_events);
  const StereoRig& rig = seq.rig;
  std::unique_ptr<CameraStream> l, r;
  switch (seq.format) {
    case DatasetFormat::kDsec:
      l = OpenDsecStream(seq.events_left, rig.left.width, rig.left.height, chunk);
      r = OpenDsecStream(seq.events_right, rig.right.width, rig.right.height, chunk);
      break;
    case DatasetFormat::kMvsec:
      l = OpenMvsecStream(seq.events_left, "davis/left/events", rig.left.width, rig.left.height, chunk);
      r = OpenMvsecStream(seq.events_right, "davis/right/events", rig.right.width, rig.right.height, chunk);
      break;
    case DatasetFormat::kRpg:
      l = OpenRpgStream(seq.events_left, rig.left.width, rig.left.height, chunk);
      r = OpenRpgStream(seq.events_right, rig.right.width, rig.right.height, chunk);
      break;
    case DatasetFormat::kAuto: TSB_THROW(InternalError, "OpenEvents on a sequence without a format");
  }
  std::shared_ptr<const RectLut> ll, rl;
  if (rectify) {
    TSB_ENSURE(seq.rect_left.raw_width == rig.left.width && seq.rect_right.raw_width == rig.right.width &&
                   seq.rect_left.raw_height == rig.left.height && seq.rect_right.raw_height == rig.right.height,
               InternalError, "{}: rectification maps do not match the sensor size", seq.path);
    ll = ToLut(seq.rect_left);
    rl = ToLut(seq.rect_right);
  }
  return std::make_unique<StereoStreamSource>(std::move(l), std::move(r), std::move(ll), std::move(rl), chunk);
}

}  // namespace internal

std::unique_ptr<StereoEventSource> Sequence::OpenEvents() const {
  return internal::OpenSequenceEvents(*this, options.rectify);
}

}  // namespace the_sean
