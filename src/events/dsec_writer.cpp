// DSEC writer: <dir>/events/{left,right}/events.h5 (+ rectify_map.h5) and
// <dir>/calibration/cam_to_cam.yaml, in the layout of ../shared/research/datasets.md 1.1-1.4.
// events.h5: /events/{x u16, y u16, t u32 [us since t_offset], p u8}, /ms_to_idx u64,
// /t_offset i64 scalar; chunked, Blosc (filter 32001) with zstd + byte shuffle when compressing.

#include <fmt/format.h>

#include <algorithm>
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

using internal::FloorDiv;
using internal::TempFile;

/// rectify_map[y, x] = (x_rect, y_rect): raw pixel -> undistorted, rotated by R_rect and projected
/// with the rectified intrinsics P(:, 0:3) (DSEC: camRect0 / camRect3). Not clipped to the image.
std::vector<float> ComputeRectifyMap(const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P) {
  std::vector<float> xy(static_cast<std::size_t>(cam.width) * cam.height * 2);
  const Mat3 KR = P.leftCols<3>() * R_rect;
  for (int y = 0; y < cam.height; ++y) {
    for (int x = 0; x < cam.width; ++x) {
      const Vec2 n = cam.UndistortToNormalized(Vec2(x, y));
      const Vec3 q = KR * Vec3(n.x(), n.y(), 1.0);
      const std::size_t i = (static_cast<std::size_t>(y) * cam.width + x) * 2;
      xy[i] = static_cast<float>(q.x() / q.z());
      xy[i + 1] = static_cast<float>(q.y() / q.z());
    }
  }
  return xy;
}

class DsecCameraWriter {
 public:
  DsecCameraWriter(const std::string& final_path, const CameraIntrinsics& cam, const DsecWriteOptions& o)
      : tmp_(final_path), width_(cam.width), height_(cam.height), t_offset_us_(o.t_offset_us) {
    h5::Lock lock(h5::Mutex());
    file_ = h5::CreateFile(tmp_.path());
    const h5::Compression comp{o.compress, o.blosc_clevel};
    const hsize_t chunk = static_cast<hsize_t>(o.chunk_events);
    const std::string& p = final_path;
    x_ = h5::AppendableDataset(file_.get(), p, "/events/x", H5T_STD_U16LE, H5T_NATIVE_UINT16, {}, chunk, comp);
    y_ = h5::AppendableDataset(file_.get(), p, "/events/y", H5T_STD_U16LE, H5T_NATIVE_UINT16, {}, chunk, comp);
    t_ = h5::AppendableDataset(file_.get(), p, "/events/t", H5T_STD_U32LE, H5T_NATIVE_UINT32, {}, chunk, comp);
    p_ = h5::AppendableDataset(file_.get(), p, "/events/p", H5T_STD_U8LE, H5T_NATIVE_UINT8, {}, chunk, comp);
    ms_ = h5::AppendableDataset(file_.get(), p, "/ms_to_idx", H5T_STD_U64LE, H5T_NATIVE_UINT64, {}, chunk, comp);
    h5::WriteInt64Scalar(file_.get(), p, "/t_offset", t_offset_us_);
    flush_events_ = std::max<std::size_t>(static_cast<std::size_t>(o.chunk_events) * 16, std::size_t{1} << 18);
  }

  void Append(const EventArray& e) {
    const std::size_t n = e.size();
    for (std::size_t i = 0; i < n; ++i) {
      const int64_t idx = count_ + static_cast<int64_t>(i);
      if (e.x[i] >= width_ || e.y[i] >= height_) {
        TSB_THROW(DataError, "{}: cannot write event {}: pixel ({}, {}) is outside the {}x{} sensor", tmp_.final_path(),
                  idx, e.x[i], e.y[i], width_, height_);
      }
      if (e.p[i] > 1) {
        TSB_THROW(DataError, "{}: cannot write event {}: polarity {} is not 0 or 1", tmp_.final_path(), idx, e.p[i]);
      }
      if (e.t_ns[i] < last_t_ns_) {
        TSB_THROW(DataError, "{}: cannot write event {}: timestamp {} ns goes backwards (previous {} ns)",
                  tmp_.final_path(), idx, e.t_ns[i], last_t_ns_);
      }
      last_t_ns_ = e.t_ns[i];
      const int64_t rel = FloorDiv(e.t_ns[i], 1000) - t_offset_us_;
      if (rel < 0 || rel > int64_t{std::numeric_limits<uint32_t>::max()}) {
        TSB_THROW(DataError,
                  "{}: cannot write event {}: t = {} ns is outside [t_offset, t_offset + 2^32 us) with t_offset {} us",
                  tmp_.final_path(), idx, e.t_ns[i], t_offset_us_);
      }
      while (next_ms_ * 1000 <= rel) {
        ms_buf_.push_back(static_cast<uint64_t>(idx));
        ++next_ms_;
      }
      last_rel_us_ = rel;
      bx_.push_back(e.x[i]);
      by_.push_back(e.y[i]);
      bt_.push_back(static_cast<uint32_t>(rel));
      bp_.push_back(e.p[i]);
    }
    count_ += static_cast<int64_t>(n);
    if (bt_.size() >= flush_events_) Flush();
  }

