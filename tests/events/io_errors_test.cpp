// Bad input of every kind listed in issue 3 item 5, per format: each must raise one DataError /
// IoError whose single-line message names the file and the problem (index or line). Also the
// positive side of "query the stored dtype": other integer/float widths, big-endian and shape (1,)
// t_offset read identically.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "formats.hpp"
#include "hdf5_util.hpp"
#include "io_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;
using testing::ThrowsDataError;

constexpr int64_t kMax = std::numeric_limits<int64_t>::max();

/// Reads every event of a sequence (throws what the readers throw).
void ReadSequence(const std::string& path, int64_t chunk = 1000) {
  OpenOptions o;
  o.read_chunk_events = chunk;
  const Sequence seq = OpenSequence(path, o);
  auto src = seq.OpenEvents();
  StereoEvents ev;
  while (src->ReadUntil(kMax, &ev)) ev.clear();
}

// ------------------------------------------------------------------------------------------------
// DSEC
// ------------------------------------------------------------------------------------------------

struct DsecArrays {
  std::vector<uint16_t> x, y;
  std::vector<uint32_t> t;
  std::vector<uint8_t> p;
  std::vector<uint64_t> ms;
  int64_t t_offset = 0;
};

template <typename T>
std::vector<T> ReadVec(hid_t f, const std::string& file, const std::string& name, hid_t mem) {
  h5::Handle d = h5::OpenDataset(f, file, name);
  std::vector<T> v(static_cast<std::size_t>(h5::Dims(d.get(), file, name)[0]));
  h5::ReadAll(d.get(), mem, v.data(), file, name);
  return v;
}

DsecArrays ReadDsecArrays(const std::string& file) {
  h5::Handle f = h5::OpenFile(file);
  DsecArrays a;
  a.x = ReadVec<uint16_t>(f.get(), file, "/events/x", H5T_NATIVE_UINT16);
  a.y = ReadVec<uint16_t>(f.get(), file, "/events/y", H5T_NATIVE_UINT16);
  a.t = ReadVec<uint32_t>(f.get(), file, "/events/t", H5T_NATIVE_UINT32);
  a.p = ReadVec<uint8_t>(f.get(), file, "/events/p", H5T_NATIVE_UINT8);
  a.ms = ReadVec<uint64_t>(f.get(), file, "/ms_to_idx", H5T_NATIVE_UINT64);
  a.t_offset = h5::ReadInt64Scalar(f.get(), file, "/t_offset");
  return a;
}

/// One dataset of a hand-made file: stored type, shape and values (converted from double).
struct Ds {
  std::string name;
  hid_t file_type;
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

template <typename T>
std::vector<double> AsDoubles(const std::vector<T>& v) {
  return std::vector<double>(v.begin(), v.end());
}

void WriteH5(const std::string& path, const std::vector<Ds>& sets) {
  h5::Handle f = h5::CreateFile(path);
  for (const Ds& d : sets) {
    if (H5Tget_class(d.file_type) == H5T_STRING) {
      std::vector<char> s(d.values.size() * H5Tget_size(d.file_type), 'a');
      h5::WriteArray(f.get(), path, d.name, d.file_type, d.file_type, d.dims, s.data());
    } else {
      h5::WriteArray(f.get(), path, d.name, d.file_type, H5T_NATIVE_DOUBLE, d.dims, d.values.data());
    }
  }
}

/// The datasets of a DSEC events.h5 with the usual types; callers edit the list.
std::vector<Ds> DsecSets(const DsecArrays& a) {
  const hsize_t n = a.t.size();
  return {{"/events/x", H5T_STD_U16LE, {n}, AsDoubles(a.x)},
          {"/events/y", H5T_STD_U16LE, {n}, AsDoubles(a.y)},
          {"/events/t", H5T_STD_U32LE, {n}, AsDoubles(a.t)},
          {"/events/p", H5T_STD_U8LE, {n}, AsDoubles(a.p)},
          {"/ms_to_idx", H5T_STD_U64LE, {a.ms.size()}, AsDoubles(a.ms)},
          {"/t_offset", H5T_STD_I64LE, {}, {static_cast<double>(a.t_offset)}}};
}

Ds* Find(std::vector<Ds>* sets, const std::string& name) {
  for (Ds& d : *sets) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

class DsecErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<TempDir>("dsec_err");
    seq_ = dir_->path() + "/zurich_city_04_a";
    testing::EventSpec spec;
    spec.seed = 3;
    spec.n_per_camera = 5000;
    spec.t0_ns = 36470 * kNsPerSec;
    truth_ = testing::MakeEvents(spec, testing::DsecRig());
    DsecWriteOptions o;
    o.compress = false;
    o.chunk_events = 1024;
    o.t_offset_us = 36470 * 1000000LL;
    auto w = MakeDsecWriter(seq_, testing::DsecRig(), o);
    testing::WriteAll(w.get(), truth_, 5 * kNsPerMs);
    left_ = seq_ + "/events/left/events.h5";
    arrays_ = ReadDsecArrays(left_);
  }
  /// Rewrites the left events.h5 from `sets`.
  void Rewrite(const std::vector<Ds>& sets) {
    fs::remove(left_);
    WriteH5(left_, sets);
  }

