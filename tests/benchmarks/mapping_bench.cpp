// Mapping and representation kernels (issue 5): a time-surface render and one mapping step at
// DAVIS346 (MVSEC calibration, 1000 events) and VGA (DSEC calibration, 5000 events), plus the
// per-event inverse-depth refinement with the hand-written LM against Ceres.
//
// The scene is a fronto-parallel plane carrying an edge-like time surface (thin bright ridges
// decaying to 0, as a TS of moving edges looks), events on its ridge pixels within the last
// 10 ms, and the real calibrations' rectified cameras and masks. Run single-threaded
// (ThreadPool(1), cv::setNumThreads(0)) unless the benchmark name says otherwise; mapping steps
// report process CPU time (all threads: with threads:1 the one worker core):
//   build-map/tests/benchmarks/bench_mapping --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>
#include <ceres/ceres.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "the_sean/geometry/calibration_io.hpp"
#include "the_sean/mapping/depth_fusion.hpp"
#include "the_sean/mapping/depth_problem.hpp"
#include "the_sean/mapping/mapper.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {
namespace {

double Texture(double x, double y) {
  double v = 0.0;
  for (int i = 0; i < 24; ++i) {
    const double a = 2.399963 * i;
    const double k = 0.05 + 0.15 * std::fmod(0.618034 * (i + 1), 1.0);
    const double ph = 6.283185 * std::fmod(0.754877 * (i + 3), 1.0);
    v += std::sin(k * (std::cos(a) * x + std::sin(a) * y) + ph);
  }
  return v;
}

/// Edge-like TS value: bright ridges where the texture crosses its level lines.
double TsValue(double x, double y) { return 255.0 * std::exp(-4.0 * std::abs(std::sin(1.3 * Texture(x, y)))); }

struct Scene {
  StereoRig rig;
  RectificationMaps left, right;
  TimeSurfaceFrame ts;
  AdaptiveAccumulationFrame aa;
  EventArray events;
  int64_t t_ns = 2'000'000'000;

  Scene(const std::string& calib, double disparity, int n_events) {
    if (calib == "mvsec") {
      rig = LoadEsvoCalibration(std::string(TSB_SHARED_DATA_DIR) + "/calib/mvsec/left.yaml",
                                std::string(TSB_SHARED_DATA_DIR) + "/calib/mvsec/right.yaml");
    } else {
      rig = LoadDsecCamToCam(std::string(TSB_SHARED_DATA_DIR) + "/calib/dsec/zurich_city_04_a/cam_to_cam.yaml");
    }
    left = BuildLeftMaps(rig);
    right = BuildRightMaps(rig);
    const int W = rig.rect_width, H = rig.rect_height;
    ts.t_ns = t_ns;
    ts.ts_left.create(H, W, CV_8U);
    ts.ts_right.create(H, W, CV_8U);
    std::vector<std::pair<int, int>> ridge;
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        const double l = TsValue(x, y);
        ts.ts_left.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(l));
        ts.ts_right.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(TsValue(x + disparity, y)));
        if (l > 200.0) ridge.push_back({x, y});
      }
    }
    ts.ts_left.convertTo(ts.tracking.neg_ts, CV_32F, -1.0, 255.0);
    cv::Sobel(ts.tracking.neg_ts, ts.tracking.grad_x, CV_32F, 1, 0, 3, 1.0 / 8.0);
    cv::Sobel(ts.tracking.neg_ts, ts.tracking.grad_y, CV_32F, 0, 1, 3, 1.0 / 8.0);
    // Events of the last 10 ms on ridge pixels, at raw pixels whose rectification is (close to)
    // the ridge pixel: rectified coordinates are given directly.
    aa.count_raw = cv::Mat::zeros(rig.left.height, rig.left.width, CV_8U);
    Rng rng(5);
    const int n = 4 * n_events;  // more than a step takes, as in a real buffer
    for (int i = 0; i < n; ++i) {
      const auto& p = ridge[rng.UniformInt(ridge.size())];
      const int64_t t = t_ns - 10'000'000 + static_cast<int64_t>(i) * 10'000'000 / n;
      const uint16_t rx = static_cast<uint16_t>(std::min(p.first, rig.left.width - 1));
      const uint16_t ry = static_cast<uint16_t>(std::min(p.second, rig.left.height - 1));
      events.push_back(rx, ry, t, 1);
      events.xr.push_back(static_cast<float>(p.first));
      events.yr.push_back(static_cast<float>(p.second));
      uint8_t& c = aa.count_raw.at<uint8_t>(ry, rx);
      c = static_cast<uint8_t>(std::min(255, c + 1));
    }
  }

  MappingInput Input() const {
    MappingInput in;
    in.t_ns = t_ns;
    in.ts = &ts;
    in.aa = &aa;
    in.left_events = &events;
    in.pose_at = [](int64_t, SE3* T) {
      *T = SE3::Identity();
      return true;
    };
    return in;
  }
};

