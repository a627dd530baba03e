#include "the_sean/eval/map_export.hpp"

#include <fmt/format.h>
#include <png.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {

namespace {
// Little-endian bytes of a 32-bit value, whatever the host order.
void PutLe32(uint32_t v, std::string* out) {
  for (int b = 0; b < 4; ++b) out->push_back(static_cast<char>((v >> (8 * b)) & 0xffu));
}
void PutFloat(float f, std::string* out) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutLe32(v, out);
}
}  // namespace

std::string MapPly(const ReferenceMap& map) {
  const std::size_t n = map.points_ref.size();
  TSB_ENSURE(map.inv_depth_variance.size() == n && map.age.size() == n, InternalError,
             "reference map with {} points has {} variances and {} ages", n, map.inv_depth_variance.size(),
             map.age.size());
  std::string s = fmt::format(
      "ply\nformat binary_little_endian 1.0\n"
      "comment the_sean_bench published map at t = {} s; x y z in the estimator world [m]\n"
      "element vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float inv_depth\nproperty float inv_depth_sigma\nproperty int age\nend_header\n",
      FormatStampSec(map.t_ns), n);
  s.reserve(s.size() + 24 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = map.points_ref[i];
    const Vec3 w = map.T_world_ref * p;
    for (int k = 0; k < 3; ++k) PutFloat(static_cast<float>(w[k]), &s);
    PutFloat(static_cast<float>(1.0 / p.z()), &s);
    PutFloat(std::sqrt(std::max(0.0f, map.inv_depth_variance[i])), &s);
    PutLe32(static_cast<uint32_t>(static_cast<int32_t>(map.age[i])), &s);
  }
  return s;
}

cv::Mat MapOverlay(const ReferenceMap& map, const cv::Mat& ts, const Mat34& P_left, double inv_depth_min,
                   double inv_depth_max) {
  TSB_ENSURE(ts.type() == CV_8UC1 && !ts.empty(), InternalError, "map overlay needs an 8-bit time surface");
  TSB_ENSURE(inv_depth_max > inv_depth_min, InternalError, "map overlay: inverse depth range [{}, {}]",
             inv_depth_min, inv_depth_max);
  cv::Mat out;
  cv::cvtColor(ts, out, cv::COLOR_GRAY2BGR);
  // Jet colours of the 256 levels (OpenCV's COLORMAP_JET on a 1 x 256 ramp), built once.
  static const cv::Mat jet = [] {
    cv::Mat ramp(1, 256, CV_8UC1), colours;
    for (int i = 0; i < 256; ++i) ramp.at<uint8_t>(0, i) = static_cast<uint8_t>(i);
    cv::applyColorMap(ramp, colours, cv::COLORMAP_JET);
    return colours;
  }();
  for (const Vec3& p : map.points_ref) {
    if (!(p.z() > 0.0)) continue;
    const Eigen::Vector3d x = P_left * p.homogeneous();
    const int u = static_cast<int>(std::lround(x.x() / x.z())), v = static_cast<int>(std::lround(x.y() / x.z()));
    if (u < 0 || v < 0 || u >= out.cols || v >= out.rows) continue;
    const double s = std::clamp((1.0 / p.z() - inv_depth_min) / (inv_depth_max - inv_depth_min), 0.0, 1.0);
    out.at<cv::Vec3b>(v, u) = jet.at<cv::Vec3b>(0, static_cast<int>(std::lround(255.0 * s)));
  }
  return out;
}

std::string EncodePng(const cv::Mat& image) {
  TSB_ENSURE(!image.empty() && (image.type() == CV_8UC1 || image.type() == CV_8UC3), InternalError,
             "PNG: expected a non-empty CV_8UC1 or CV_8UC3 image, got type {} of {}x{}", image.type(), image.cols,
             image.rows);
  const cv::Mat src = image.isContinuous() ? image : image.clone();
  png_image png;
  std::memset(&png, 0, sizeof(png));
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(src.cols);
  png.height = static_cast<png_uint_32>(src.rows);
  png.format = src.channels() == 3 ? PNG_FORMAT_BGR : PNG_FORMAT_GRAY;
  const png_int_32 stride = static_cast<png_int_32>(src.step[0]);
  // One encoding into a buffer of libpng's upper bound for the file size, then trimmed.
  png_alloc_size_t size = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::string out(size, '\0');
  TSB_ENSURE(png_image_write_to_memory(&png, out.data(), &size, 0, src.data, stride, nullptr) != 0, IoError,
             "PNG: cannot encode a {}x{} image: {}", src.cols, src.rows, png.message);
  out.resize(size);
  png_image_free(&png);
  return out;
}

void MapExporter::SetOverlay(const Mat34& P_left, double inv_depth_min, double inv_depth_max) {
  TSB_ENSURE(inv_depth_max > inv_depth_min, ConfigError, "map overlay: inverse depth range [{}, {}] is empty",
             inv_depth_min, inv_depth_max);
  overlay_ = Overlay{P_left, inv_depth_min, inv_depth_max};
}

namespace {
int CheckedEvery(int every) {
  TSB_ENSURE(every >= 1, UsageError, "--maps-every must be >= 1, got {}", every);
  return every;
}

/// The staging folder of `dir`, emptied first (a crashed earlier run may have left it).
std::string FreshStaging(const std::string& dir) {
  const std::string staging = dir + ".partial";
  std::error_code ec;
  std::filesystem::remove_all(staging, ec);
  TSB_ENSURE(!ec, IoError, "cannot clear '{}': {}", staging, ec.message());
  MakeDirs(staging);
  return staging;
}
}  // namespace

MapExporter::MapExporter(const std::string& dir, int every)
    : every_(CheckedEvery(every)), final_dir_(dir), dir_(FreshStaging(dir)), index_(JoinPath(dir_, "maps.csv")) {
  index_.Write("index,t,points,file,tx,ty,tz,qx,qy,qz,qw\n");
}

MapExporter::~MapExporter() {
  if (committed_) return;
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);  // a failed run: nothing of it is published
}

void MapExporter::Commit() {
  if (committed_) return;
  index_.Commit();
  std::error_code ec;
  std::filesystem::remove_all(final_dir_, ec);  // the maps of an earlier run in the same folder
  TSB_ENSURE(!ec, IoError, "cannot replace '{}': {}", final_dir_, ec.message());
  std::filesystem::rename(dir_, final_dir_, ec);
  TSB_ENSURE(!ec, IoError, "cannot publish the maps '{}' as '{}': {}", dir_, final_dir_, ec.message());
  committed_ = true;
}

void MapExporter::Add(const ReferenceMap& map, const TimeSurfaceFrame* ts) {
  ++seen_;
  if ((seen_ - 1) % every_ != 0) return;
  const std::string file = fmt::format("map_{:06d}.ply", seen_ - 1);
  WriteFileAtomic(JoinPath(dir_, file), MapPly(map));
  if (overlay_ && ts != nullptr && !ts->ts_left.empty()) {
    WriteFileAtomic(JoinPath(dir_, fmt::format("map_{:06d}.png", seen_ - 1)),
                    EncodePng(MapOverlay(map, ts->ts_left, overlay_->P_left, overlay_->rho_min, overlay_->rho_max)));
  }
  index_.Write(fmt::format("{},{},{},{},{}\n", seen_ - 1, FormatStampSec(map.t_ns), map.points_ref.size(), file,
                           FormatTumPose(map.T_world_ref, ',')));
  ++written_;
}

}  // namespace the_sean
