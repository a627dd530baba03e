// Round trips of the three dataset layouts: write with our writers, read with OpenSequence, and
// compare events (bit-exact), calibration, rectified coordinates, stream info, seeking, ground
// truth; plus the DSEC file-level contracts (ms_to_idx, Blosc-zstd filter parameters,
// rectify_map.h5 vs the cam_to_cam.yaml LUT) and format detection / calibration search.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include <malloc.h>

#include "camera_stream.hpp"
#include "formats.hpp"
#include "hdf5_util.hpp"
#include "io_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

constexpr int64_t kMax = std::numeric_limits<int64_t>::max();

void ExpectSameRig(const StereoRig& a, const StereoRig& b) {
  auto same_cam = [](const CameraIntrinsics& x, const CameraIntrinsics& y) {
    EXPECT_EQ(x.width, y.width);
    EXPECT_EQ(x.height, y.height);
    EXPECT_EQ(x.model, y.model);
    EXPECT_DOUBLE_EQ(x.fx, y.fx);
    EXPECT_DOUBLE_EQ(x.fy, y.fy);
    EXPECT_DOUBLE_EQ(x.cx, y.cx);
    EXPECT_DOUBLE_EQ(x.cy, y.cy);
    for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(x.dist[i], y.dist[i]) << "coefficient " << i;
  };
  same_cam(a.left, b.left);
  same_cam(a.right, b.right);
  EXPECT_THAT(a.R_rect_left, testing::EigenNear(b.R_rect_left, 1e-12));
  EXPECT_THAT(a.R_rect_right, testing::EigenNear(b.R_rect_right, 1e-12));
  EXPECT_THAT(a.P_left, testing::EigenNear(b.P_left, 1e-9));
  EXPECT_THAT(a.P_right, testing::EigenNear(b.P_right, 1e-9));
  EXPECT_THAT(a.T_right_left.matrix(), testing::EigenNear(b.T_right_left.matrix(), 1e-9));
  EXPECT_EQ(a.rect_width, b.rect_width);
  EXPECT_EQ(a.rect_height, b.rect_height);
}

/// Expected rectified coordinates: the sequence's LUT at each raw pixel.
void ExpectRectifiedFromLut(const EventArray& e, const RectificationMaps& m) {
  ASSERT_EQ(e.xr.size(), e.size());
  ASSERT_EQ(e.yr.size(), e.size());
  std::size_t finite = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(e.y[i]) * m.raw_width + e.x[i];
    const float ex = m.raw_to_rect_x[k], ey = m.raw_to_rect_y[k];
    if (std::isnan(ex)) {
      ASSERT_TRUE(std::isnan(e.xr[i])) << "event " << i;
    } else {
      ASSERT_EQ(e.xr[i], ex) << "event " << i;
      ASSERT_EQ(e.yr[i], ey) << "event " << i;
      ++finite;
    }
  }
  EXPECT_GT(finite, e.size() / 2);  // most pixels are rectifiable for these real calibrations
}

struct Written {
  std::string path;  ///< what OpenSequence gets
  StereoRig rig;
  StereoEvents events;  ///< the truth, as it must be read back
};

Written WriteSequence(DatasetFormat f, const std::string& root, const testing::EventSpec& spec, bool compress = true) {
  Written w;
  if (f == DatasetFormat::kDsec) {
    w.rig = testing::DsecRig();
    w.path = root + "/zurich_city_04_a";
    DsecWriteOptions o;
    o.compress = compress;
    o.chunk_events = 4096;
    o.t_offset_us = internal::FloorDiv(spec.t0_ns, 1000) - 12345;
    w.events = testing::MakeEvents(spec, w.rig);
    auto writer = MakeDsecWriter(w.path, w.rig, o);
    testing::WriteAll(writer.get(), w.events, 3 * kNsPerMs);
  } else if (f == DatasetFormat::kMvsec) {
    w.rig = testing::MvsecRig();
    w.path = root + "/indoor_flying1_data.hdf5";
    w.events = testing::MakeEvents(spec, w.rig);
    auto writer = MakeMvsecWriter(root, "indoor_flying1", w.rig);
    testing::WriteAll(writer.get(), w.events, 3 * kNsPerMs);
  } else {
    w.rig = testing::RpgRig();
    w.path = root + "/rpg_bin";
    w.events = testing::MakeEvents(spec, w.rig);
    auto writer = MakeRpgWriter(w.path, w.rig);
    testing::WriteAll(writer.get(), w.events, 3 * kNsPerMs);
  }
  return w;
}