  /// Flushes, completes ms_to_idx up to one entry past the last event's millisecond (that entry
  /// = N, so [t0, t_end) slices reaching the end work), closes the (temporary) file.
  void Finish() {
    while (next_ms_ <= FloorDiv(last_rel_us_, 1000) + 1) {
      ms_buf_.push_back(static_cast<uint64_t>(count_));
      ++next_ms_;
    }
    Flush();
    h5::Lock lock(h5::Mutex());
    x_.Close();
    y_.Close();
    t_.Close();
    p_.Close();
    ms_.Close();
    if (!file_.Reset()) TSB_THROW(IoError, "{}: cannot finish the HDF5 file (disk full?)", tmp_.final_path());
  }

  void Commit() { tmp_.Commit(); }

 private:
  void Flush() {
    h5::Lock lock(h5::Mutex());
    x_.Append(bx_.data(), bx_.size());
    y_.Append(by_.data(), by_.size());
    t_.Append(bt_.data(), bt_.size());
    p_.Append(bp_.data(), bp_.size());
    ms_.Append(ms_buf_.data(), ms_buf_.size());
    bx_.clear();
    by_.clear();
    bt_.clear();
    bp_.clear();
    ms_buf_.clear();
  }

  TempFile tmp_;
  int width_, height_;
  int64_t t_offset_us_;
  h5::Handle file_;
  h5::AppendableDataset x_, y_, t_, p_, ms_;
  std::vector<uint16_t> bx_, by_;
  std::vector<uint32_t> bt_;
  std::vector<uint8_t> bp_;
  std::vector<uint64_t> ms_buf_;
  std::size_t flush_events_ = 0;
  int64_t count_ = 0;
  int64_t next_ms_ = 0;
  int64_t last_rel_us_ = -1;
  int64_t last_t_ns_ = std::numeric_limits<int64_t>::min();
};

void WriteRectifyMap(TempFile* out, const CameraIntrinsics& cam, const Mat3& R_rect, const Mat34& P) {
  const std::vector<float> xy = ComputeRectifyMap(cam, R_rect, P);
  h5::Lock lock(h5::Mutex());
  h5::Handle file = h5::CreateFile(out->path());
  h5::WriteArray(file.get(), out->final_path(), "/rectify_map", H5T_IEEE_F32LE, H5T_NATIVE_FLOAT,
                 {static_cast<hsize_t>(cam.height), static_cast<hsize_t>(cam.width), 2}, xy.data());
  if (!file.Reset()) TSB_THROW(IoError, "{}: cannot finish the HDF5 file (disk full?)", out->final_path());
}

class DsecWriter final : public internal::PairWriter<DsecCameraWriter> {
 public:
  DsecWriter(const std::string& dir, const StereoRig& rig, const DsecWriteOptions& o)
      : PairWriter(dir), dir_(dir), rig_(rig), options_(o) {
    left_ = std::make_unique<DsecCameraWriter>(JoinPath(dir, "events/left/events.h5"), rig.left, o);
    right_ = std::make_unique<DsecCameraWriter>(JoinPath(dir, "events/right/events.h5"), rig.right, o);
  }

 private:
  void Complete() override {
    TempFile map_left(JoinPath(dir_, "events/left/rectify_map.h5"));
    TempFile map_right(JoinPath(dir_, "events/right/rectify_map.h5"));
    if (options_.write_rectify_map) {
      WriteRectifyMap(&map_left, rig_.left, rig_.R_rect_left, rig_.P_left);
      WriteRectifyMap(&map_right, rig_.right, rig_.R_rect_right, rig_.P_right);
    }
    WriteDsecCamToCam(rig_, JoinPath(dir_, "calibration/cam_to_cam.yaml"));
    if (options_.write_rectify_map) {
      map_left.Commit();
      map_right.Commit();
    }
    left_->Commit();
    right_->Commit();
  }

  std::string dir_;
  StereoRig rig_;
  DsecWriteOptions options_;
};

}  // namespace

std::unique_ptr<StereoEventWriter> MakeDsecWriter(const std::string& dir, const StereoRig& rig,
                                                  const DsecWriteOptions& options) {
  TSB_ENSURE(options.chunk_events > 0, DataError, "DSEC writer: chunk_events must be > 0, got {}", options.chunk_events);
  TSB_ENSURE(options.blosc_clevel >= 0 && options.blosc_clevel <= 9, DataError,
             "DSEC writer: blosc_clevel must be in 0..9, got {}", options.blosc_clevel);
  TSB_ENSURE(rig.left.width > 0 && rig.left.height > 0 && rig.right.width > 0 && rig.right.height > 0, DataError,
             "DSEC writer {}: the rig has no sensor size", dir);
  return std::make_unique<DsecWriter>(dir, rig, options);
}

}  // namespace the_sean
