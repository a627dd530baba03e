// Read (and write) throughput of the dataset layouts on one core, on files this benchmark writes
// itself into a temporary folder (removed at exit): DSEC Blosc-zstd and uncompressed, MVSEC
// float64 rows, RPG text. Reading = Sequence::OpenEvents + ReadUntil in 10 ms windows with full
// validation, with (rect=1) or without (rect=0) the raw->rectified LUT. items/s = events/s
// (both cameras). Events per camera: TSB_BENCH_EVENTS (default 2000000).
// Run: bench_events_io --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include "synthetic_stream.hpp"
#include "the_sean/events/sequence.hpp"
#include "the_sean/events/writers.hpp"
#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/util/time.hpp"

namespace {

using namespace the_sean;

int64_t EventsPerCamera() {
  const char* s = std::getenv("TSB_BENCH_EVENTS");
  return s != nullptr ? std::atoll(s) : 2000000;
}

enum Kind { kDsecZstd = 0, kDsecRaw = 1, kMvsec = 2, kRpg = 3 };

StereoRig RigFor(Kind k) {
  const std::string d = TSB_SHARED_DATA_DIR;
  if (k == kMvsec) return LoadKalibrCamchain(d + "/calib/mvsec/camchain-imucam-indoor_flying.yaml");
  if (k == kRpg) return LoadEsvoCalibration(d + "/calib/rpg/left.yaml", d + "/calib/rpg/right.yaml");
  return LoadDsecCamToCam(d + "/calib/dsec/zurich_city_04_a/cam_to_cam.yaml");
}

/// Streams `n` events per camera of the synthetic pattern into `w` (10 ms slices).
void Generate(StereoEventWriter* w, const StereoRig& rig, int64_t n, int64_t t0_ns) {
  testing::SyntheticStream gen(rig.left.width, rig.left.height, 2e6, t0_ns, 7);
  int64_t done = 0;
  while (done < n) {
    StereoEvents ev = gen.Next(10 * kNsPerMs);
    w->Append(ev);
    done += static_cast<int64_t>(ev.left.size());
  }
  w->Close();
}

std::unique_ptr<StereoEventWriter> MakeWriter(Kind k, const std::string& dir, const StereoRig& rig) {
  DsecWriteOptions o;
  o.t_offset_us = 36470LL * 1000000;
  o.compress = k == kDsecZstd;
  if (k == kMvsec) return MakeMvsecWriter(dir, "bench", rig);
  if (k == kRpg) return MakeRpgWriter(dir, rig);
  return MakeDsecWriter(dir, rig, o);
}

/// The temporary recordings, written once on first use.
class Recordings {
 public:
  static Recordings& Get() {
    static Recordings r;
    return r;
  }
  const Sequence& Open(Kind k) {
    auto it = seqs_.find(k);
    if (it != seqs_.end()) return it->second;
    const std::string dir = root_ + "/" + std::to_string(k);
    const StereoRig rig = RigFor(k);
    Generate(MakeWriter(k, dir, rig).get(), rig, EventsPerCamera(), 36470LL * kNsPerSec);
    const std::string path = k == kMvsec ? dir + "/bench_data.hdf5" : dir;
    return seqs_.emplace(k, OpenSequence(path)).first->second;
  }
  const std::string& root() const { return root_; }
  ~Recordings() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }

 private:
  Recordings() {
    const char* tmp = std::getenv("TMPDIR");
    root_ = std::string(tmp != nullptr ? tmp : "/tmp") + "/tsb_bench_events_io_" + std::to_string(::getpid());
    std::filesystem::create_directories(root_);
  }
  std::string root_;
  std::map<int, Sequence> seqs_;
};

void BM_Read(benchmark::State& state) {
  const Kind kind = static_cast<Kind>(state.range(0));
  Sequence seq = Recordings::Get().Open(kind);
  seq.options.rectify = state.range(1) != 0;
  int64_t events = 0;
  for (auto _ : state) {
    auto src = seq.OpenEvents();
    int64_t t = std::min(src->left_info().t_begin_ns, src->right_info().t_begin_ns);
    StereoEvents ev;
    for (;;) {
      t += 10 * kNsPerMs;
      ev.clear();
      if (!src->ReadUntil(t, &ev)) break;
      events += static_cast<int64_t>(ev.left.size() + ev.right.size());
      benchmark::DoNotOptimize(ev.left.t_ns.data());
      if (!ev.left.xr.empty()) benchmark::DoNotOptimize(ev.left.xr.data());
    }
  }
  state.SetItemsProcessed(events);
  state.counters["Mev_per_s"] = benchmark::Counter(static_cast<double>(events) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_Write(benchmark::State& state) {
  const Kind kind = static_cast<Kind>(state.range(0));
  const StereoRig rig = RigFor(kind);
  const int64_t n = EventsPerCamera() / 4;
  // Pre-generated slices: the benchmark measures the writer, not the generator.
  std::vector<StereoEvents> slices;
  testing::SyntheticStream gen(rig.left.width, rig.left.height, 2e6, 36470LL * kNsPerSec, 9);
  for (int64_t done = 0; done < n;) {
    slices.push_back(gen.Next(10 * kNsPerMs));
    done += static_cast<int64_t>(slices.back().left.size());
  }
  int64_t events = 0;
  int iter = 0;
  for (auto _ : state) {
    const std::string dir = Recordings::Get().root() + "/write_" + std::to_string(kind) + "_" + std::to_string(iter++);
    DsecWriteOptions o;
    o.t_offset_us = 36470LL * 1000000;
    o.compress = kind == kDsecZstd;
    o.write_rectify_map = false;  // measured separately by the rectify-map cost, not per event
    auto w = kind == kMvsec ? MakeMvsecWriter(dir, "bench", rig)
                            : kind == kRpg ? MakeRpgWriter(dir, rig) : MakeDsecWriter(dir, rig, o);
    for (const auto& s : slices) {
      w->Append(s);
      events += static_cast<int64_t>(s.left.size() + s.right.size());
    }
    w->Close();
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
  state.SetItemsProcessed(events);
  state.counters["Mev_per_s"] = benchmark::Counter(static_cast<double>(events) * 1e-6, benchmark::Counter::kIsRate);
}

void BM_OpenSequence(benchmark::State& state) {
  const Kind kind = static_cast<Kind>(state.range(0));
  const std::string path = Recordings::Get().Open(kind).path;
  for (auto _ : state) benchmark::DoNotOptimize(OpenSequence(path).rect_left.raw_to_rect_x.data());
}

// range(0): 0 DSEC Blosc-zstd, 1 DSEC uncompressed, 2 MVSEC, 3 RPG text; range(1): rectify.
BENCHMARK(BM_Read)->ArgNames({"format", "rect"})->ArgsProduct({{0, 1, 2, 3}, {1, 0}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Write)->ArgNames({"format"})->DenseRange(0, 3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenSequence)->ArgNames({"format"})->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

}  // namespace
