// `the_sean_bench info` end to end (JSON keys and values against the written truth, exit codes,
// one-line errors) and the missing-Blosc-plugin message for reader and writer, produced by
// running the binaries with HDF5_PLUGIN_PATH pointing to an empty folder (HDF5 1.10 then searches
// only that folder instead of its compiled-in default plugin directory).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "io_test_util.hpp"
#include "testing/test_utils.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/trajectory.hpp"
#include "the_sean/util/fs.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

using testing::TempDir;

const std::string kApp = TSB_APP_PATH;
const std::string kTool = TSB_EVENTS_TOOL_PATH;

/// info --json flattened by python's json module into "key=value" lines (value as Python repr).
std::map<std::string, std::string> InfoJson(const std::string& seq, const std::string& extra = "") {
  const std::string flatten =
      "import json,sys\n"
      "d=json.load(sys.stdin)\n"
      "def walk(p,v):\n"
      "  if isinstance(v,dict):\n"
      "    [walk(p+k+'.',x) for k,x in v.items()]\n"
      "  else: print(p[:-1]+'='+repr(v))\n"
      "walk('',d)\n";
  const std::string script = testing::BinaryPath("test_scratch/flatten_json.py");
  testing::WriteBytes(script, flatten);
  std::string out, err;
  const int rc = testing::RunCommand(fmt::format("{} info {} --json {} | /usr/bin/python3 {}", kApp, seq, extra, script),
                                     &out, &err);
  EXPECT_EQ(rc, 0) << err;
  std::map<std::string, std::string> kv;
  std::stringstream ss(out);
  std::string line;
  while (std::getline(ss, line)) {
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) kv[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return kv;
}

/// Mean / peak rate over 10 ms bins from the first event (the documented definition).
std::pair<double, double> Rates(const EventArray& e) {
  std::map<int64_t, int64_t> bins;
  for (int64_t t : e.t_ns) ++bins[(t - e.t_ns.front()) / (10 * kNsPerMs)];
  int64_t peak = 0;
  for (const auto& [b, n] : bins) peak = std::max(peak, n);
  const int64_t n_bins = bins.rbegin()->first + 1;
  return {static_cast<double>(e.size()) / (n_bins * 0.01), peak / 0.01};
}

double Num(const std::map<std::string, std::string>& kv, const std::string& key) {
  const auto it = kv.find(key);
  EXPECT_NE(it, kv.end()) << key;
  return it == kv.end() ? -1.0 : std::stod(it->second);
}

TEST(InfoCli, JsonKeysAndValuesMatchTheRecording) {
  TempDir dir("info");
  testing::EventSpec spec;
  spec.seed = 41;
  spec.n_per_camera = 30000;
  spec.t0_ns = 36475170 * kNsPerMs;
  spec.mean_dt_ns = 30000;
  const StereoRig rig = testing::DsecRig();
  const StereoEvents truth = testing::MakeEvents(spec, rig);
  DsecWriteOptions o;
  o.t_offset_us = 36475 * 1000000LL;
  auto w = MakeDsecWriter(dir / "seq", rig, o);
  testing::WriteAll(w.get(), truth, 10 * kNsPerMs);

  auto kv = InfoJson(dir / "seq");
  // Exactly the keys of issue 3 item 4 (gt is null here).
  std::vector<std::string> keys;
  for (const auto& [k, v] : kv) keys.push_back(k);
  const std::vector<std::string> expected = {
      "baseline_m",        "format",          "gt",           "height",          "left.events",
      "left.mean_rate_evs", "left.peak_rate_evs", "left.t_begin_s", "left.t_end_s", "right.events",
      "right.mean_rate_evs", "right.peak_rate_evs", "right.t_begin_s", "right.t_end_s", "width"};
  EXPECT_EQ(keys, expected);
  EXPECT_EQ(kv["format"], "'dsec'");
  EXPECT_EQ(kv["width"], "640");
  EXPECT_EQ(kv["height"], "480");
  EXPECT_EQ(kv["gt"], "None");
  EXPECT_NEAR(Num(kv, "baseline_m"), rig.Baseline(), 1e-6);
  EXPECT_NEAR(Num(kv, "baseline_m"), 0.599, 1e-3);  // zurich_city_04_a (datasets.md 1.4)
  for (const auto& [cam, e] : {std::pair<std::string, const EventArray*>{"left", &truth.left}, {"right", &truth.right}}) {
    EXPECT_EQ(kv[cam + ".events"], std::to_string(e->size()));
    EXPECT_NEAR(Num(kv, cam + ".t_begin_s"), NsToSec(e->t_ns.front()), 1e-9);
    EXPECT_NEAR(Num(kv, cam + ".t_end_s"), NsToSec(e->t_ns.back()), 1e-9);
    const auto [mean, peak] = Rates(*e);
    EXPECT_NEAR(Num(kv, cam + ".mean_rate_evs"), mean, 1e-3);
    EXPECT_NEAR(Num(kv, cam + ".peak_rate_evs"), peak, 1e-3);
  }

  // With ground truth (--gt overrides).
  Trajectory gt;
  for (int i = 0; i < 20; ++i) gt.Push(spec.t0_ns + i * 50 * kNsPerMs, SE3::Identity());
  WriteTum(dir / "gt.txt", gt);
  kv = InfoJson(dir / "seq", "--gt " + dir / "gt.txt");
  EXPECT_EQ(kv["gt.poses"], "20");
  EXPECT_NEAR(Num(kv, "gt.t_begin_s"), NsToSec(gt.t_begin_ns()), 1e-9);
  EXPECT_NEAR(Num(kv, "gt.t_end_s"), NsToSec(gt.t_end_ns()), 1e-9);

  // Text output.
  std::string out, err;
  EXPECT_EQ(testing::RunCommand(fmt::format("{} info {}", kApp, dir / "seq"), &out, &err), 0) << err;
  EXPECT_NE(out.find("format       dsec"), std::string::npos) << out;
  EXPECT_NE(out.find(fmt::format("{} events", truth.left.size())), std::string::npos) << out;
}

TEST(InfoCli, OtherFormats) {
  TempDir dir("info_fmt");
  testing::EventSpec spec;
  spec.n_per_camera = 3000;
  spec.t0_ns = kNsPerSec;
  {
    const StereoRig rig = testing::MvsecRig();
    auto w = MakeMvsecWriter(dir / "m", "indoor_flying1", rig);
    testing::WriteAll(w.get(), testing::MakeEvents(spec, rig), 10 * kNsPerMs);
    auto kv = InfoJson(dir / "m/indoor_flying1_data.hdf5");
    EXPECT_EQ(kv["format"], "'mvsec'");
    EXPECT_EQ(kv["width"], "346");
    EXPECT_NEAR(Num(kv, "baseline_m"), 0.0999, 2e-4);
  }
  {
    const StereoRig rig = testing::RpgRig();
    auto w = MakeRpgWriter(dir / "r", rig);
    testing::WriteAll(w.get(), testing::MakeEvents(spec, rig), 10 * kNsPerMs);
    auto kv = InfoJson(dir / "r", "--format rpg");
    EXPECT_EQ(kv["format"], "'rpg'");
    EXPECT_EQ(kv["height"], "180");
    EXPECT_EQ(kv["left.events"], "3000");
  }
}

TEST(InfoCli, DataErrorsExitOneWithOneLine) {
  TempDir dir("info_err");
  testing::EventSpec spec;
  spec.n_per_camera = 2000;
  const StereoRig rig = testing::RpgRig();
  auto w = MakeRpgWriter(dir / "r", rig);
  testing::WriteAll(w.get(), testing::MakeEvents(spec, rig), 10 * kNsPerMs);
  std::string text = testing::ReadBytes(dir / "r/events_right.txt");
  text.insert(text.find('\n', text.size() / 2) + 1, "0.5 1 2 3 4\n");
  testing::WriteBytes(dir / "r/events_right.txt", text);
  std::string out, err;
  EXPECT_EQ(testing::RunCommand(fmt::format("{} info {}", kApp, dir / "r"), &out, &err), 1);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(dir / "r/events_right.txt:"), std::string::npos) << err;
  EXPECT_NE(err.find("malformed event line"), std::string::npos) << err;

  EXPECT_EQ(testing::RunCommand(fmt::format("{} info {}", kApp, dir / "missing"), &out, &err), 1);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find("no such file or directory"), std::string::npos) << err;
  EXPECT_EQ(testing::RunCommand(fmt::format("{} info {} --format nope", kApp, dir / "r"), &out, &err), 2);
  EXPECT_NE(err.find("auto|dsec|mvsec|rpg"), std::string::npos) << err;
}

