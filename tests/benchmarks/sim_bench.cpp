// Simulator throughput: pixel renders and events per second of the event simulator core, texture
// sampling, and whole twins written in their real layouts (events generated and written per
// second of CPU, one thread).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "the_sean/events/sim/event_simulator.hpp"
#include "the_sean/events/sim/renderer.hpp"
#include "the_sean/events/sim/twin.hpp"
#include "the_sean/util/log.hpp"
#include "the_sean/util/time.hpp"

namespace the_sean {
namespace {

// A camera translating and rotating in front of a textured wall with a box.
struct PlaneRig {
  std::vector<Texture> tex;
  Scene scene;
  Se3Spline spline;
  std::vector<SimCamera> cams;
  PlaneRig(int width, int height, double f) {
    TextureOptions o;
    tex.push_back(Texture::Generate(o, 1));
    SimCamera c;
    c.rays = RayTable::Pinhole(width, height, f, f, 0.5 * (width - 1), 0.5 * (height - 1));
    cams.push_back(c);
    const double z = 2.0;
    scene.planes.push_back(MakeRect(Vec3(-20, -20, z), Vec3::UnitX(), Vec3::UnitY(), 40, 40, 0, "wall"));
    AddBox(&scene, Vec3(0.2, 0.5, 1.2), Vec3::UnitX(), -Vec3::UnitY(), 0.5, 0.4, 0.6, 0, 0.2, "box");
    for (auto& p : scene.planes) p.texel_m = 0.35 * 1.0 * c.rays.alpha_min;
    Trajectory k;
    for (int i = 0; i <= 200; ++i) {
      const double t = i * 0.01;
      k.Push(i * 10 * kNsPerMs, MakeSE3(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * std::sin(t), Vec3::UnitY())),
                                        Vec3(0.5 * std::sin(2 * t), 0.2 * std::cos(t), 0.1 * t)));
    }
    spline = Se3Spline(k);
  }
};