MappingOptions Options(MappingMethod method, bool vga, int n_events) {
  MappingOptions o;
  o.method = method;
  o.process_event_num = n_events;
  o.aa_process_event_num = n_events;
  o.denoising = false;
  if (!vga) {  // ESVO / ESVO2 MVSEC presets
    o.inv_depth_min = 0.16;
    o.inv_depth_max = 1.0;
    o.stdvar_vis_threshold = 0.15;
    o.max_fusion_points = method == MappingMethod::kEsvo ? 3000 : 8000;
    o.regularization = method == MappingMethod::kEsvo2;
    o.tdist_nu = 2.182;
    o.tdist_scale = 17.277;
    o.aa_cells_x = 8;
    o.aa_cells_y = 6;
  } else {  // DSEC presets
    o.inv_depth_min = 0.001;
    o.inv_depth_max = 0.25;
    o.residual_vis_threshold = 30;
    o.stdvar_vis_threshold = 1.0;
    o.fusion_radius = 1;
    o.fusion_strategy = FusionStrategy::kConstFrames;
    o.max_fusion_frames = 5;
    o.max_fusion_points = 20000;
    o.smooth_time_surface = true;
    o.bm_min_disparity = 0;
    o.bm_max_disparity = 150;
    o.tdist_nu = 2.182;
    o.tdist_scale = 17.277;
    o.aa_cells_x = 8;
    o.aa_cells_y = 6;
    if (method == MappingMethod::kEsvo) {
      o.regularization = true;
      o.regularization_radius = 20;
      o.regularization_min_neighbours = 32;
      o.regularization_min_close = 32;
    } else {
      o.regularization = false;
      o.bm_step = 3;
      o.bm_zncc_threshold = 0.2;
      o.eta_select_points = 0.2;
      o.large_scale = true;
      o.sgm.num_disparities = 160;
    }
  }
  return o;
}

/// variant (esvo2): 0 = ESVO2, 1 = + aa_sort_recency, 2 = + aa_sort_recency and bm_lr_tolerance 1.
void MappingStep(benchmark::State& state, MappingMethod method, bool vga, int variant = 0) {
  cv::setNumThreads(0);
  const int n_events = vga ? 5000 : 1000;
  const Scene scene(vga ? "dsec" : "mvsec", vga ? 30.0 : 10.0, n_events);
  ThreadPool pool(static_cast<int>(state.range(0)));
  StageTimer timer;
  MappingOptions o = Options(method, vga, n_events);
  o.aa_sort_recency = variant >= 1;
  o.bm_lr_tolerance = variant >= 2 ? 1 : -1;
  std::unique_ptr<Mapper> mapper = Mapper::Create(o, scene.rig, scene.left, scene.right, &pool, &timer);
  const MappingInput in = scene.Input();
  if (!mapper->Initialize(in).success) {
    state.SkipWithError("initialisation failed");
    return;
  }
  for (int i = 0; i < 10; ++i) mapper->Step(in);  // steady fusion window
  const char* stages[] = {"event_selection", "block_matching", "depth_refinement", "fusion", "regularization"};
  std::vector<double> before;
  for (const char* st : stages) before.push_back(timer.TotalMs(st));
  MappingResult r;
  for (auto _ : state) {
    r = mapper->Step(in);
    benchmark::DoNotOptimize(r);
  }
  for (std::size_t k = 0; k < before.size(); ++k) {
    state.counters[std::string(stages[k]) + "_ms"] = (timer.TotalMs(stages[k]) - before[k]) / state.iterations();
  }
  state.counters["events"] = r.n_events;
  state.counters["bm_matches"] = r.n_bm_matches;
  state.counters["bm_valid"] = r.n_bm_valid;
  state.counters["map_size"] = r.map_size;
  state.SetItemsProcessed(state.iterations() * r.n_events);
}

