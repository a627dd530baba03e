// RPG text writer: <dir>/events_left.txt, <dir>/events_right.txt (one "t x y p" line per event,
// t in seconds with exactly 9 decimals from the int64 ns stamp, so reading back is exact) and
// <dir>/calib/{left,right}.yaml (ESVO camera_info layout).

#include <fmt/format.h>

#include <cstdio>
#include <limits>

#include "camera_stream.hpp"
#include "pair_writer.hpp"
#include "temp_file.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/fs.hpp"

namespace the_sean {
namespace {

using internal::TempFile;

constexpr std::size_t kFlushBytes = std::size_t{1} << 20;

/// Writes the decimal digits of v at c, returns the end.
char* PutUint(char* c, uint64_t v) {
  char tmp[20];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) *c++ = tmp[--n];
  return c;
}

/// Appends "S.FFFFFFFFF x y p\n" (negative stamps via FormatStampSec).
void AppendLine(std::string* out, int64_t t_ns, uint16_t x, uint16_t y, uint8_t p) {
  char buf[64];
  char* c = buf;
  if (t_ns >= 0) {
    c = PutUint(c, static_cast<uint64_t>(t_ns / 1000000000LL));
    *c++ = '.';
    int64_t frac = t_ns % 1000000000LL;
    for (int k = 8; k >= 0; --k) {
      c[k] = static_cast<char>('0' + frac % 10);
      frac /= 10;
    }
    c += 9;
  } else {
    out->append(FormatStampSec(t_ns));
  }
  *c++ = ' ';
  c = PutUint(c, x);
  *c++ = ' ';
  c = PutUint(c, y);
  *c++ = ' ';
  *c++ = static_cast<char>('0' + p);
  *c++ = '\n';
  out->append(buf, static_cast<std::size_t>(c - buf));
}

class RpgCameraWriter {
 public:
  RpgCameraWriter(const std::string& final_path, const CameraIntrinsics& cam)
      : tmp_(final_path), width_(cam.width), height_(cam.height) {
    file_ = std::fopen(tmp_.path().c_str(), "wb");
    if (file_ == nullptr) TSB_THROW(IoError, "{}: cannot create file", final_path);
    text_ = "# t[s] x[px] y[px] p(0/1)\n";
  }
  ~RpgCameraWriter() {
    if (file_ != nullptr) std::fclose(file_);
  }
  RpgCameraWriter(const RpgCameraWriter&) = delete;
  RpgCameraWriter& operator=(const RpgCameraWriter&) = delete;

  void Append(const EventArray& e) {
    for (std::size_t i = 0; i < e.size(); ++i) {
      const int64_t idx = count_ + static_cast<int64_t>(i);
      TSB_ENSURE(e.x[i] < width_ && e.y[i] < height_, DataError,
                 "{}: cannot write event {}: pixel ({}, {}) is outside the {}x{} sensor", tmp_.final_path(), idx,
                 e.x[i], e.y[i], width_, height_);
      TSB_ENSURE(e.p[i] <= 1, DataError, "{}: cannot write event {}: polarity {} is not 0 or 1", tmp_.final_path(),
                 idx, e.p[i]);
      TSB_ENSURE(e.t_ns[i] >= last_t_ns_, DataError,
                 "{}: cannot write event {}: timestamp {} ns goes backwards (previous {} ns)", tmp_.final_path(), idx,
                 e.t_ns[i], last_t_ns_);
      last_t_ns_ = e.t_ns[i];
      AppendLine(&text_, e.t_ns[i], e.x[i], e.y[i], e.p[i]);
    }
    count_ += static_cast<int64_t>(e.size());
    if (text_.size() >= kFlushBytes) Flush();
  }

  void Finish() {
    Flush();
    const bool ok = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!ok) TSB_THROW(IoError, "{}: cannot finish writing (disk full?)", tmp_.final_path());
  }
  void Commit() { tmp_.Commit(); }

 private:
  void Flush() {
    if (!text_.empty() && std::fwrite(text_.data(), 1, text_.size(), file_) != text_.size()) {
      TSB_THROW(IoError, "{}: write failed (disk full?)", tmp_.final_path());
    }
    text_.clear();
  }

  TempFile tmp_;
  int width_, height_;
  std::FILE* file_ = nullptr;
  std::string text_;
  int64_t count_ = 0;
  int64_t last_t_ns_ = std::numeric_limits<int64_t>::min();
};

class RpgWriter final : public internal::PairWriter<RpgCameraWriter> {
 public:
  RpgWriter(const std::string& dir, const StereoRig& rig) : PairWriter(dir), dir_(dir), rig_(rig) {
    left_ = std::make_unique<RpgCameraWriter>(JoinPath(dir, "events_left.txt"), rig.left);
    right_ = std::make_unique<RpgCameraWriter>(JoinPath(dir, "events_right.txt"), rig.right);
  }

 private:
  void Complete() override {
    WriteEsvoCalibration(rig_, JoinPath(dir_, "calib/left.yaml"), JoinPath(dir_, "calib/right.yaml"));
    left_->Commit();
    right_->Commit();
  }

  std::string dir_;
  StereoRig rig_;
};

}  // namespace

std::unique_ptr<StereoEventWriter> MakeRpgWriter(const std::string& dir, const StereoRig& rig) {
  TSB_ENSURE(rig.left.width > 0 && rig.left.height > 0 && rig.right.width > 0 && rig.right.height > 0, DataError,
             "RPG writer {}: the rig has no sensor size", dir);
  MakeDirs(dir);
  return std::make_unique<RpgWriter>(dir, rig);
}

}  // namespace the_sean
