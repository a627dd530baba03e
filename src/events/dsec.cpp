// DSEC events.h5 reader (layout: ../shared/research/datasets.md section 1.1):
//   /events/x (N,) uint16, /events/y (N,) uint16, /events/t (N,) uint32 [us, relative to t_offset],
//   /events/p (N,) uint8 in {0, 1}, /ms_to_idx (M,) uint64, /t_offset scalar (or (1,)) int64 [us].
// Absolute time [ns] = (t_offset + t) * 1000. ms_to_idx[ms] = first index with t >= ms * 1000.
// Stored dtypes are queried; any integer type is accepted and converted with range checks.

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "column_util.hpp"
#include "formats.hpp"
#include "hdf5_util.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean::internal {
namespace {

/// |t| [us] below this keeps t * 1000 [ns] inside int64 with margin.
constexpr int64_t kMaxAbsUs = 4'000'000'000'000'000LL;

std::string ShapeString(const std::vector<hsize_t>& dims) {
  std::string s = "(";
  for (std::size_t i = 0; i < dims.size(); ++i) s += fmt::format("{}{}", i ? ", " : "", dims[i]);
  return s + (dims.size() == 1 ? ",)" : ")");
}

struct Column {
  h5::Handle dset;
  h5::Dtype dtype = h5::Dtype::kU8;
  std::string name;
  hsize_t length = 0;
  hsize_t chunk = 0;  ///< chunk length, 0 if contiguous
};

/// Opens a 1-D integer dataset with a chunk cache that holds at least two of its chunks.
Column OpenIntColumn(hid_t file, const std::string& path, const std::string& name) {
  Column c;
  c.name = name;
  c.dset = h5::OpenDataset(file, path, name);
  c.dtype = h5::QueryDtype(c.dset.get(), path, name);
  const std::vector<hsize_t> dims = h5::Dims(c.dset.get(), path, name);
  TSB_ENSURE(dims.size() == 1, DataError, "{}: dataset '{}' must be 1-D, got shape {}", path, name, ShapeString(dims));
  TSB_ENSURE(h5::IsInteger(c.dtype), DataError, "{}: dataset '{}' has dtype {}, expected an integer type", path, name,
             h5::DtypeName(c.dtype));
  h5::CheckFilters(c.dset.get(), path, name);
  h5::CheckChunksComplete(c.dset.get(), path, name);
  c.length = dims[0];
  const std::vector<hsize_t> chunk = h5::ChunkDims(c.dset.get(), path, name);
  c.chunk = chunk.empty() ? 0 : chunk[0];
  const std::size_t chunk_bytes = static_cast<std::size_t>(c.chunk) * h5::DtypeSize(c.dtype);
  if (chunk_bytes * 2 > (std::size_t{1} << 20)) {
    c.dset.Reset();
    c.dset = h5::OpenDataset(file, path, name, 2 * chunk_bytes + (std::size_t{1} << 20));
  }
  return c;
}

class DsecStream final : public CameraStream {
 public:
  DsecStream(const std::string& path, int width, int height, std::size_t read_chunk)
      : path_(path), width_(width), height_(height), read_chunk_(std::max<std::size_t>(1, read_chunk)) {
    h5::Lock lock(h5::Mutex());
    file_ = h5::OpenFile(path);
    x_ = OpenIntColumn(file_.get(), path, "/events/x");
    y_ = OpenIntColumn(file_.get(), path, "/events/y");
    t_ = OpenIntColumn(file_.get(), path, "/events/t");
    p_ = OpenIntColumn(file_.get(), path, "/events/p");
    for (const Column* c : {&x_, &y_, &p_}) {
      TSB_ENSURE(c->length == t_.length, DataError, "{}: dataset '{}' has {} elements but '/events/t' has {}", path,
                 c->name, c->length, t_.length);
    }
    n_ = t_.length;
    t_offset_us_ = h5::ReadInt64Scalar(file_.get(), path, "/t_offset");
    TSB_ENSURE(t_offset_us_ > -kMaxAbsUs && t_offset_us_ < kMaxAbsUs, DataError,
               "{}: /t_offset = {} us is out of range", path, t_offset_us_);
    ms_ = OpenIntColumn(file_.get(), path, "/ms_to_idx");
    TSB_ENSURE(n_ == 0 || ms_.length > 0, DataError, "{}: '/ms_to_idx' is empty but there are {} events", path, n_);
    info_.num_events = static_cast<int64_t>(n_);
    if (n_ > 0) {
      info_.t_begin_ns = (t_offset_us_ + ReadT(0)) * 1000;
      info_.t_end_ns = (t_offset_us_ + ReadT(n_ - 1)) * 1000;
      TSB_ENSURE(info_.t_end_ns >= info_.t_begin_ns, DataError,
                 "{}: event {}: timestamp goes backwards in '/events/t' (last event before the first: {} us < {} us)", path,
                 n_ - 1, ReadT(n_ - 1), ReadT(0));
    }
  }