void BM_MappingStepEsvo346(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo, false); }
void BM_MappingStepEsvo2_346(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo2, false); }
void BM_MappingStepEsvo2Recency_346(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo2, false, 1); }
void BM_MappingStepEsvo2RecencyLr_346(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo2, false, 2); }
void BM_MappingStepEsvo640(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo, true); }
void BM_MappingStepEsvo2_640(benchmark::State& s) { MappingStep(s, MappingMethod::kEsvo2, true); }
BENCHMARK(BM_MappingStepEsvo346)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingStepEsvo2_346)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingStepEsvo2Recency_346)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingStepEsvo2RecencyLr_346)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingStepEsvo640)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MappingStepEsvo2_640)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void TsRender(benchmark::State& state, const std::string& calib, TimeSurfaceMode mode) {
  cv::setNumThreads(0);
  const Scene scene(calib, 10.0, 1000);
  ActiveEventSurface sl(scene.rig.left.width, scene.rig.left.height),
      sr(scene.rig.right.width, scene.rig.right.height);
  // 30 ms of events at ~1 Mev/s per camera, random pixels.
  Rng rng(9);
  EventArray ev;
  const int n = 30000;
  for (int i = 0; i < n; ++i) {
    ev.push_back(static_cast<uint16_t>(rng.UniformInt(scene.rig.left.width)),
                 static_cast<uint16_t>(rng.UniformInt(scene.rig.left.height)),
                 scene.t_ns - 30'000'000 + static_cast<int64_t>(i) * 1000, 1);
  }
  sl.Update(ev);
  sr.Update(ev);
  TimeSurfaceOptions o;
  o.mode = mode;
  o.decay_ms = mode == TimeSurfaceMode::kEsvo ? 30.0 : 20.0;
  TimeSurfaceBuilder b(o, scene.left, scene.right);
  TimeSurfaceFrame f;
  for (auto _ : state) {
    b.Build(sl, sr, scene.t_ns, &f);
    benchmark::DoNotOptimize(f.ts_left.data);
  }
}
void BM_TsRenderEsvo346(benchmark::State& s) { TsRender(s, "mvsec", TimeSurfaceMode::kEsvo); }
void BM_TsRenderEsvo2_346(benchmark::State& s) { TsRender(s, "mvsec", TimeSurfaceMode::kEsvo2); }
void BM_TsRenderEsvo640(benchmark::State& s) { TsRender(s, "dsec", TimeSurfaceMode::kEsvo); }
void BM_TsRenderEsvo2_640(benchmark::State& s) { TsRender(s, "dsec", TimeSurfaceMode::kEsvo2); }
BENCHMARK(BM_TsRenderEsvo346)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsRenderEsvo2_346)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsRenderEsvo640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TsRenderEsvo2_640)->Unit(benchmark::kMillisecond);

// --- Refinement: hand-written 1-D LM (ESVO's MINPACK logic) vs Ceres on the same residual. ----

struct RefineSetup {
  Scene scene{"mvsec", 10.0, 1000};
  RectifiedCamera cam = RectifiedCamera::FromRig(scene.rig);
  DepthProblem problem{DepthProblemParams{}, cam, scene.ts.ts_left, scene.ts.ts_right};
  std::vector<Vec2> pixels;
  RefineSetup() {
    for (std::size_t i = 0; i < scene.events.size() && pixels.size() < 500; i += 3) {
      const Vec2 x(scene.events.xr[i], scene.events.yr[i]);
      if (x.x() > 30 && x.x() < cam.width - 10 && x.y() > 6 && x.y() < cam.height - 6) pixels.push_back(x);
    }
  }
};