class RoundTrip : public ::testing::TestWithParam<DatasetFormat> {};

TEST_P(RoundTrip, EventsCalibrationInfoAndRectification) {
  TempDir dir("rt");
  testing::EventSpec spec;
  spec.seed = 7;
  spec.n_per_camera = 30000;
  spec.t0_ns = 5 * kNsPerSec + 123000;
  spec.quantum_ns = GetParam() == DatasetFormat::kDsec ? 1000 : 1;
  const Written w = WriteSequence(GetParam(), dir.path(), spec);

  OpenOptions o;
  o.read_chunk_events = 777;  // does not divide the HDF5 chunk: reads straddle chunks
  const Sequence seq = OpenSequence(w.path, o);
  EXPECT_EQ(seq.format, GetParam());
  ExpectSameRig(seq.rig, w.rig);
  EXPECT_FALSE(seq.gt.has_value());

  auto src = seq.OpenEvents();
  EXPECT_EQ(src->left_info().num_events, static_cast<int64_t>(w.events.left.size()));
  EXPECT_EQ(src->right_info().num_events, static_cast<int64_t>(w.events.right.size()));
  EXPECT_EQ(src->left_info().t_begin_ns, w.events.left.t_ns.front());
  EXPECT_EQ(src->left_info().t_end_ns, w.events.left.t_ns.back());
  EXPECT_EQ(src->right_info().t_end_ns, w.events.right.t_ns.back());

  const StereoEvents got = testing::ReadAll(src.get(), 2500 * 1000);
  EXPECT_TRUE(testing::SameEvents(got.left, w.events.left));
  EXPECT_TRUE(testing::SameEvents(got.right, w.events.right));
  ExpectRectifiedFromLut(got.left, seq.rect_left);
  ExpectRectifiedFromLut(got.right, seq.rect_right);
  StereoEvents none;
  EXPECT_FALSE(src->ReadUntil(kMax, &none));
  EXPECT_TRUE(none.left.empty() && none.right.empty());

  // Default chunking, one call, no rectification: same events.
  OpenOptions o2;
  o2.rectify = false;
  const Sequence seq2 = OpenSequence(w.path, o2);
  auto src2 = seq2.OpenEvents();
  StereoEvents all;
  EXPECT_TRUE(src2->ReadUntil(kMax, &all));
  EXPECT_TRUE(testing::SameEvents(all.left, w.events.left));
  EXPECT_TRUE(testing::SameEvents(all.right, w.events.right));
  EXPECT_FALSE(all.left.rectified());
}

TEST_P(RoundTrip, SeekToMatchesLowerBound) {
  TempDir dir("seek");
  testing::EventSpec spec;
  spec.seed = 11;
  spec.n_per_camera = 20000;
  spec.t0_ns = 2 * kNsPerSec;
  spec.quantum_ns = GetParam() == DatasetFormat::kDsec ? 1000 : 1;
  const Written w = WriteSequence(GetParam(), dir.path(), spec);
  OpenOptions o;
  o.read_chunk_events = 1000;
  const Sequence seq = OpenSequence(w.path, o);
  const int64_t t_lo = w.events.left.t_ns.front() - kNsPerMs;
  const int64_t t_hi = std::max(w.events.left.t_ns.back(), w.events.right.t_ns.back()) + kNsPerMs;
  Rng rng(3);
  for (int k = 0; k < 12; ++k) {
    const int64_t t_seek = t_lo + static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(t_hi - t_lo)));
    // Half of the cases read a prefix first (seek within / after the buffered block).
    const int64_t t_pre = (k % 2 == 0) ? t_lo : t_lo + static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(t_hi - t_lo)));
    auto src = seq.OpenEvents();
    StereoEvents prefix;
    src->ReadUntil(t_pre, &prefix);
    src->SeekTo(t_seek);
    StereoEvents rest;
    while (src->ReadUntil(kMax, &rest)) {
    }
    const int64_t t_from = std::max(t_seek, t_pre);
    EventArray el, er;
    el.Append(w.events.left, w.events.left.LowerBound(t_from), w.events.left.size());
    er.Append(w.events.right, w.events.right.LowerBound(t_from), w.events.right.size());
    ASSERT_TRUE(testing::SameEvents(rest.left, el)) << "seek " << t_seek << " after reading to " << t_pre;
    ASSERT_TRUE(testing::SameEvents(rest.right, er)) << "seek " << t_seek << " after reading to " << t_pre;
    ASSERT_EQ(prefix.left.size(), w.events.left.LowerBound(t_pre));
  }
}