  std::unique_ptr<TempDir> dir_;
  std::string seq_, left_;
  StereoEvents truth_;
  DsecArrays arrays_;
};

TEST_F(DsecErrors, MissingFilesAndDatasets) {
  fs::rename(seq_ + "/events/right/events.h5", seq_ + "/moved.h5");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {seq_ + "/events/right/events.h5", "missing"}));
  fs::rename(seq_ + "/moved.h5", seq_ + "/events/right/events.h5");
  for (const std::string missing : {"/events/t", "/events/p", "/ms_to_idx", "/t_offset"}) {
    std::vector<Ds> sets = DsecSets(arrays_);
    sets.erase(std::remove_if(sets.begin(), sets.end(), [&](const Ds& d) { return d.name == missing; }), sets.end());
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "missing dataset '" + missing + "'"})) << missing;
  }
}

TEST_F(DsecErrors, WrongRankDtypeAndLength) {
  const hsize_t n = arrays_.t.size();
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Find(&sets, "/events/x")->dims = {n / 2, 2};
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/events/x' must be 1-D", "(2500, 2)"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Find(&sets, "/events/x")->file_type = H5T_IEEE_F32LE;
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/events/x' has dtype float32", "integer"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    h5::Init();
    h5::Handle str(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(str.get(), 4);
    Find(&sets, "/events/p")->file_type = str.get();
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/events/p' has unsupported dtype string"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Find(&sets, "/t_offset")->file_type = H5T_IEEE_F64LE;
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/t_offset' has dtype float64"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Find(&sets, "/t_offset")->dims = {1, 1};
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/t_offset' must be a scalar"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Ds* y = Find(&sets, "/events/y");
    y->values.pop_back();
    y->dims = {n - 1};
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); },
                                {left_, fmt::format("'/events/y' has {} elements but '/events/t' has {}", n - 1, n)}));
  }
}