void BM_RefineLm(benchmark::State& state) {
  RefineSetup s;
  const double rho0 = 10.0 / (s.cam.fx * s.cam.baseline);
  int ok = 0;
  double iters = 0, evals = 0;
  for (auto _ : state) {
    ok = 0;
    iters = evals = 0;
    for (const Vec2& x : s.pixels) {
      s.problem.Set(x, SE3::Identity());
      DepthEstimate e;
      ok += RefineInverseDepth(s.problem, rho0 * 1.03, 10, &e);
      iters += e.iterations;
      evals += e.evaluations;
      benchmark::DoNotOptimize(e);
    }
  }
  state.counters["solved"] = ok;
  state.counters["iterations"] = iters / s.pixels.size();
  state.counters["evaluations"] = evals / s.pixels.size();
  state.SetItemsProcessed(state.iterations() * s.pixels.size());
}
BENCHMARK(BM_RefineLm)->Unit(benchmark::kMillisecond);

struct DepthCost {
  const DepthProblem* problem;
  bool operator()(const double* rho, double* residuals) const {
    problem->Evaluate(rho[0], residuals);
    return true;
  }
};

void BM_RefineCeres(benchmark::State& state) {
  RefineSetup s;
  const double rho0 = 10.0 / (s.cam.fx * s.cam.baseline);
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.max_num_iterations = 10;
  opt.function_tolerance = 1e-6;
  opt.parameter_tolerance = 1e-6;
  opt.logging_type = ceres::SILENT;
  opt.num_threads = 1;
  for (auto _ : state) {
    for (const Vec2& x : s.pixels) {
      s.problem.Set(x, SE3::Identity());
      double rho = rho0 * 1.03;
      ceres::Problem::Options po;
      ceres::Problem problem(po);
      auto* cost = new ceres::NumericDiffCostFunction<DepthCost, ceres::FORWARD, ceres::DYNAMIC, 1>(
          new DepthCost{&s.problem}, ceres::TAKE_OWNERSHIP, s.problem.num_residuals());
      problem.AddResidualBlock(cost, nullptr, &rho);
      ceres::Solver::Summary summary;
      ceres::Solve(opt, &problem, &summary);
      benchmark::DoNotOptimize(rho);
    }
  }
  state.SetItemsProcessed(state.iterations() * s.pixels.size());
}
BENCHMARK(BM_RefineCeres)->Unit(benchmark::kMillisecond);

// --- Regularisation of a DSEC-sized depth frame (ESVO DSEC preset: radius 20, 32 / 32). -------
// A 640 x 480 frame with 25 % of the pixels holding two noisy depth layers, inserted in a
// scrambled order (as fusion produces them). Single-threaded unless `threads` says otherwise.
void BM_RegularizeDsec(benchmark::State& state) {
  const StereoRig rig =
      LoadDsecCamToCam(std::string(TSB_SHARED_DATA_DIR) + "/calib/dsec/zurich_city_04_a/cam_to_cam.yaml");
  const RectifiedCamera cam = RectifiedCamera::FromRig(rig);
  std::vector<DepthPoint> pts;
  Rng rng(3);
  for (int r = 0; r < cam.height; ++r) {
    for (int c = 0; c < cam.width; ++c) {
      if (rng.Uniform() > 0.25) continue;
      DepthPoint p;
      p.x = Vec2(c, r);
      p.inv_depth = (c < cam.width / 2 ? 0.1 : 0.05) + 0.003 * rng.Normal();
      p.nu = rng.Uniform(2.2, 6.0);
      p.scale2 = std::pow(10.0, rng.Uniform(-6.0, -5.0));
      p.variance = p.nu / (p.nu - 2.0) * p.scale2;
      p.p_cam = cam.Backproject(p.x, p.inv_depth);
      pts.push_back(p);
    }
  }
  DepthMap map(cam.width, cam.height);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const DepthPoint& p = pts[(k * 7919) % pts.size()];
    map.Insert(static_cast<int>(p.x.y()), static_cast<int>(p.x.x()), p);
  }
  ThreadPool pool(static_cast<int>(state.range(0)));
  RegularizationParams rp;
  rp.radius = 20;
  rp.min_neighbours = 32;
  rp.min_close = 32;
  for (auto _ : state) {
    state.PauseTiming();
    DepthMap m = map;
    state.ResumeTiming();
    RegularizeMap(rp, cam, &pool, &m);
    benchmark::DoNotOptimize(m.size());
  }
  state.counters["points"] = static_cast<double>(map.size());
  state.SetItemsProcessed(state.iterations() * map.size());
}
BENCHMARK(BM_RegularizeDsec)->MeasureProcessCPUTime()->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace the_sean