  bool Next(std::size_t max_events, EventArray* out) override {
    h5::Lock lock(h5::Mutex());
    for (;;) {
      if (pos_ >= n_) return false;
      hsize_t count = std::min<hsize_t>(std::min<std::size_t>(max_events, read_chunk_), n_ - pos_);
      // End reads on chunk boundaries so every compressed chunk is decoded once.
      const hsize_t chunk = t_.chunk;
      if (chunk > 0 && pos_ + count < n_) {
        const hsize_t aligned = (pos_ + count) / chunk * chunk;
        if (aligned > pos_) count = aligned - pos_;
      }
      const std::size_t old = out->size();
      const std::size_t n = static_cast<std::size_t>(count);
      out->x.resize(old + n);
      out->y.resize(old + n);
      out->t_ns.resize(old + n);
      out->p.resize(old + n);
      ReadCoord(x_, count, width_, "x", "width", out->x.data() + old);
      ReadCoord(y_, count, height_, "y", "height", out->y.data() + old);
      ReadPolarity(count, out->p.data() + old);
      ReadTimes(count, out->t_ns.data() + old);
      pos_ += count;
      if (skip_before_ns_ == std::numeric_limits<int64_t>::min()) return true;
      const auto b = out->t_ns.begin() + static_cast<std::ptrdiff_t>(old);
      const std::size_t k = static_cast<std::size_t>(std::lower_bound(b, out->t_ns.end(), skip_before_ns_) - b);
      if (k > 0) EraseRange(out, old, old + k);
      if (k < n) {
        skip_before_ns_ = std::numeric_limits<int64_t>::min();
        return true;
      }
    }
  }

  void SeekTo(int64_t t_ns) override {
    h5::Lock lock(h5::Mutex());
    if (pos_ >= n_) return;
    // Event i is kept iff (t_offset + t_i) * 1000 >= t_ns  <=>  t_i >= ceil(t_ns / 1000) - t_offset.
    const int64_t thr_us = -FloorDiv(-t_ns, 1000) - t_offset_us_;
    hsize_t lo = 0;
    if (thr_us > 0) {
      const hsize_t ms = std::min<hsize_t>(static_cast<hsize_t>(thr_us / 1000), ms_.length - 1);
      lo = ReadMsToIdx(ms);
      TSB_ENSURE(lo <= n_, DataError, "{}: /ms_to_idx[{}] = {} exceeds the number of events {}", path_, ms, lo, n_);
      if (lo > 0) {
        const int64_t t_prev = ReadT(lo - 1);
        TSB_ENSURE(t_prev < static_cast<int64_t>(ms) * 1000, DataError,
                   "{}: /ms_to_idx[{}] = {} is inconsistent with /events/t (t[{}] = {} us is not before {} us)", path_,
                   ms, lo, lo - 1, t_prev, ms * 1000);
      }
    }
    if (lo > pos_) {
      pos_ = lo;
      prev_t_ns_ = std::numeric_limits<int64_t>::min();
    }
    skip_before_ns_ = t_ns;
  }