TEST_F(DsecErrors, AbsurdChunkSizeIsRejectedBeforeReading) {
  // A corrupt layout message can claim gigabyte chunks; HDF5 would allocate one per read.
  std::vector<Ds> sets = DsecSets(arrays_);
  sets.erase(std::remove_if(sets.begin(), sets.end(), [](const Ds& d) { return d.name == "/events/t"; }), sets.end());
  Rewrite(sets);
  {
    h5::Handle f(H5Fopen(left_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    const hsize_t n = arrays_.t.size(), maxdims = H5S_UNLIMITED, chunk = hsize_t{1} << 25;  // 128 MiB of u32
    h5::Handle space(H5Screate_simple(1, &n, &maxdims), H5Sclose);
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    h5::Handle d(H5Dcreate2(f.get(), "/events/t", H5T_STD_U32LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                 H5Dclose);
    ASSERT_TRUE(d.valid());
  }
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/events/t' has chunks of 134217728 bytes"}));
}

TEST_F(DsecErrors, MissingChunksAreNotReadAsFillValues) {
  // A chunked /events/x whose last chunks were never written (interrupted writer).
  std::vector<Ds> sets = DsecSets(arrays_);
  sets.erase(std::remove_if(sets.begin(), sets.end(), [](const Ds& d) { return d.name == "/events/x"; }), sets.end());
  Rewrite(sets);
  {
    h5::Handle f(H5Fopen(left_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    const hsize_t n = arrays_.t.size(), maxdims = H5S_UNLIMITED, chunk = 1000, half = 2000;
    h5::Handle space(H5Screate_simple(1, &n, &maxdims), H5Sclose);
    h5::Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
    H5Pset_chunk(dcpl.get(), 1, &chunk);
    h5::Handle d(H5Dcreate2(f.get(), "/events/x", H5T_STD_U16LE, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                 H5Dclose);
    const hsize_t start = 0;
    h5::Handle fs(H5Dget_space(d.get()), H5Sclose);
    H5Sselect_hyperslab(fs.get(), H5S_SELECT_SET, &start, nullptr, &half, nullptr);
    h5::Handle ms(H5Screate_simple(1, &half, nullptr), H5Sclose);
    ASSERT_GE(H5Dwrite(d.get(), H5T_NATIVE_UINT16, ms.get(), fs.get(), H5P_DEFAULT, arrays_.x.data()), 0);
  }
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "'/events/x' has 2 of its 5 chunks stored"}));
}

TEST_F(DsecErrors, OtherStoredDtypesAreConverted) {
  // int32 x, int64 y, uint64 t, int16 p, big-endian ms_to_idx, t_offset of shape (1,).
  std::vector<Ds> sets = DsecSets(arrays_);
  Find(&sets, "/events/x")->file_type = H5T_STD_I32LE;
  Find(&sets, "/events/y")->file_type = H5T_STD_I64BE;
  Find(&sets, "/events/t")->file_type = H5T_STD_U64LE;
  Find(&sets, "/events/p")->file_type = H5T_STD_I16BE;
  Find(&sets, "/ms_to_idx")->file_type = H5T_STD_I64BE;
  Find(&sets, "/t_offset")->dims = {1};
  Rewrite(sets);
  const Sequence seq = OpenSequence(seq_);
  StereoEvents ev;
  auto src = seq.OpenEvents();
  src->ReadUntil(kMax, &ev);
  EXPECT_TRUE(testing::SameEvents(ev.left, truth_.left));
  auto src2 = seq.OpenEvents();
  const int64_t t_mid = truth_.left.t_ns[truth_.left.size() / 2];
  src2->SeekTo(t_mid);
  StereoEvents rest;
  src2->ReadUntil(kMax, &rest);
  EXPECT_EQ(rest.left.size(), truth_.left.size() - truth_.left.LowerBound(t_mid));
}

TEST_F(DsecErrors, PixelPolarityAndTimeViolationsNameTheIndex) {
  {
    DsecArrays a = arrays_;
    a.x[1234] = 640;
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 1234", "x = 640", "width 640"}));
  }
  {
    DsecArrays a = arrays_;
    a.y[4321] = 480;
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 4321", "y = 480", "height 480"}));
  }
  {
    std::vector<Ds> sets = DsecSets(arrays_);
    Find(&sets, "/events/x")->file_type = H5T_STD_I16LE;
    Find(&sets, "/events/x")->values[77] = -1;
    Rewrite(sets);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 77", "x = -1"}));
  }
  {
    DsecArrays a = arrays_;
    a.p[2999] = 2;
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 2999", "polarity 2", "not 0 or 1"}));
  }
  {
    DsecArrays a = arrays_;
    a.t[3500] = a.t[3499] - 1;  // inside the 4th read block of 1000
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 3500", "goes backwards"}));
  }
  {
    DsecArrays a = arrays_;
    a.t[2000] = a.t[1999] - 5;  // first event of a read block: compared with the previous block
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_, "event 2000", "goes backwards"}));
  }
  {
    DsecArrays a = arrays_;
    a.t.back() = a.t.front() - 1;  // the last event before the first: caught when the stream opens
    Rewrite(DsecSets(a));
    EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_).OpenEvents()->left_info(); },
                                {left_, "goes backwards", "before the first"}));
  }
}