TEST_P(RoundTrip, EmptyAndOneSidedStreams) {
  TempDir dir("empty");
  testing::EventSpec spec;
  spec.n_per_camera = 0;
  spec.quantum_ns = 1000;
  const Written w = WriteSequence(GetParam(), dir.path(), spec);
  const Sequence seq = OpenSequence(w.path);
  auto src = seq.OpenEvents();
  EXPECT_EQ(src->left_info().num_events, 0);
  StereoEvents ev;
  EXPECT_FALSE(src->ReadUntil(kMax, &ev));
  EXPECT_TRUE(ev.left.empty() && ev.right.empty());
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip,
                         ::testing::Values(DatasetFormat::kDsec, DatasetFormat::kMvsec, DatasetFormat::kRpg),
                         [](const auto& info) { return std::string(EnumToString(info.param, DatasetFormatNames())); });

TEST(DsecIo, CompressedAndUncompressedReadIdentically) {
  TempDir a("zstd"), b("raw");
  testing::EventSpec spec;
  spec.seed = 5;
  spec.n_per_camera = 50000;
  spec.t0_ns = 36470 * kNsPerSec;  // DSEC clock: us since UTC midnight
  const Written wz = WriteSequence(DatasetFormat::kDsec, a.path(), spec, true);
  const Written wr = WriteSequence(DatasetFormat::kDsec, b.path(), spec, false);
  const Sequence sz = OpenSequence(wz.path), sr = OpenSequence(wr.path);
  auto src_z = sz.OpenEvents();
  auto src_r = sr.OpenEvents();
  StereoEvents ez, er;
  src_z->ReadUntil(kMax, &ez);
  src_r->ReadUntil(kMax, &er);
  EXPECT_TRUE(testing::SameEvents(ez.left, wz.events.left, false));
  EXPECT_TRUE(testing::SameEvents(ez.left, er.left, true));
  EXPECT_TRUE(testing::SameEvents(ez.right, er.right, true));
  const uint64_t size_z = FileSize(sz.events_left), size_r = FileSize(sr.events_left);
  EXPECT_LT(size_z, size_r * 3 / 4) << "Blosc-zstd should shrink the event columns";
}