TEST(PluginMissing, ReaderAndWriterNameTheDebianPackage) {
  TempDir dir("plugin");
  testing::EventSpec spec;
  spec.n_per_camera = 2000;
  const StereoRig rig = testing::DsecRig();
  const StereoEvents ev = testing::MakeEvents(spec, rig);
  DsecWriteOptions o;
  auto wz = MakeDsecWriter(dir / "zstd", rig, o);
  testing::WriteAll(wz.get(), ev, 10 * kNsPerMs);
  o.compress = false;
  auto wr = MakeDsecWriter(dir / "raw", rig, o);
  testing::WriteAll(wr.get(), ev, 10 * kNsPerMs);
  MakeDirs(dir / "no_plugins");
  const std::string env = "HDF5_PLUGIN_PATH=" + dir / "no_plugins";
  std::string out, err;

  // With the default plugin directory both read.
  EXPECT_EQ(testing::RunCommand(fmt::format("{} info {}", kApp, dir / "zstd"), &out, &err), 0) << err;
  // Without it only the uncompressed one does; the other names the file and the package.
  EXPECT_EQ(testing::RunCommand(fmt::format("{} {} info {}", env, kApp, dir / "raw"), &out, &err), 0) << err;
  EXPECT_EQ(testing::RunCommand(fmt::format("{} {} info {}", env, kApp, dir / "zstd"), &out, &err), 1);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(dir / "zstd/events/left/events.h5"), std::string::npos) << err;
  EXPECT_NE(err.find("install Debian package hdf5-filter-plugin-blosc-serial"), std::string::npos) << err;

  // The writer refuses to write Blosc without the plugin (instead of silently not compressing).
  EXPECT_EQ(testing::RunCommand(fmt::format("{} {} write-dsec {} 1000", env, kTool, dir / "w1"), &out, &err), 1);
  EXPECT_NE(err.find("hdf5-filter-plugin-blosc-serial"), std::string::npos) << err;
  EXPECT_FALSE(FileExists(dir / "w1/events/left/events.h5"));
  EXPECT_EQ(testing::RunCommand(fmt::format("{} {} write-dsec {} 1000 --uncompressed", env, kTool, dir / "w2"), &out, &err),
            0)
      << err;
  EXPECT_EQ(testing::RunCommand(fmt::format("{} read {}", kTool, dir / "w2"), &out, &err), 0) << err;
  EXPECT_NE(out.find("left 1000 right 1000"), std::string::npos) << out;
}

}  // namespace
}  // namespace the_sean