TEST_F(DsecErrors, InconsistentMsToIdxOnSeek) {
  DsecArrays a = arrays_;
  const std::size_t k = a.ms.size() / 2;
  a.ms[k] = a.ms[k + 3];  // points past events of millisecond k
  Rewrite(DsecSets(a));
  const Sequence seq = OpenSequence(seq_);
  auto src = seq.OpenEvents();
  const int64_t t = (a.t_offset + static_cast<int64_t>(k) * 1000) * 1000 + 1;
  EXPECT_TRUE(ThrowsDataError([&] { src->SeekTo(t); }, {left_, fmt::format("/ms_to_idx[{}]", k), "inconsistent"}));
  a.ms[k] = a.t.size() + 10;
  Rewrite(DsecSets(a));
  auto src2 = OpenSequence(seq_).OpenEvents();
  EXPECT_TRUE(ThrowsDataError([&] { src2->SeekTo(t); }, {left_, "exceeds the number of events"}));
}

TEST_F(DsecErrors, TruncatedAndCorruptFiles) {
  // Compressed files: corrupt the Blosc header of the first chunk of /events/t.
  TempDir dz("dsec_zstd");
  DsecWriteOptions o;
  o.chunk_events = 1024;
  o.t_offset_us = 36470 * 1000000LL;
  auto w = MakeDsecWriter(dz / "seq", testing::DsecRig(), o);
  testing::WriteAll(w.get(), truth_, 5 * kNsPerMs);
  const std::string zleft = dz / "seq/events/left/events.h5";
  haddr_t chunk_addr = 0;
  {
    h5::Handle f = h5::OpenFile(zleft);
    h5::Handle d = h5::OpenDataset(f.get(), zleft, "/events/t");
    hsize_t offset[1] = {0};
    unsigned mask = 0;
    hsize_t size = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(d.get(), offset, &mask, &chunk_addr, &size), 0);
    ASSERT_GT(size, 16u);
  }
  const std::string good = testing::ReadBytes(zleft);
  std::string bad = good;
  for (int i = 0; i < 16; ++i) bad[chunk_addr + i] = static_cast<char>(0xA5 ^ i);
  testing::WriteBytes(zleft, bad);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(dz / "seq"); }, {zleft, "'/events/t'", "corrupt"}));

  // Truncated (half the file; metadata at the end is gone).
  testing::WriteBytes(zleft, good.substr(0, good.size() / 2));
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(dz / "seq"); }, {zleft, "truncated"}));
  // Only the first 100 bytes.
  testing::WriteBytes(zleft, good.substr(0, 100));
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(dz / "seq"); }, {zleft}));
  // Not HDF5 at all.
  testing::WriteBytes(zleft, std::string(4096, 'x'));
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(dz / "seq"); }, {zleft, "not an HDF5 file"}));
  // Empty file.
  testing::WriteBytes(zleft, "");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(dz / "seq"); }, {zleft}));
}