TEST(DsecIo, FileContractsMsToIdxAndBloscParameters) {
  TempDir dir("contract");
  testing::EventSpec spec;
  spec.seed = 9;
  spec.n_per_camera = 30000;
  spec.mean_dt_ns = 60000;  // ~1.8 s: many ms bins, some empty
  const Written w = WriteSequence(DatasetFormat::kDsec, dir.path(), spec, true);
  const std::string file = w.path + "/events/left/events.h5";
  h5::Handle f = h5::OpenFile(file);
  const int64_t t_offset = h5::ReadInt64Scalar(f.get(), file, "/t_offset");
  EXPECT_EQ(t_offset, internal::FloorDiv(spec.t0_ns, 1000) - 12345);

  h5::Handle t = h5::OpenDataset(f.get(), file, "/events/t");
  h5::Handle ms = h5::OpenDataset(f.get(), file, "/ms_to_idx");
  EXPECT_EQ(h5::QueryDtype(t.get(), file, "t"), h5::Dtype::kU32);
  EXPECT_EQ(h5::QueryDtype(ms.get(), file, "ms"), h5::Dtype::kU64);
  const std::size_t n = static_cast<std::size_t>(h5::Dims(t.get(), file, "t")[0]);
  const std::size_t m = static_cast<std::size_t>(h5::Dims(ms.get(), file, "ms")[0]);
  std::vector<uint32_t> tv(n);
  std::vector<uint64_t> mv(m);
  h5::ReadAll(t.get(), H5T_NATIVE_UINT32, tv.data(), file, "t");
  h5::ReadAll(ms.get(), H5T_NATIVE_UINT64, mv.data(), file, "ms");
  ASSERT_EQ(n, w.events.left.size());
  // Stored t = absolute us - t_offset.
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(int64_t{tv[i]} + t_offset, w.events.left.t_ns[i] / 1000) << i;
  // ms_to_idx[ms] = first index with t >= ms * 1000, for every ms up to one past the last event.
  ASSERT_EQ(m, static_cast<std::size_t>(tv.back() / 1000 + 2));
  for (std::size_t k = 0; k < m; ++k) {
    const auto lb = std::lower_bound(tv.begin(), tv.end(), static_cast<uint32_t>(k * 1000)) - tv.begin();
    ASSERT_EQ(mv[k], static_cast<uint64_t>(lb)) << "ms " << k;
  }
  // Filter pipeline: one Blosc filter, cd_values {2, 2, typesize, chunk bytes, clevel 5, shuffle 1, zstd 5}.
  for (const auto& [name, typesize] : std::vector<std::pair<std::string, unsigned>>{
           {"/events/x", 2}, {"/events/y", 2}, {"/events/t", 4}, {"/events/p", 1}, {"/ms_to_idx", 8}}) {
    h5::Handle d = h5::OpenDataset(f.get(), file, name);
    h5::Handle dcpl(H5Dget_create_plist(d.get()), H5Pclose);
    ASSERT_EQ(H5Pget_nfilters(dcpl.get()), 1) << name;
    unsigned flags = 0, cd[8] = {0}, config = 0;
    std::size_t n_cd = 8;
    char fname[64];
    EXPECT_EQ(H5Pget_filter2(dcpl.get(), 0, &flags, &n_cd, cd, sizeof(fname), fname, &config), 32001) << name;
    ASSERT_EQ(n_cd, 7u) << name;
    EXPECT_EQ(cd[0], 2u);
    EXPECT_EQ(cd[2], typesize) << name;
    EXPECT_EQ(cd[3], typesize * 4096u) << name;  // chunk_events = 4096
    EXPECT_EQ(cd[4], 5u);
    EXPECT_EQ(cd[5], 1u);
    EXPECT_EQ(cd[6], 5u);
  }
}

// AppendableDataset hands HDF5 whole chunks and stages the rest: batches of any size, with and
// without Blosc, read back as appended, including the last partial chunk written by Close().
TEST(H5Append, UnalignedBatchesReadBackAsAppended) {
  TempDir dir("append");
  for (const bool compress : {false, true}) {
    if (compress && !h5::FilterAvailable(32001)) continue;
    const std::string file = dir.path() + (compress ? "/z.h5" : "/r.h5");
    constexpr hsize_t kChunk = 4096;
    Rng rng(17);
    std::vector<uint32_t> all;
    {
      h5::Handle f = h5::CreateFile(file);
      h5::AppendableDataset d(f.get(), file, "/v", H5T_STD_U32LE, H5T_NATIVE_UINT32, {2}, kChunk,
                              h5::Compression{compress, 5});
      for (int batch = 0; batch < 200; ++batch) {
        const hsize_t rows = batch % 50 == 7 ? 3 * kChunk : rng.UniformInt(3000);  // also empty and multi-chunk
        std::vector<uint32_t> v(2 * rows);
        for (uint32_t& x : v) x = static_cast<uint32_t>(rng.UniformInt(1u << 31));
        d.Append(v.data(), rows);
        all.insert(all.end(), v.begin(), v.end());
        ASSERT_EQ(d.rows() * 2, all.size());
      }
      d.Close();
    }
    h5::Handle f = h5::OpenFile(file);
    h5::Handle d = h5::OpenDataset(f.get(), file, "/v");
    const std::vector<hsize_t> dims = h5::Dims(d.get(), file, "v");
    ASSERT_EQ(dims.size(), 2u);
    ASSERT_EQ(dims[0] * 2, all.size()) << (compress ? "blosc" : "raw");
    std::vector<uint32_t> back(all.size());
    h5::ReadAll(d.get(), H5T_NATIVE_UINT32, back.data(), file, "v");
    EXPECT_EQ(back, all) << (compress ? "blosc" : "raw");
  }
}