  const StreamInfo& info() const override { return info_; }

 private:
  /// Stored t of event i [us, relative to t_offset].
  int64_t ReadT(hsize_t i) {
    int64_t v = 0;
    h5::ReadSlab(t_.dset.get(), H5T_NATIVE_INT64, {i}, {1}, &v, path_, t_.name);
    TSB_ENSURE(v > -kMaxAbsUs && v < kMaxAbsUs, DataError, "{}: event {}: t = {} us in '/events/t' is out of range",
               path_, i, v);
    return v;
  }

  hsize_t ReadMsToIdx(hsize_t ms) {
    uint64_t v = 0;
    h5::ReadSlab(ms_.dset.get(), H5T_NATIVE_UINT64, {ms}, {1}, &v, path_, ms_.name);
    return v;
  }

  template <typename T>
  T* Scratch(std::size_t n) {
    scratch_.resize((n * sizeof(T) + 7) / 8);
    return reinterpret_cast<T*>(scratch_.data());
  }

  void ReadCoord(const Column& c, hsize_t count, int limit, const char* axis, const char* extent, uint16_t* dst) {
    const std::size_t n = static_cast<std::size_t>(count);
    DispatchDtype(c.dtype, [&](auto tag) {
      using T = decltype(tag);
      if constexpr (std::is_integral_v<T>) {
        T* v = std::is_same_v<T, uint16_t> ? reinterpret_cast<T*>(dst) : Scratch<T>(n);
        h5::ReadSlab(c.dset.get(), h5::NativeType(c.dtype), {pos_}, {count}, v, path_, c.name);
        const std::size_t i = FirstOutside(v, n, limit);
        if (i < n) {
          TSB_THROW(DataError, "{}: event {}: {} = {} in '{}' is outside the sensor ({} {})", path_, pos_ + i, axis,
                    static_cast<int64_t>(v[i]), c.name, extent, limit);
        }
        if constexpr (!std::is_same_v<T, uint16_t>) {
          for (std::size_t k = 0; k < n; ++k) dst[k] = static_cast<uint16_t>(v[k]);
        }
      }
    });
  }

  void ReadPolarity(hsize_t count, uint8_t* dst) {
    const std::size_t n = static_cast<std::size_t>(count);
    DispatchDtype(p_.dtype, [&](auto tag) {
      using T = decltype(tag);
      if constexpr (std::is_integral_v<T>) {
        T* v = std::is_same_v<T, uint8_t> ? reinterpret_cast<T*>(dst) : Scratch<T>(n);
        h5::ReadSlab(p_.dset.get(), h5::NativeType(p_.dtype), {pos_}, {count}, v, path_, p_.name);
        const std::size_t i = FirstNotBinary(v, n);
        if (i < n) {
          TSB_THROW(DataError, "{}: event {}: polarity {} in '/events/p' is not 0 or 1", path_, pos_ + i,
                    static_cast<int64_t>(v[i]));
        }
        if constexpr (!std::is_same_v<T, uint8_t>) {
          for (std::size_t k = 0; k < n; ++k) dst[k] = static_cast<uint8_t>(v[k]);
        }
      }
    });
  }