TEST_F(DsecErrors, RectifyMapShapeAndDisagreement) {
  const std::string map = seq_ + "/events/left/rectify_map.h5";
  const internal::RectLut lut = internal::LoadDsecRectifyMap(map, 640, 480);
  std::vector<double> xy(lut.x.size() * 2);
  for (std::size_t i = 0; i < lut.x.size(); ++i) {
    xy[2 * i] = lut.x[i] + 2.0;  // shifted by 2 px: another calibration
    xy[2 * i + 1] = lut.y[i];
  }
  fs::remove(map);
  WriteH5(map, {{"/rectify_map", H5T_IEEE_F32LE, {480, 640, 2}, xy}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {map, "disagrees with the calibration", "cam_to_cam.yaml"}));
  fs::remove(map);
  WriteH5(map, {{"/rectify_map", H5T_IEEE_F32LE, {240, 640, 2}, std::vector<double>(240 * 640 * 2, 1.0)}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {map, "shape (240, 640, 2)", "expected (480, 640, 2)"}));
  fs::remove(map);
  WriteH5(map, {{"/other", H5T_IEEE_F32LE, {4}, {1, 2, 3, 4}}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {map, "missing dataset '/rectify_map'"}));
}

TEST_F(DsecErrors, CalibrationKeyMissing) {
  const std::string calib = seq_ + "/calibration/cam_to_cam.yaml";
  std::stringstream in(testing::ReadBytes(calib));
  std::string line, out;
  bool skipping = false;
  while (std::getline(in, line)) {
    // Drop the R_rect0 block (its key line and the indented list below it).
    if (line.find("R_rect0:") != std::string::npos) {
      skipping = true;
      continue;
    }
    if (skipping && (line.rfind("  - ", 0) == 0 || line.rfind("    ", 0) == 0 || line.rfind("  -", 0) == 0)) continue;
    skipping = false;
    out += line + "\n";
  }
  ASSERT_EQ(out.find("R_rect0"), std::string::npos);
  testing::WriteBytes(calib, out);
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {calib, "R_rect0"}));
}

// ------------------------------------------------------------------------------------------------
// MVSEC
// ------------------------------------------------------------------------------------------------

class MvsecErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<TempDir>("mvsec_err");
    testing::EventSpec spec;
    spec.seed = 4;
    spec.n_per_camera = 3000;
    spec.t0_ns = 1504645177 * kNsPerSec;
    spec.quantum_ns = 1000;
    truth_ = testing::MakeEvents(spec, testing::MvsecRig());
    auto w = MakeMvsecWriter(dir_->path(), "indoor_flying1", testing::MvsecRig());
    testing::WriteAll(w.get(), truth_, 5 * kNsPerMs);
    data_ = dir_->path() + "/indoor_flying1_data.hdf5";
    for (const EventArray* e : {&truth_.left, &truth_.right}) {
      std::vector<double>& r = e == &truth_.left ? left_rows_ : right_rows_;
      for (std::size_t i = 0; i < e->size(); ++i) {
        r.insert(r.end(), {double(e->x[i]), double(e->y[i]), e->t_ns[i] * 1e-9, e->p[i] ? 1.0 : -1.0});
      }
    }
  }
  void Rewrite(const std::vector<double>& left, hid_t type = H5T_IEEE_F64LE, hsize_t cols = 4, bool with_right = true) {
    fs::remove(data_);
    std::vector<Ds> sets = {{"davis/left/events", type, {left.size() / cols, cols}, left}};
    if (with_right) sets.push_back({"davis/right/events", H5T_IEEE_F64LE, {right_rows_.size() / 4, 4}, right_rows_});
    WriteH5(data_, sets);
  }
  std::unique_ptr<TempDir> dir_;
  std::string data_;
  StereoEvents truth_;
  std::vector<double> left_rows_, right_rows_;
};

TEST_F(MvsecErrors, LayoutErrors) {
  Rewrite(left_rows_, H5T_IEEE_F64LE, 4, /*with_right=*/false);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "missing dataset 'davis/right/events'"}));
  std::vector<double> three(left_rows_.begin(), left_rows_.begin() + 3 * 900);
  Rewrite(three, H5T_IEEE_F64LE, 3);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "'davis/left/events' has shape (900, 3)", "(N, 4)"}));
  Rewrite(left_rows_, H5T_STD_I32LE);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "dtype int32"}));
  // float32 rows are a valid stored type (converted by HDF5): relative stamps, same pixels.
  std::vector<double> rel = left_rows_;
  const double t0 = rel[2];
  for (std::size_t i = 2; i < rel.size(); i += 4) rel[i] -= t0;
  Rewrite(rel, H5T_IEEE_F32LE);
  const Sequence seq = OpenSequence(data_);
  StereoEvents ev;
  seq.OpenEvents()->ReadUntil(kMax, &ev);
  ASSERT_EQ(ev.left.size(), truth_.left.size());
  for (std::size_t i = 0; i < ev.left.size(); ++i) {
    ASSERT_EQ(ev.left.x[i], truth_.left.x[i]);
    ASSERT_EQ(ev.left.p[i], truth_.left.p[i]);
    ASSERT_NEAR(double(ev.left.t_ns[i]), double(truth_.left.t_ns[i] - truth_.left.t_ns[0]), 1e3);  // float32: < 1 us
  }
}