// Streaming writers: HDF5's live heap must not grow with the number of chunks a file has (it did
// with the version-1 B-tree chunk index of the 1.8 file format: 6.6 MB here, ~330 bytes per chunk).
TEST(H5Append, HeapDoesNotGrowWithTheChunkCount) {
  TempDir dir("append");
  const std::string file = dir.path() + "/a.h5";
  constexpr hsize_t kChunk = 64;
  h5::Handle f = h5::CreateFile(file);
  h5::AppendableDataset d(f.get(), file, "/v", H5T_STD_U32LE, H5T_NATIVE_UINT32, {}, kChunk, h5::Compression{});
  std::vector<uint32_t> v(kChunk);
  std::size_t heap_at_5k = 0;
  for (int c = 0; c < 25000; ++c) {
    for (hsize_t i = 0; i < kChunk; ++i) v[i] = static_cast<uint32_t>(c * kChunk + i);
    d.Append(v.data(), kChunk);
    if (c + 1 == 5000) heap_at_5k = mallinfo2().uordblks;
  }
  const std::size_t heap_at_25k = mallinfo2().uordblks;
  const double growth = static_cast<double>(heap_at_25k) - static_cast<double>(heap_at_5k);
  EXPECT_LT(growth, 256.0 * 1024) << "live heap grew by " << growth << " bytes over 20000 chunks";
  d.Close();
  h5::Handle g = h5::OpenFile(file);
  h5::Handle r = h5::OpenDataset(g.get(), file, "/v");
  std::vector<uint32_t> back(25000 * kChunk);
  ASSERT_EQ(h5::Dims(r.get(), file, "v")[0], back.size());
  h5::ReadAll(r.get(), H5T_NATIVE_UINT32, back.data(), file, "v");
  for (std::size_t i = 0; i < back.size(); ++i) ASSERT_EQ(back[i], i);
}

TEST(DsecIo, TimesAreFlooredToMicroseconds) {
  TempDir dir("floor");
  testing::EventSpec spec;
  spec.seed = 13;
  spec.n_per_camera = 5000;
  spec.t0_ns = kNsPerSec;
  spec.quantum_ns = 7;  // not microseconds
  const Written w = WriteSequence(DatasetFormat::kDsec, dir.path(), spec, false);
  const Sequence seq = OpenSequence(w.path);
  StereoEvents ev;
  seq.OpenEvents()->ReadUntil(kMax, &ev);
  ASSERT_EQ(ev.left.size(), w.events.left.size());
  for (std::size_t i = 0; i < ev.left.size(); ++i) {
    ASSERT_EQ(ev.left.t_ns[i], w.events.left.t_ns[i] / 1000 * 1000) << i;
  }
}

TEST(DsecIo, RectifyMapAgreesWithCamToCamLut) {
  TempDir dir("rectmap");
  testing::EventSpec spec;
  spec.n_per_camera = 2000;
  const Written w = WriteSequence(DatasetFormat::kDsec, dir.path(), spec, true);
  const Sequence seq = OpenSequence(w.path);
  ASSERT_EQ(seq.rectify_map_left, w.path + "/events/left/rectify_map.h5");
  ASSERT_EQ(seq.rectify_map_right, w.path + "/events/right/rectify_map.h5");
  // The written maps (Newton undistortion of CameraIntrinsics) against the calibration's OpenCV LUT.
  for (int cam = 0; cam < 2; ++cam) {
    const RectificationMaps lut = cam == 0 ? BuildLeftMaps(seq.rig) : BuildRightMaps(seq.rig);
    const std::string file = cam == 0 ? seq.rectify_map_left : seq.rectify_map_right;
    const internal::RectLut map = internal::LoadDsecRectifyMap(file, lut.raw_width, lut.raw_height);
    double max_diff = 0.0;
    std::size_t compared = 0, nan_mismatch = 0;
    for (std::size_t i = 0; i < map.x.size(); ++i) {
      const bool lut_ok = !std::isnan(lut.raw_to_rect_x[i]);
      const bool inside = map.x[i] >= 0 && map.x[i] <= lut.rect_width - 1 && map.y[i] >= 0 && map.y[i] <= lut.rect_height - 1;
      if (lut_ok != inside) ++nan_mismatch;
      if (!lut_ok || !inside) continue;
      max_diff = std::max({max_diff, std::abs(double(map.x[i]) - lut.raw_to_rect_x[i]),
                           std::abs(double(map.y[i]) - lut.raw_to_rect_y[i])});
      ++compared;
    }
    EXPECT_GT(compared, map.x.size() * 9 / 10);
    EXPECT_LT(max_diff, 1e-3) << "camera " << cam;  // float32 storage: ~3e-5 px at 640 px
    EXPECT_EQ(nan_mismatch, 0u) << "camera " << cam;
    // The sequence uses the file's values (NaN outside the rectified image).
    const RectificationMaps& used = cam == 0 ? seq.rect_left : seq.rect_right;
    for (std::size_t i = 0; i < map.x.size(); i += 97) {
      if (std::isnan(used.raw_to_rect_x[i])) continue;
      ASSERT_EQ(used.raw_to_rect_x[i], map.x[i]);
      ASSERT_EQ(used.raw_to_rect_y[i], map.y[i]);
    }
  }
  // Without rectify_map.h5 the calibration LUT is used.
  fs::remove(w.path + "/events/left/rectify_map.h5");
  const Sequence seq2 = OpenSequence(w.path);
  EXPECT_TRUE(seq2.rectify_map_left.empty());
  EXPECT_FALSE(seq2.rectify_map_right.empty());
  const RectificationMaps lut = BuildLeftMaps(seq2.rig);
  EXPECT_EQ(std::memcmp(seq2.rect_left.raw_to_rect_x.data(), lut.raw_to_rect_x.data(), lut.raw_to_rect_x.size() * 4), 0);
}