  void ReadTimes(hsize_t count, int64_t* dst) {
    const std::size_t n = static_cast<std::size_t>(count);
    const int64_t off = t_offset_us_;
    DispatchDtype(t_.dtype, [&](auto tag) {
      using T = decltype(tag);
      if constexpr (std::is_integral_v<T>) {
        T* v = Scratch<T>(n);
        h5::ReadSlab(t_.dset.get(), h5::NativeType(t_.dtype), {pos_}, {count}, v, path_, t_.name);
        if constexpr (sizeof(T) == 8) {
          for (std::size_t k = 0; k < n; ++k) {
            const bool ok = std::is_signed_v<T> ? (static_cast<int64_t>(v[k]) > -kMaxAbsUs &&
                                                   static_cast<int64_t>(v[k]) < kMaxAbsUs)
                                                : (static_cast<uint64_t>(v[k]) < static_cast<uint64_t>(kMaxAbsUs));
            if (!ok) {
              TSB_THROW(DataError, "{}: event {}: t = {} us in '/events/t' is out of range", path_, pos_ + k,
                        v[k]);
            }
          }
        }
        for (std::size_t k = 0; k < n; ++k) dst[k] = (off + static_cast<int64_t>(v[k])) * 1000;
      }
    });
    const std::size_t i = FirstDecrease(dst, n, prev_t_ns_);
    if (i < n) {
      const int64_t prev = i > 0 ? dst[i - 1] : prev_t_ns_;
      TSB_THROW(DataError, "{}: event {}: timestamp goes backwards in '/events/t' ({} us after {} us)", path_,
                pos_ + i, dst[i] / 1000 - off, prev / 1000 - off);
    }
    if (n > 0) prev_t_ns_ = dst[n - 1];
  }

  static void EraseRange(EventArray* e, std::size_t b, std::size_t end) {
    auto erase = [&](auto& v) { v.erase(v.begin() + static_cast<std::ptrdiff_t>(b), v.begin() + static_cast<std::ptrdiff_t>(end)); };
    erase(e->x);
    erase(e->y);
    erase(e->t_ns);
    erase(e->p);
  }

  std::string path_;
  int width_, height_;
  std::size_t read_chunk_;
  h5::Handle file_;
  Column x_, y_, t_, p_, ms_;
  hsize_t n_ = 0;
  int64_t t_offset_us_ = 0;
  hsize_t pos_ = 0;
  int64_t prev_t_ns_ = std::numeric_limits<int64_t>::min();
  int64_t skip_before_ns_ = std::numeric_limits<int64_t>::min();
  StreamInfo info_;
  std::vector<uint64_t> scratch_;
};

}  // namespace

std::unique_ptr<CameraStream> OpenDsecStream(const std::string& events_h5, int width, int height,
                                             std::size_t read_chunk_events) {
  return std::make_unique<DsecStream>(events_h5, width, height, read_chunk_events);
}

RectLut LoadDsecRectifyMap(const std::string& path, int width, int height) {
  h5::Lock lock(h5::Mutex());
  h5::Handle file = h5::OpenFile(path);
  const std::string name = "/rectify_map";
  h5::Handle d = h5::OpenDataset(file.get(), path, name);
  const h5::Dtype t = h5::QueryDtype(d.get(), path, name);
  TSB_ENSURE(!h5::IsInteger(t), DataError, "{}: dataset '{}' has dtype {}, expected float32", path, name,
             h5::DtypeName(t));
  h5::CheckFilters(d.get(), path, name);
  const std::vector<hsize_t> dims = h5::Dims(d.get(), path, name);
  const bool ok = dims.size() == 3 && dims[0] == static_cast<hsize_t>(height) && dims[1] == static_cast<hsize_t>(width) &&
                  dims[2] == 2;
  TSB_ENSURE(ok, DataError, "{}: dataset '{}' has shape {}, expected ({}, {}, 2) for the {}x{} sensor", path, name,
             ShapeString(dims), height, width, width, height);
  std::vector<float> xy(static_cast<std::size_t>(width) * height * 2);
  h5::ReadAll(d.get(), H5T_NATIVE_FLOAT, xy.data(), path, name);
  RectLut lut;
  lut.width = width;
  lut.height = height;
  lut.x.resize(xy.size() / 2);
  lut.y.resize(xy.size() / 2);
  for (std::size_t i = 0; i < lut.x.size(); ++i) {
    lut.x[i] = xy[2 * i];
    lut.y[i] = xy[2 * i + 1];
  }
  return lut;
}

}  // namespace the_sean::internal