TEST_F(MvsecErrors, EventViolations) {
  auto with = [&](std::size_t row, int col, double v) {
    std::vector<double> r = left_rows_;
    r[row * 4 + col] = v;
    Rewrite(r);
  };
  with(1500, 0, 346);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "event 1500", "(346,", "346x260"}));
  with(10, 1, 12.5);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "event 10", "12.5", "not an integer pixel"}));
  with(2000, 3, 0);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "event 2000", "polarity 0", "-1 or +1"}));
  with(2500, 2, left_rows_[2499 * 4 + 2] - 1e-3);
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "event 2500", "goes backwards"}));
  with(7, 2, std::nan(""));
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_, "event 7", "not a finite time"}));
  // The last event before the first: caught when the stream opens (the run's window comes from it).
  const std::size_t last = left_rows_.size() / 4 - 1;
  with(last, 2, left_rows_[2] - 1.0);
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_).OpenEvents()->left_info(); },
                              {data_, fmt::format("event {}", last), "goes backwards", "before the first"}));
}

TEST_F(MvsecErrors, GroundTruthAndCalibration) {
  const std::string gt = dir_->path() + "/indoor_flying1_gt.hdf5";
  std::vector<double> poses, ts;
  for (int i = 0; i < 10; ++i) {
    for (int k = 0; k < 16; ++k) poses.push_back(k % 5 == 0 ? 1.0 : 0.0);
    ts.push_back(1504645177.5 + 0.011 * i);
  }
  WriteH5(gt, {{"davis/left/pose", H5T_IEEE_F64LE, {10, 4, 4}, poses}, {"davis/left/pose_ts", H5T_IEEE_F64LE, {10}, ts}});
  ASSERT_EQ(OpenSequence(data_).gt->size(), 10u);
  fs::remove(gt);
  WriteH5(gt, {{"davis/left/pose", H5T_IEEE_F64LE, {10, 16}, poses}, {"davis/left/pose_ts", H5T_IEEE_F64LE, {10}, ts}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_); }, {gt, "'davis/left/pose' has shape (10, 16)", "(P, 4, 4)"}));
  fs::remove(gt);
  std::vector<double> bad = poses;
  bad[16 * 3 + 0] = 2.0;  // scaled rotation
  WriteH5(gt, {{"davis/left/pose", H5T_IEEE_F64LE, {10, 4, 4}, bad}, {"davis/left/pose_ts", H5T_IEEE_F64LE, {10}, ts}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_); }, {gt, "davis/left/pose[3]", "rigid"}));
  fs::remove(gt);
  std::vector<double> ts_bad = ts;
  ts_bad[6] = ts_bad[5];
  WriteH5(gt, {{"davis/left/pose", H5T_IEEE_F64LE, {10, 4, 4}, poses}, {"davis/left/pose_ts", H5T_IEEE_F64LE, {10}, ts_bad}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_); }, {gt, "pose_ts[6]", "does not increase"}));
  fs::remove(gt);
  WriteH5(gt, {{"davis/left/pose", H5T_IEEE_F64LE, {10, 4, 4}, poses}});
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_); }, {gt, "missing dataset 'davis/left/pose_ts'"}));
  fs::remove(gt);

  const std::string chain = dir_->path() + "/camchain-imucam-indoor_flying1.yaml";
  std::string text = testing::ReadBytes(chain);
  const std::size_t k = text.find("projection_matrix");
  ASSERT_NE(k, std::string::npos);
  text.replace(k, std::string("projection_matrix").size(), "projection_matrxx");
  testing::WriteBytes(chain, text);
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(data_); }, {chain, "projection_matrix"}));
}