TEST(MvsecIo, AbsoluteEpochStampsKeepFloat64Precision) {
  TempDir dir("epoch");
  testing::EventSpec spec;
  spec.seed = 17;
  spec.n_per_camera = 20000;
  spec.t0_ns = 1504645177500200300LL;  // indoor_flying1 clock (s since epoch)
  spec.quantum_ns = 1;
  const Written w = WriteSequence(DatasetFormat::kMvsec, dir.path(), spec);
  StereoEvents ev;
  OpenSequence(w.path).OpenEvents()->ReadUntil(kMax, &ev);
  ASSERT_EQ(ev.left.size(), w.events.left.size());
  // float64 at 1.5e9 s has a 2^-22 s (238 ns) spacing: each stamp is its nearest double.
  for (std::size_t i = 0; i < ev.left.size(); ++i) {
    ASSERT_LE(std::abs(ev.left.t_ns[i] - w.events.left.t_ns[i]), 120) << i;
    if (i > 0) {
      ASSERT_GE(ev.left.t_ns[i], ev.left.t_ns[i - 1]);
    }
  }
}

TEST(TimeConversion, DoubleSecondsExactToNs) {
  // Relative stamps below ~2e6 s survive ns -> double -> ns exactly; epoch stamps to 1/2 spacing.
  Rng rng(21);
  for (int i = 0; i < 100000; ++i) {
    const int64_t t = static_cast<int64_t>(rng.UniformInt(2'000'000 * kNsPerSec));
    int64_t back = 0;
    ASSERT_TRUE(internal::DoubleSecondsToNs(internal::NsToDoubleSeconds(t), &back));
    ASSERT_EQ(back, t);
    const int64_t te = 1'500'000'000 * kNsPerSec + t % (100 * kNsPerSec);
    ASSERT_TRUE(internal::DoubleSecondsToNs(internal::NsToDoubleSeconds(te), &back));
    ASSERT_LE(std::abs(back - te), 120);
  }
  // The inline rounding equals the libm reference floor(t) 1e9 + llround(frac 1e9) on random
  // stamps (relative, epoch, negative) and on fractions at and next to half a nanosecond.
  auto reference = [](double t_s) {
    const double s = std::floor(t_s);
    return static_cast<int64_t>(s) * 1000000000LL + static_cast<int64_t>(std::llround((t_s - s) * 1e9));
  };
  std::vector<double> probes = {0.0, 1e-9, 0.5e-9, 1.5e-9, 2.5e-9, 0.9999999995, 0.99999999999999989,
                                -1e-9, -0.5e-9, -0.9999999995, 1518196270.8725815, 9.1e9, -9.1e9};
  for (int i = 0; i < 200000; ++i) {
    const double u = rng.Uniform(0.0, 1.0);
    probes.push_back(u * 3000.0);
    probes.push_back(1.4e9 + u * 2e8);
    probes.push_back(-u * 100.0);
    const double half = (std::floor(u * 1e9) + 0.5) / 1e9;  // near k + 1/2 ns
    probes.push_back(half);
    probes.push_back(std::nextafter(half, 0.0));
    probes.push_back(std::nextafter(half, 1.0));
  }
  for (double t : probes) {
    int64_t got = 0;
    ASSERT_TRUE(internal::DoubleSecondsToNs(t, &got)) << t;
    ASSERT_EQ(got, reference(t)) << std::hexfloat << t;
  }
  int64_t v = 0;
  EXPECT_FALSE(internal::DoubleSecondsToNs(std::numeric_limits<double>::infinity(), &v));
  EXPECT_FALSE(internal::DoubleSecondsToNs(-std::numeric_limits<double>::infinity(), &v));
  EXPECT_TRUE(internal::DoubleSecondsToNs(-0.25, &v));
  EXPECT_EQ(v, -250000000);
  EXPECT_FALSE(internal::DoubleSecondsToNs(std::nan(""), &v));
  EXPECT_FALSE(internal::DoubleSecondsToNs(1e300, &v));
}

