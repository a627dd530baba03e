// Cross-check with an independent implementation (Debian python3-h5py + python3-hdf5plugin):
// python reads our Blosc-zstd DSEC files and compares them bit-exactly with raw reference
// arrays, then writes its own DSEC files from those arrays, which our reader must return
// bit-exactly. A negative control shows the script detects a single changed event.

#include <gtest/gtest.h>

#include <filesystem>

#include "io_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

using testing::TempDir;

void DumpReference(const std::string& dir, const StereoEvents& ev, int64_t t_offset_us) {
  MakeDirs(dir);
  for (const auto& [cam, e] : {std::pair<std::string, const EventArray*>{"left", &ev.left}, {"right", &ev.right}}) {
    std::vector<int64_t> t_us(e->size());
    for (std::size_t i = 0; i < e->size(); ++i) t_us[i] = e->t_ns[i] / 1000;
    auto bytes = [](const auto& v) {
      return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(v[0]));
    };
    testing::WriteBytes(dir + "/" + cam + "_x.u16", bytes(e->x));
    testing::WriteBytes(dir + "/" + cam + "_y.u16", bytes(e->y));
    testing::WriteBytes(dir + "/" + cam + "_t_us.i64", bytes(t_us));
    testing::WriteBytes(dir + "/" + cam + "_p.u8", bytes(e->p));
  }
  testing::WriteBytes(dir + "/t_offset.i64", std::string(reinterpret_cast<const char*>(&t_offset_us), 8));
}

TEST(H5pyCrossCheck, BothDirectionsBitExact) {
  TempDir dir("h5py");
  testing::EventSpec spec;
  spec.seed = 31;
  spec.n_per_camera = 40000;
  spec.t0_ns = 36475170 * kNsPerMs;  // zurich_city_04_a clock
  const StereoRig rig = testing::DsecRig();
  const StereoEvents truth = testing::MakeEvents(spec, rig);
  DsecWriteOptions o;
  o.t_offset_us = 36475 * 1000000LL;
  o.chunk_events = 4096;
  auto w = MakeDsecWriter(dir / "ours", rig, o);
  testing::WriteAll(w.get(), truth, 4 * kNsPerMs);
  DumpReference(dir / "ref", truth, o.t_offset_us);

  const std::string script = testing::SourcePath("tests/events/h5py_crosscheck.py");
  std::string out, err;
  const int rc = testing::RunCommand(fmt::format("/usr/bin/python3 {} {} {} {}", script, dir / "ours", dir / "ref",
                                                 dir / "theirs"),
                                     &out, &err);
  ASSERT_EQ(rc, 0) << out << err;
  EXPECT_EQ(out, "ok\n");

  // Our reader on the python-written sequence (h5py chunks of 10000, t_offset (1,) on the right).
  OpenOptions oo;
  oo.read_chunk_events = 3333;
  const Sequence theirs = OpenSequence(dir / "theirs", oo);
  const Sequence ours = OpenSequence(dir / "ours", oo);
  StereoEvents a, b;
  theirs.OpenEvents()->ReadUntil(std::numeric_limits<int64_t>::max(), &a);
  ours.OpenEvents()->ReadUntil(std::numeric_limits<int64_t>::max(), &b);
  EXPECT_TRUE(testing::SameEvents(a.left, truth.left));
  EXPECT_TRUE(testing::SameEvents(a.right, truth.right));
  EXPECT_TRUE(testing::SameEvents(a.left, b.left, /*with_rect=*/true));
  EXPECT_TRUE(testing::SameEvents(a.right, b.right, /*with_rect=*/true));
  // Seeking through python's ms_to_idx.
  auto src = theirs.OpenEvents();
  const int64_t t_mid = truth.left.t_ns[truth.left.size() / 3] + 1;
  src->SeekTo(t_mid);
  StereoEvents rest;
  src->ReadUntil(std::numeric_limits<int64_t>::max(), &rest);
  EXPECT_EQ(rest.left.size(), truth.left.size() - truth.left.LowerBound(t_mid));

  // Negative control: one changed x in the reference must be reported.
  StereoEvents changed = truth;
  changed.right.x[12345] ^= 1;
  DumpReference(dir / "ref2", changed, o.t_offset_us);
  const int rc2 = testing::RunCommand(fmt::format("/usr/bin/python3 {} {} {} {}", script, dir / "ours", dir / "ref2",
                                                  dir / "theirs2"),
                                      &out, &err);
  EXPECT_EQ(rc2, 1) << out << err;
  EXPECT_NE(out.find("x/y/p differ"), std::string::npos) << out;
}

}  // namespace
}  // namespace the_sean
