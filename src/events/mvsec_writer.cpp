// MVSEC writers: <dir>/<name>_data.hdf5 with davis/{left,right}/events (N, 4) float64 rows
// [x, y, t (s), p -1/+1] (chunked so it can be streamed; MVSEC's own converter writes the same
// rows contiguous), the Kalibr camchain <dir>/camchain-imucam-<name>.yaml, and <name>_gt.hdf5.

#include <fmt/format.h>

#include <limits>

#include "camera_stream.hpp"
#include "hdf5_util.hpp"
#include "pair_writer.hpp"
#include "temp_file.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {
namespace {

using internal::NsToDoubleSeconds;
using internal::TempFile;

constexpr hsize_t kChunkRows = 16384;

class MvsecCameraBuffer {
 public:
  MvsecCameraBuffer(hid_t file, const std::string& final_path, const std::string& dataset, const CameraIntrinsics& cam)
      : path_(final_path), width_(cam.width), height_(cam.height),
        dset_(file, final_path, dataset, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {4}, kChunkRows, h5::Compression{}) {}

  void Append(const EventArray& e) {
    for (std::size_t i = 0; i < e.size(); ++i) {
      const int64_t idx = count_ + static_cast<int64_t>(i);
      TSB_ENSURE(e.x[i] < width_ && e.y[i] < height_, DataError,
                 "{}: cannot write event {}: pixel ({}, {}) is outside the {}x{} sensor", path_, idx, e.x[i], e.y[i],
                 width_, height_);
      TSB_ENSURE(e.p[i] <= 1, DataError, "{}: cannot write event {}: polarity {} is not 0 or 1", path_, idx, e.p[i]);
      TSB_ENSURE(e.t_ns[i] >= last_t_ns_, DataError,
                 "{}: cannot write event {}: timestamp {} ns goes backwards (previous {} ns)", path_, idx, e.t_ns[i],
                 last_t_ns_);
      last_t_ns_ = e.t_ns[i];
      rows_.push_back(e.x[i]);
      rows_.push_back(e.y[i]);
      rows_.push_back(NsToDoubleSeconds(e.t_ns[i]));
      rows_.push_back(e.p[i] ? 1.0 : -1.0);
    }
    count_ += static_cast<int64_t>(e.size());
    if (rows_.size() >= 4 * 16 * kChunkRows) Flush();
  }

  /// Writes the buffered rows.
  void Finish() { Flush(); }
  void Close() { dset_.Close(); }

 private:
  void Flush() {
    h5::Lock lock(h5::Mutex());
    dset_.Append(rows_.data(), rows_.size() / 4);
    rows_.clear();
  }

  std::string path_;
  int width_, height_;
  h5::AppendableDataset dset_;
  std::vector<double> rows_;
  int64_t count_ = 0;
  int64_t last_t_ns_ = std::numeric_limits<int64_t>::min();
};

class MvsecWriter final : public internal::PairWriter<MvsecCameraBuffer> {
 public:
  MvsecWriter(const std::string& dir, const std::string& name, const StereoRig& rig)
      : PairWriter(JoinPath(dir, name + "_data.hdf5")), dir_(dir), name_(name), rig_(rig),
        tmp_(JoinPath(dir, name + "_data.hdf5")) {
    h5::Lock lock(h5::Mutex());
    file_ = h5::CreateFile(tmp_.path());
    left_ = std::make_unique<MvsecCameraBuffer>(file_.get(), tmp_.final_path(), "davis/left/events", rig.left);
    right_ = std::make_unique<MvsecCameraBuffer>(file_.get(), tmp_.final_path(), "davis/right/events", rig.right);
  }

  ~MvsecWriter() override {
    h5::Lock lock(h5::Mutex());
    left_.reset();
    right_.reset();
    file_.Reset();
  }

 private:
  /// Both cameras are flushed (Finish); their datasets are closed here, then the shared file.
  void Complete() override {
    {
      h5::Lock lock(h5::Mutex());
      left_->Close();
      right_->Close();
      if (!file_.Reset()) TSB_THROW(IoError, "{}: cannot finish the HDF5 file (disk full?)", tmp_.final_path());
    }
    WriteKalibrCamchain(rig_, JoinPath(dir_, fmt::format("camchain-imucam-{}.yaml", name_)));
    tmp_.Commit();
  }

  std::string dir_, name_;
  StereoRig rig_;
  TempFile tmp_;
  h5::Handle file_;
};

}  // namespace

std::unique_ptr<StereoEventWriter> MakeMvsecWriter(const std::string& dir, const std::string& name,
                                                   const StereoRig& rig) {
  TSB_ENSURE(!name.empty() && name.find('/') == std::string::npos, DataError,
             "MVSEC writer: sequence name '{}' must be a non-empty file stem", name);
  TSB_ENSURE(rig.left.width > 0 && rig.left.height > 0 && rig.right.width > 0 && rig.right.height > 0, DataError,
             "MVSEC writer {}: the rig has no sensor size", dir);
  MakeDirs(dir);
  return std::make_unique<MvsecWriter>(dir, name, rig);
}

void WriteMvsecGt(const std::string& path, const Trajectory& T_world_left) {
  TempFile tmp(path);
  const std::size_t n = T_world_left.size();
  std::vector<double> m(n * 16), ts(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix4d M = T_world_left.pose(i).matrix();
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) m[i * 16 + static_cast<std::size_t>(r) * 4 + c] = M(r, c);
    }
    ts[i] = NsToDoubleSeconds(T_world_left.stamp_ns(i));
  }
  {
    h5::Lock lock(h5::Mutex());
    h5::Handle file = h5::CreateFile(tmp.path());
    const std::vector<hsize_t> pd{n, 4, 4}, td{n};
    for (const char* what : {"pose", "odometry"}) {
      h5::WriteArray(file.get(), path, fmt::format("davis/left/{}", what), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, pd,
                     m.data());
      h5::WriteArray(file.get(), path, fmt::format("davis/left/{}_ts", what), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, td,
                     ts.data());
    }
    if (!file.Reset()) TSB_THROW(IoError, "{}: cannot finish the HDF5 file (disk full?)", path);
  }
  tmp.Commit();
}

}  // namespace the_sean