TEST_F(MvsecErrors, TruncatedFile) {
  const std::string good = testing::ReadBytes(data_);
  testing::WriteBytes(data_, good.substr(0, good.size() * 2 / 3));
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(data_); }, {data_}));
}

// ------------------------------------------------------------------------------------------------
// RPG text
// ------------------------------------------------------------------------------------------------

class RpgErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<TempDir>("rpg_err");
    seq_ = dir_->path() + "/rpg_box";
    testing::EventSpec spec;
    spec.seed = 6;
    spec.n_per_camera = 2000;
    spec.t0_ns = 1518196269 * kNsPerSec;
    spec.quantum_ns = 1;
    truth_ = testing::MakeEvents(spec, testing::RpgRig());
    auto w = MakeRpgWriter(seq_, testing::RpgRig());
    testing::WriteAll(w.get(), truth_, 5 * kNsPerMs);
    left_ = seq_ + "/events_left.txt";
    std::stringstream in(testing::ReadBytes(left_));
    std::string line;
    while (std::getline(in, line)) lines_.push_back(line);
  }
  /// Replaces line `n` (1-based) and rewrites the file.
  void SetLine(std::size_t n, const std::string& text) {
    std::vector<std::string> l = lines_;
    l[n - 1] = text;
    std::string out;
    for (const auto& s : l) out += s + "\n";
    testing::WriteBytes(left_, out);
  }
  std::unique_ptr<TempDir> dir_;
  std::string seq_, left_;
  StereoEvents truth_;
  std::vector<std::string> lines_;
};

TEST_F(RpgErrors, MalformedLinesNameTheLine) {
  ASSERT_EQ(lines_.size(), truth_.left.size() + 1);  // header comment + one line per event
  const std::string t = lines_[1500].substr(0, lines_[1500].find(' '));
  const std::vector<std::pair<std::string, std::string>> cases = {
      {t + " 5 x 1", "field 3 (y)"},        {t + " 5 7", "field 4 (p)"},
      {t + " 5 7 1 9", "extra fields"},     {"abc 5 7 1", "field 1 (t)"},
      {t + ",5,7,1", "field 1 (t)"},        {t + " 5.5 7 1", "field 2 (x)"},
      {t + " 5 7 1\r\r", "field 4 (p)"},   {std::string("\x01") + t + " 5 7 1", "field 1 (t)"}};
  for (const auto& [text, what] : cases) {
    SetLine(1501, text);
    EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_ + ":1501:", "malformed event line", what})) << text;
  }
}

TEST_F(RpgErrors, RangeAndOrderViolations) {
  const std::string t = lines_[800].substr(0, lines_[800].find(' '));
  SetLine(801, t + " 240 3 1");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_ + ":801:", "pixel (240, 3)", "240x180"}));
  SetLine(801, t + " 3 -1 1");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_ + ":801:", "pixel (3, -1)"}));
  SetLine(801, t + " 3 4 2");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_ + ":801:", "polarity 2 is not 0 or 1"}));
  SetLine(1801, lines_[10]);  // an early stamp late in the file
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {left_ + ":1801:", "timestamp goes backwards"}));
}

// A last stamp before the first one is reported by the stream info (the run's time window comes from
// it), not only while streaming.
TEST_F(RpgErrors, LastStampBeforeFirstIsReportedByTheScan) {
  SetLine(lines_.size(), "0.000000001 3 4 1");  // before every stamp of the file
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_).OpenEvents()->left_info(); },
                              {left_, "timestamp goes backwards", "before the first"}));
}

