#include "io_test_util.hpp"

#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "testing/test_utils.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean::testing {

StereoRig DsecRig() { return LoadDsecCamToCam(SharedData("calib/dsec/zurich_city_04_a/cam_to_cam.yaml")); }
StereoRig MvsecRig() { return LoadKalibrCamchain(SharedData("calib/mvsec/camchain-imucam-indoor_flying.yaml")); }
StereoRig RpgRig() { return LoadEsvoCalibration(SharedData("calib/rpg/left.yaml"), SharedData("calib/rpg/right.yaml")); }

namespace {

EventArray MakeCamera(const EventSpec& s, int width, int height, uint64_t stream) {
  Rng rng(HashKeys(s.seed, stream));
  EventArray e;
  e.reserve(s.n_per_camera);
  const int64_t q = std::max<int64_t>(1, s.quantum_ns);
  const uint64_t max_steps = static_cast<uint64_t>(2 * s.mean_dt_ns / q) + 1;
  int64_t t = s.t0_ns;
  for (std::size_t i = 0; i < s.n_per_camera; ++i) {
    t += q * static_cast<int64_t>(rng.UniformInt(max_steps));
    uint16_t x, y;
    if (rng.Uniform() < 0.3) {  // bursts along a few rows (edges), incl. the sensor border
      y = static_cast<uint16_t>((rng.UniformInt(4) * (height - 1)) / 3);
      x = static_cast<uint16_t>(rng.UniformInt(static_cast<uint64_t>(width)));
    } else {
      x = static_cast<uint16_t>(rng.UniformInt(static_cast<uint64_t>(width)));
      y = static_cast<uint16_t>(rng.UniformInt(static_cast<uint64_t>(height)));
    }
    e.push_back(x, y, t, static_cast<uint8_t>(rng.UniformInt(2)));
  }
  return e;
}

}  // namespace

StereoEvents MakeEvents(const EventSpec& spec, const StereoRig& rig) {
  StereoEvents ev;
  ev.left = MakeCamera(spec, rig.left.width, rig.left.height, 0);
  ev.right = MakeCamera(spec, rig.right.width, rig.right.height, 1);
  return ev;
}

void WriteAll(StereoEventWriter* w, const StereoEvents& all, int64_t slice_ns) {
  int64_t t = std::numeric_limits<int64_t>::max();
  int64_t t_last = std::numeric_limits<int64_t>::min();
  for (const EventArray* e : {&all.left, &all.right}) {
    if (!e->empty()) {
      t = std::min(t, e->t_ns.front());
      t_last = std::max(t_last, e->t_ns.back());
    }
  }
  std::size_t il = 0, ir = 0;
  if (t != std::numeric_limits<int64_t>::max()) {
    for (;; t += slice_ns) {
      StereoEvents chunk;
      const std::size_t jl = all.left.LowerBound(t + slice_ns), jr = all.right.LowerBound(t + slice_ns);
      chunk.left.Append(all.left, il, jl);
      chunk.right.Append(all.right, ir, jr);
      w->Append(chunk);
      il = jl;
      ir = jr;
      if (t > t_last) break;
    }
  }
  w->Close();
}

StereoEvents ReadAll(StereoEventSource* src, int64_t window_ns) {
  StereoEvents out;
  int64_t t = std::min(src->left_info().num_events ? src->left_info().t_begin_ns : std::numeric_limits<int64_t>::max(),
                       src->right_info().num_events ? src->right_info().t_begin_ns : std::numeric_limits<int64_t>::max());
  if (t == std::numeric_limits<int64_t>::max()) t = 0;
  for (int guard = 0; guard < 100000000; ++guard) {
    t += window_ns;
    if (!src->ReadUntil(t, &out)) break;
  }
  return out;
}

::testing::AssertionResult SameEvents(const EventArray& a, const EventArray& b, bool with_rect) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes differ: " << a.size() << " vs " << b.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.t_ns[i] != b.t_ns[i] || a.p[i] != b.p[i]) {
      return ::testing::AssertionFailure()
             << "event " << i << ": (" << a.x[i] << ", " << a.y[i] << ", " << a.t_ns[i] << ", " << int(a.p[i])
             << ") vs (" << b.x[i] << ", " << b.y[i] << ", " << b.t_ns[i] << ", " << int(b.p[i]) << ")";
    }
  }
  if (with_rect) {
    if (a.xr.size() != a.size() || b.xr.size() != b.size()) {
      return ::testing::AssertionFailure() << "rectified coordinates missing";
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
      const bool same_x = std::memcmp(&a.xr[i], &b.xr[i], sizeof(float)) == 0;
      const bool same_y = std::memcmp(&a.yr[i], &b.yr[i], sizeof(float)) == 0;
      if (!same_x || !same_y) {
        return ::testing::AssertionFailure() << "event " << i << ": rectified (" << a.xr[i] << ", " << a.yr[i]
                                             << ") vs (" << b.xr[i] << ", " << b.yr[i] << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult ThrowsDataError(const std::function<void()>& fn, const std::vector<std::string>& parts) {
  try {
    fn();
  } catch (const DataError& e) {
    const std::string msg = e.what();
    if (msg.find('\n') != std::string::npos) return ::testing::AssertionFailure() << "multi-line message: " << msg;
    for (const auto& p : parts) {
      if (msg.find(p) == std::string::npos) {
        return ::testing::AssertionFailure() << "message lacks '" << p << "': " << msg;
      }
    }
    if (std::getenv("TSB_PRINT_ERRORS") != nullptr) std::fprintf(stderr, "[error message] %s\n", msg.c_str());
    return ::testing::AssertionSuccess() << msg;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "unexpected exception type: " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception thrown";
}

int RunCommand(const std::string& cmd, std::string* out, std::string* err) {
  static int counter = 0;
  std::filesystem::create_directories(BinaryPath("test_scratch"));
  const std::string base = BinaryPath(fmt::format("test_scratch/cmd_{}_{}", ::getpid(), counter++));
  const std::string full = fmt::format("{} >{}.out 2>{}.err", cmd, base, base);
  const int status = std::system(full.c_str());
  if (out != nullptr) *out = ReadBytes(base + ".out");
  if (err != nullptr) *err = ReadBytes(base + ".err");
  std::remove((base + ".out").c_str());
  std::remove((base + ".err").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace the_sean::testing