void BM_SimulatorCore(benchmark::State& state) {
  SetLogLevel(LogLevel::kQuiet);
  const int w = static_cast<int>(state.range(0)), h = w * 3 / 4;
  PlaneRig rig(w, h, 0.8 * w);
  SensorOptions sensor;
  RenderOptions render;
  render.per_tile_schedule = state.range(1) != 0;
  int64_t events = 0, pixels = 0;
  for (auto _ : state) {
    EventSimulator sim(rig.scene, &rig.tex, rig.spline, rig.cams, sensor, render, 0.35, 1.0, 1, 1);
    sim.Run(0, kNsPerSec / 2, [&](const std::vector<EventArray>& c) { events += static_cast<int64_t>(c[0].size()); });
    pixels += sim.stats().cameras[0].pixel_renders;
  }
  state.counters["events_per_s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
  state.counters["pixel_renders_per_s"] = benchmark::Counter(static_cast<double>(pixels), benchmark::Counter::kIsRate);
  state.counters["ns_per_pixel_render"] =
      benchmark::Counter(static_cast<double>(pixels), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimulatorCore)->Args({240, 1})->Args({346, 1})->Args({640, 1})->Args({640, 0})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Tile culling of a street-like scene (1000 small planes receding to 200 m along the view, a road and
// two facades) on a 640 x 480 grid of 16 px tiles: every tile's candidate list, by a linear pass over
// all planes' boxes (arg 0) or over the planes of the tile's bins (arg 1, PlaneBins of 4 x 4 tiles,
// binning included). Both give the same lists (tests/events/sim_render_test.cpp).
void BM_TileCandidates(benchmark::State& state) {
  const bool binned = state.range(0) != 0;
  const RayTable rays = RayTable::Pinhole(640, 480, 560.0, 560.0, 319.5, 239.5);
  const TileGrid grid = TileGrid::Build(rays, 16);
  Scene scene;
  uint64_t h = 3;
  auto uni = [&](double a, double b) {
    h = h * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0);
  };
  scene.planes.push_back(MakeRect(Vec3(-6, 1.5, 2), Vec3::UnitX(), Vec3::UnitZ(), 12, 200, 0, "road"));
  scene.planes.push_back(MakeRect(Vec3(-6, 1.5, 2), Vec3::UnitZ(), -Vec3::UnitY(), 200, 11.5, 0, "facadeL"));
  scene.planes.push_back(MakeRect(Vec3(6, 1.5, 2), Vec3::UnitZ(), -Vec3::UnitY(), 200, 11.5, 0, "facadeR"));
  for (int k = 0; k < 1000; ++k) {
    const double z = uni(4.0, 200.0), side = k % 2 == 0 ? -5.8 : 5.8;
    scene.planes.push_back(MakeRect(Vec3(side, uni(-8.0, 1.0), z), Vec3::UnitZ(), Vec3::UnitY(), uni(0.5, 3.0),
                                    uni(0.3, 2.0), 0, "window"));
  }
  std::vector<CameraPlane<float>> planes;
  CameraPlanes<float>(scene, SE3::Identity(), 1e-3, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &planes, nullptr,
                      PlaneOrder::kScene);
  std::vector<float> boxes;
  CompactBoxes(planes, &boxes);
  PlaneBins bins;
  bins.Init(grid, 4);
  std::vector<int32_t> cand;
  int64_t tiles = 0, found = 0;
  for (auto _ : state) {
    if (binned) bins.Build(boxes.data(), planes.size());
    for (int t = 0; t < static_cast<int>(grid.size()); ++t) {
      if (binned) {
        TileCandidates(planes, boxes.data(), bins, grid, t, &cand);
      } else {
        TileCandidates(planes, boxes.data(), grid, t, &cand);
      }
      found += static_cast<int64_t>(cand.size());
    }
    tiles += static_cast<int64_t>(grid.size());
  }
  state.counters["planes_in_view"] = static_cast<double>(planes.size());
  state.counters["candidates_per_tile"] = static_cast<double>(found) / std::max<int64_t>(1, tiles);
  state.counters["ns_per_tile"] = benchmark::Counter(static_cast<double>(tiles), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TileCandidates)->Arg(0)->Arg(1);

void BM_TextureSample(benchmark::State& state) {
  TextureOptions o;
  const Texture t = Texture::Generate(o, 3);
  float acc = 0.0f;
  int64_t n = 0;
  for (auto _ : state) {
    for (int y = 0; y < 64; ++y) {
      for (int x = 0; x < 256; ++x) acc += t.Sample(100.0f + 2.86f * x, 300.0f + 2.86f * y, 0.4f);
    }
    n += 64 * 256;
  }
  benchmark::DoNotOptimize(acc);
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_TextureSample);

// A whole twin (demo preset, 0.5 s) generated and written, one thread.
void BM_TwinDemo(benchmark::State& state) {
  SetLogLevel(LogLevel::kQuiet);
  const std::string dir = (std::filesystem::temp_directory_path() / "tsb_bench_twin").string();
  TwinOptions o = PresetOptions("demo");
  o.duration_s = 0.5;
  o.threads = 1;
  int64_t events = 0;
  for (auto _ : state) {
    const TwinResult r = SimulateTwin(o, dir);
    events += r.left.events + r.right.events;
  }
  std::filesystem::remove_all(dir);
  state.counters["events_per_s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TwinDemo)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime();

// One preset of each dataset family generated and written (RPG text, MVSEC HDF5, DSEC
// Blosc-zstd HDF5), one thread, at the start of its evaluation window: the setup (textures, ray
// tables, the survey of the whole window) is included, so short spans understate the rate of a
// full-length twin (see results/twins/speed.md). Rates are per second of process CPU time.
void BM_TwinPreset(benchmark::State& state, const char* preset, double duration_s) {
  SetLogLevel(LogLevel::kQuiet);
  const std::string dir = (std::filesystem::temp_directory_path() / (std::string("tsb_bench_") + preset)).string();
  TwinOptions o = PresetOptions(preset);
  o.duration_s = duration_s;
  o.threads = 1;
  int64_t events = 0, pixels = 0;
  for (auto _ : state) {
    const TwinResult r = SimulateTwin(o, dir);
    events += r.left.events + r.right.events;
    for (const auto& c : r.sim.cameras) pixels += c.pixel_renders;
  }
  std::filesystem::remove_all(dir);
  state.counters["events"] = static_cast<double>(events) / static_cast<double>(state.iterations());
  state.counters["events_per_cpu_s"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
  state.counters["pixel_renders_per_event"] = static_cast<double>(pixels) / static_cast<double>(std::max<int64_t>(1, events));
}
BENCHMARK_CAPTURE(BM_TwinPreset, rpg_box_2s, "rpg_box", 2.0)->Unit(benchmark::kSecond)->Iterations(1)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_TwinPreset, mvsec_indoor_flying1_1s, "mvsec_indoor_flying1", 1.0)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_TwinPreset, dsec_zurich_city_04a_0_5s, "dsec_zurich_city_04a", 0.5)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace the_sean