TEST_F(RpgErrors, CommentsBlankLinesAndCrlfAreAccepted) {
  std::string out = "# comment\n\n   \t\n";
  for (std::size_t i = 1; i < lines_.size(); ++i) out += lines_[i] + (i % 3 == 0 ? "\r\n" : "\n") + (i % 50 == 0 ? "# c\n" : "");
  out.pop_back();  // no final newline
  testing::WriteBytes(left_, out);
  const Sequence seq = OpenSequence(seq_);
  auto src = seq.OpenEvents();
  EXPECT_EQ(src->left_info().num_events, static_cast<int64_t>(truth_.left.size()));
  EXPECT_EQ(src->left_info().t_end_ns, truth_.left.t_ns.back());
  StereoEvents ev;
  src->ReadUntil(kMax, &ev);
  EXPECT_TRUE(testing::SameEvents(ev.left, truth_.left));
}

TEST_F(RpgErrors, MissingFilesAndCalibrationKeys) {
  fs::remove(seq_ + "/events_right.txt");
  EXPECT_TRUE(ThrowsDataError([&] { ReadSequence(seq_); }, {seq_ + "/events_right.txt", "missing"}));
  const std::string lcal = seq_ + "/calib/left.yaml";
  std::string text = testing::ReadBytes(lcal);
  const std::size_t k = text.find("projection_matrix");
  ASSERT_NE(k, std::string::npos);
  text.replace(k, 10, "PROJECTION");
  testing::WriteBytes(lcal, text);
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {lcal, "projection_matrix"}));
  fs::remove_all(seq_ + "/calib");
  EXPECT_TRUE(ThrowsDataError([&] { OpenSequence(seq_); }, {seq_, "no calibration found", "calib/left.yaml"}));
}

/// The stereo protocol of the three writers (internal::PairWriter): Close completes the files
/// once (a second Close is a no-op), an Append after Close is an InternalError naming the
/// sequence folder (DSEC, RPG) or the events file (MVSEC); the final files are untouched by it.
TEST(StereoWriters, AppendAfterCloseNamesTheOutputAndSecondCloseIsANoOp) {
  TempDir dir("writer_close");
  testing::EventSpec spec;
  spec.n_per_camera = 200;
  spec.t0_ns = kNsPerSec;
  struct Case {
    std::string name;   // in the error message
    std::string check;  // a file that exists once closed
    std::function<std::unique_ptr<StereoEventWriter>()> make;
    StereoRig rig;
  };
  const std::string dsec = dir.path() + "/dsec", mvsec = dir.path() + "/mvsec", rpg = dir.path() + "/rpg";
  DsecWriteOptions o;
  o.compress = false;
  o.t_offset_us = 0;
  const std::vector<Case> cases = {
      {dsec, dsec + "/calibration/cam_to_cam.yaml", [&] { return MakeDsecWriter(dsec, testing::DsecRig(), o); },
       testing::DsecRig()},
      {mvsec + "/indoor_flying1_data.hdf5", mvsec + "/indoor_flying1_data.hdf5",
       [&] { return MakeMvsecWriter(mvsec, "indoor_flying1", testing::MvsecRig()); }, testing::MvsecRig()},
      {rpg, rpg + "/events_right.txt", [&] { return MakeRpgWriter(rpg, testing::RpgRig()); }, testing::RpgRig()},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const StereoEvents events = testing::MakeEvents(spec, c.rig);
    auto w = c.make();
    testing::WriteAll(w.get(), events, 2 * kNsPerMs);  // appends, then closes
    ASSERT_TRUE(fs::exists(c.check));
    const std::string bytes = testing::ReadBytes(c.check);
    EXPECT_NO_THROW(w->Close());
    try {
      w->Append(events);
      ADD_FAILURE() << "no exception thrown";
    } catch (const InternalError& e) {
      EXPECT_EQ(std::string(e.what()), c.name + ": Append after Close");
    }
    EXPECT_EQ(testing::ReadBytes(c.check), bytes);
  }
}

}  // namespace
}  // namespace the_sean
