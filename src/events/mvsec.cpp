// MVSEC readers (layout: ../shared/research/datasets.md section 2):
//   <name>_data.hdf5: davis/{left,right}/events (N, 4) float64 rows [x, y, t (s, ROS epoch), p -1/+1];
//   <name>_gt.hdf5:   davis/left/pose (P, 4, 4) float64 T_world_left + davis/left/pose_ts (P,) [s]
//                     (davis/left/odometry + odometry_ts as a fallback when pose is absent).
// Time conversion: integer and fractional seconds separately (DoubleSecondsToNs), so the float64
// stamps map to their exact nearest ns.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "formats.hpp"
#include "hdf5_util.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean::internal {
namespace {

std::string ShapeString(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", dims[i]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

class MvsecStream final : public CameraStream {
 public:
  MvsecStream(const std::string& path, const std::string& dataset, int width, int height, std::size_t read_chunk)
      : path_(path), name_(dataset), width_(width), height_(height), read_chunk_(std::max<std::size_t>(1, read_chunk)) {
    h5::Lock lock(h5::Mutex());
    file_ = h5::OpenFile(path);
    dset_ = h5::OpenDataset(file_.get(), path, dataset);
    const h5::Dtype t = h5::QueryDtype(dset_.get(), path, dataset);
    TSB_ENSURE(!h5::IsInteger(t), DataError, "{}: dataset '{}' has dtype {}, expected float64 rows [x, y, t, p]", path,
               dataset, h5::DtypeName(t));
    const std::vector<hsize_t> dims = h5::Dims(dset_.get(), path, dataset);
    TSB_ENSURE(dims.size() == 2 && dims[1] == 4, DataError,
               "{}: dataset '{}' has shape {}, expected (N, 4) rows [x, y, t, p]", path, dataset, ShapeString(dims));
    h5::CheckFilters(dset_.get(), path, dataset);
    h5::CheckChunksComplete(dset_.get(), path, dataset);
    n_ = dims[0];
    const std::vector<hsize_t> chunk = h5::ChunkDims(dset_.get(), path, dataset);
    chunk_ = chunk.empty() ? 0 : chunk[0];
    const std::size_t chunk_bytes = static_cast<std::size_t>(chunk_) * 4 * h5::DtypeSize(t);
    if (chunk_bytes * 2 > (std::size_t{1} << 20)) {
      dset_.Reset();
      dset_ = h5::OpenDataset(file_.get(), path, dataset, 2 * chunk_bytes + (std::size_t{1} << 20));
    }
    info_.num_events = static_cast<int64_t>(n_);
    if (n_ > 0) {
      info_.t_begin_ns = ReadT(0);
      info_.t_end_ns = ReadT(n_ - 1);
      TSB_ENSURE(info_.t_end_ns >= info_.t_begin_ns, DataError,
                 "{}: event {}: timestamp goes backwards in '{}' (last event at {:.9f} s is before the first at {:.9f} s)",
                 path, n_ - 1, dataset, NsToSec(info_.t_end_ns), NsToSec(info_.t_begin_ns));
    }
  }

  bool Next(std::size_t max_events, EventArray* out) override {
    h5::Lock lock(h5::Mutex());
    if (pos_ >= n_) return false;
    hsize_t count = std::min<hsize_t>(std::min<std::size_t>(max_events, read_chunk_), n_ - pos_);
    if (chunk_ > 0 && pos_ + count < n_) {
      const hsize_t aligned = (pos_ + count) / chunk_ * chunk_;
      if (aligned > pos_) count = aligned - pos_;
    }
    const std::size_t n = static_cast<std::size_t>(count);
    rows_.resize(n * 4);
    h5::ReadSlab(dset_.get(), H5T_NATIVE_DOUBLE, {pos_, 0}, {count, 4}, rows_.data(), path_, name_);
    const std::size_t old = out->size();
    out->x.resize(old + n);
    out->y.resize(old + n);
    out->t_ns.resize(old + n);
    out->p.resize(old + n);
    uint16_t* ox = out->x.data() + old;
    uint16_t* oy = out->y.data() + old;
    int64_t* ot = out->t_ns.data() + old;
    uint8_t* op = out->p.data() + old;
    const double w = width_, h = height_;
    const double* r = rows_.data();
    int64_t prev = prev_t_ns_;
    for (std::size_t i = 0; i < n; ++i, r += 4) {
      const double x = r[0], y = r[1], p = r[3];
      // Integral pixel inside the sensor (NaN fails the comparisons).
      if (!(x >= 0.0 && x < w && y >= 0.0 && y < h) || x != std::floor(x) || y != std::floor(y)) BadPixel(pos_ + i, x, y);
      if (p != 1.0 && p != -1.0) BadPolarity(pos_ + i, p);
      int64_t t = 0;
      if (!DoubleSecondsToNs(r[2], &t)) BadTime(pos_ + i, r[2]);
      if (t < prev) Backwards(pos_ + i, t, prev);
      prev = t;
      ox[i] = static_cast<uint16_t>(x);
      oy[i] = static_cast<uint16_t>(y);
      ot[i] = t;
      op[i] = p > 0.0 ? 1 : 0;
    }
    prev_t_ns_ = prev;
    pos_ += count;
    return true;
  }

  void SeekTo(int64_t t_ns) override {
    h5::Lock lock(h5::Mutex());
    // Binary search for the first row with t >= t_ns among the rows not yet returned.
    hsize_t lo = pos_, hi = n_;
    while (lo < hi) {
      const hsize_t mid = lo + (hi - lo) / 2;
      if (ReadT(mid) < t_ns) {
        lo = mid + 1;
      } else {
        hi = mid;
      }
    }
    if (lo > pos_) {
      pos_ = lo;
      prev_t_ns_ = std::numeric_limits<int64_t>::min();
    }
  }

  const StreamInfo& info() const override { return info_; }

 private:
  int64_t ReadT(hsize_t row) {
    double t = 0.0;
    h5::ReadSlab(dset_.get(), H5T_NATIVE_DOUBLE, {row, 2}, {1, 1}, &t, path_, name_);
    int64_t ns = 0;
    if (!DoubleSecondsToNs(t, &ns)) BadTime(row, t);
    return ns;
  }

  [[noreturn]] void BadPixel(hsize_t i, double x, double y) const {
    TSB_THROW(DataError, "{}: event {}: pixel ({}, {}) in '{}' is not an integer pixel inside the {}x{} sensor", path_,
              i, x, y, name_, width_, height_);
  }
  [[noreturn]] void BadPolarity(hsize_t i, double p) const {
    TSB_THROW(DataError, "{}: event {}: polarity {} in '{}' is not -1 or +1", path_, i, p, name_);
  }
  [[noreturn]] void BadTime(hsize_t i, double t) const {
    TSB_THROW(DataError, "{}: event {}: timestamp {} s in '{}' is not a finite time", path_, i, t, name_);
  }
  [[noreturn]] void Backwards(hsize_t i, int64_t t, int64_t prev) const {
    TSB_THROW(DataError, "{}: event {}: timestamp goes backwards in '{}' ({:.9f} s after {:.9f} s)", path_, i, name_,
              t * 1e-9, prev * 1e-9);
  }

  std::string path_, name_;
  int width_, height_;
  std::size_t read_chunk_;
  h5::Handle file_, dset_;
  hsize_t n_ = 0, chunk_ = 0, pos_ = 0;
  int64_t prev_t_ns_ = std::numeric_limits<int64_t>::min();
  StreamInfo info_;
  std::vector<double> rows_;
};

}  // namespace

std::unique_ptr<CameraStream> OpenMvsecStream(const std::string& data_h5, const std::string& dataset, int width,
                                              int height, std::size_t read_chunk_events) {
  return std::make_unique<MvsecStream>(data_h5, dataset, width, height, read_chunk_events);
}

Trajectory LoadMvsecGt(const std::string& gt_h5) {
  h5::Lock lock(h5::Mutex());
  h5::Handle file = h5::OpenFile(gt_h5);
  std::string pose_name = "davis/left/pose", ts_name = "davis/left/pose_ts";
  if (!h5::Exists(file.get(), pose_name) && h5::Exists(file.get(), "davis/left/odometry")) {
    pose_name = "davis/left/odometry";
    ts_name = "davis/left/odometry_ts";
  }
  h5::Handle pose = h5::OpenDataset(file.get(), gt_h5, pose_name);
  h5::Handle ts = h5::OpenDataset(file.get(), gt_h5, ts_name);
  for (const auto& [d, name] : {std::pair<hid_t, std::string>{pose.get(), pose_name}, {ts.get(), ts_name}}) {
    const h5::Dtype t = h5::QueryDtype(d, gt_h5, name);
    TSB_ENSURE(!h5::IsInteger(t), DataError, "{}: dataset '{}' has dtype {}, expected float64", gt_h5, name,
               h5::DtypeName(t));
    h5::CheckFilters(d, gt_h5, name);
  }
  const std::vector<hsize_t> pd = h5::Dims(pose.get(), gt_h5, pose_name);
  const std::vector<hsize_t> td = h5::Dims(ts.get(), gt_h5, ts_name);
  TSB_ENSURE(pd.size() == 3 && pd[1] == 4 && pd[2] == 4, DataError, "{}: dataset '{}' has shape {}, expected (P, 4, 4)",
             gt_h5, pose_name, ShapeString(pd));
  TSB_ENSURE(td.size() == 1 && td[0] == pd[0], DataError, "{}: dataset '{}' has shape {}, expected ({},) like '{}'",
             gt_h5, ts_name, ShapeString(td), pd[0], pose_name);
  const std::size_t n = static_cast<std::size_t>(pd[0]);
  TSB_ENSURE(n > 0, DataError, "{}: '{}' holds no poses", gt_h5, pose_name);
  std::vector<double> m(n * 16), stamps(n);
  h5::ReadAll(pose.get(), H5T_NATIVE_DOUBLE, m.data(), gt_h5, pose_name);
  h5::ReadAll(ts.get(), H5T_NATIVE_DOUBLE, stamps.data(), gt_h5, ts_name);
  Trajectory traj;
  int64_t prev = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int64_t t = 0;
    TSB_ENSURE(DoubleSecondsToNs(stamps[i], &t), DataError, "{}: {}[{}] = {} is not a finite time", gt_h5, ts_name, i,
               stamps[i]);
    TSB_ENSURE(i == 0 || t > prev, DataError, "{}: {}[{}] = {:.9f} s does not increase (previous {:.9f} s)", gt_h5,
               ts_name, i, stamps[i], prev * 1e-9);
    prev = t;
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) M(r, c) = m[i * 16 + static_cast<std::size_t>(r) * 4 + c];
    }
    const Mat3 R = M.topLeftCorner<3, 3>();
    const bool finite = M.allFinite();
    const bool rigid = finite && (R * R.transpose() - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-3 &&
                       R.determinant() > 0.0 && std::abs(M(3, 3) - 1.0) < 1e-9 &&
                       M.block<1, 3>(3, 0).cwiseAbs().maxCoeff() < 1e-9;
    TSB_ENSURE(rigid, DataError, "{}: {}[{}] is not a rigid-body transform (finite rotation + translation, last row 0 0 0 1)",
               gt_h5, pose_name, i);
    traj.Push(t, SE3FromMatrix(M));
  }
  return traj;
}

}  // namespace the_sean::internal