TEST(GroundTruth, DatasetOwnFilesAndOverride) {
  TempDir dir("gt");
  testing::EventSpec spec;
  spec.n_per_camera = 1000;
  spec.t0_ns = 10 * kNsPerSec;
  Trajectory gt;
  Rng rng(4);
  for (int i = 0; i < 50; ++i) {
    const Vec3 w(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    gt.Push(spec.t0_ns + i * 11 * kNsPerMs, MakeSE3(Mat3(Eigen::AngleAxisd(w.norm(), w.normalized())), w));
  }
  // TUM text keeps 9 decimals (1e-9 per component); HDF5 float64 poses are exact up to the
  // SO(3) re-orthonormalisation of SE3FromMatrix.
  auto expect_same = [&](const Trajectory& t, double tol) {
    ASSERT_EQ(t.size(), gt.size());
    for (std::size_t i = 0; i < t.size(); ++i) {
      EXPECT_EQ(t.stamp_ns(i), gt.stamp_ns(i));
      EXPECT_THAT(t.pose(i).matrix(), testing::EigenNear(gt.pose(i).matrix(), tol));
    }
  };
  // MVSEC: <name>_gt.hdf5 davis/left/pose + pose_ts.
  const Written m = WriteSequence(DatasetFormat::kMvsec, dir / "mvsec", spec);
  WriteMvsecGt(dir / "mvsec/indoor_flying1_gt.hdf5", gt);
  const Sequence sm = OpenSequence(dir / "mvsec");  // the folder form
  ASSERT_TRUE(sm.gt.has_value());
  EXPECT_EQ(sm.gt_source, dir / "mvsec/indoor_flying1_gt.hdf5");
  expect_same(*sm.gt, 1e-14);
  const Trajectory direct = internal::LoadMvsecGt(dir / "mvsec/indoor_flying1_gt.hdf5");
  expect_same(direct, 1e-14);
  // RPG: groundtruth.txt.
  const Written r = WriteSequence(DatasetFormat::kRpg, dir / "rpg", spec);
  WriteTum(r.path + "/groundtruth.txt", gt);
  const Sequence sr = OpenSequence(r.path);
  ASSERT_TRUE(sr.gt.has_value());
  expect_same(*sr.gt, 2e-9);
  // DSEC: no GT of its own; a groundtruth.txt in the folder (simulator twins) or --gt.
  const Written d = WriteSequence(DatasetFormat::kDsec, dir / "dsec", spec);
  EXPECT_FALSE(OpenSequence(d.path).gt.has_value());
  WriteTum(d.path + "/groundtruth.txt", gt);
  EXPECT_TRUE(OpenSequence(d.path).gt.has_value());
  Trajectory other = gt.Slice(gt.stamp_ns(10), gt.stamp_ns(20));
  WriteTum(dir / "other.txt", other);
  OpenOptions o;
  o.gt = dir / "other.txt";
  const Sequence so = OpenSequence(d.path, o);
  ASSERT_TRUE(so.gt.has_value());
  EXPECT_EQ(so.gt->size(), 11u);
  EXPECT_EQ(so.gt_source, dir / "other.txt");
}

TEST(Detection, FormatsAndAmbiguity) {
  TempDir dir("detect");
  testing::EventSpec spec;
  spec.n_per_camera = 100;
  const Written d = WriteSequence(DatasetFormat::kDsec, dir / "d", spec);
  const Written m = WriteSequence(DatasetFormat::kMvsec, dir / "m", spec);
  const Written r = WriteSequence(DatasetFormat::kRpg, dir / "r", spec);
  EXPECT_EQ(DetectFormat(d.path), DatasetFormat::kDsec);
  EXPECT_EQ(DetectFormat(d.path + "/"), DatasetFormat::kDsec);
  EXPECT_EQ(DetectFormat(m.path), DatasetFormat::kMvsec);
  EXPECT_EQ(DetectFormat(dir / "m"), DatasetFormat::kMvsec);
  EXPECT_EQ(DetectFormat(r.path), DatasetFormat::kRpg);
  EXPECT_TRUE(testing::ThrowsDataError([&] { DetectFormat(dir / "nothing_here"); }, {dir / "nothing_here", "no such"}));
  MakeDirs(dir / "empty");
  EXPECT_TRUE(testing::ThrowsDataError([&] { DetectFormat(dir / "empty"); }, {dir / "empty", "--format"}));
  fs::copy_file(m.path, dir / "m/indoor_flying2_data.hdf5");
  EXPECT_TRUE(testing::ThrowsDataError([&] { DetectFormat(dir / "m"); }, {"2 MVSEC", "indoor_flying2_data.hdf5"}));
  // The file form still works when the folder is ambiguous.
  EXPECT_EQ(OpenSequence(m.path).name, "indoor_flying1");
  // Forcing a format that does not match.
  OpenOptions o;
  o.format = DatasetFormat::kRpg;
  EXPECT_TRUE(testing::ThrowsDataError([&] { OpenSequence(d.path, o); }, {d.path, "calib/left.yaml"}));
  o.format = DatasetFormat::kMvsec;
  EXPECT_TRUE(testing::ThrowsDataError([&] { OpenSequence(d.path, o); }, {d.path, "_data.hdf5"}));
  o.format = DatasetFormat::kDsec;
  EXPECT_EQ(OpenSequence(d.path, o).format, DatasetFormat::kDsec);
}

TEST(Calibration, SearchOrderAndOverride) {
  TempDir dir("calib");
  testing::EventSpec spec;
  spec.n_per_camera = 200;
  const Written d = WriteSequence(DatasetFormat::kDsec, dir.path(), spec);
  EXPECT_EQ(OpenSequence(d.path).calib_source, d.path + "/calibration/cam_to_cam.yaml");
  // <seq>_calibration/cam_to_cam.yaml beside the folder (as DSEC's zips unpack).
  MakeDirs(dir / "zurich_city_04_a_calibration");
  fs::rename(d.path + "/calibration/cam_to_cam.yaml", dir / "zurich_city_04_a_calibration/cam_to_cam.yaml");
  const Sequence beside = OpenSequence(d.path);
  EXPECT_EQ(beside.calib_source, dir / "zurich_city_04_a_calibration/cam_to_cam.yaml");
  ExpectSameRig(beside.rig, d.rig);
  fs::rename(dir / "zurich_city_04_a_calibration", dir / "elsewhere");
  EXPECT_TRUE(testing::ThrowsDataError([&] { OpenSequence(d.path); },
                                       {d.path, "no calibration found", "calibration/cam_to_cam.yaml",
                                        "zurich_city_04_a_calibration/cam_to_cam.yaml", "--calib"}));
  OpenOptions o;
  o.calib = dir / "elsewhere/cam_to_cam.yaml";
  EXPECT_EQ(OpenSequence(d.path, o).calib_source, o.calib);
  o.calib = dir / "elsewhere";  // a folder holding cam_to_cam.yaml
  ExpectSameRig(OpenSequence(d.path, o).rig, d.rig);

  // MVSEC: ESVO left.yaml/right.yaml beside the data file instead of the camchain.
  const Written m = WriteSequence(DatasetFormat::kMvsec, dir / "m", spec);
  fs::remove(dir / "m/camchain-imucam-indoor_flying1.yaml");
  fs::copy_file(testing::SharedData("calib/mvsec/left.yaml"), dir / "m/left.yaml");
  fs::copy_file(testing::SharedData("calib/mvsec/right.yaml"), dir / "m/right.yaml");
  const Sequence sm = OpenSequence(m.path);
  EXPECT_EQ(sm.rig.source, "esvo");
  EXPECT_EQ(sm.rig.left.width, 346);
  StereoEvents ev;
  sm.OpenEvents()->ReadUntil(kMax, &ev);
  EXPECT_TRUE(testing::SameEvents(ev.left, m.events.left));
}

}  // namespace
}  // namespace the_sean
