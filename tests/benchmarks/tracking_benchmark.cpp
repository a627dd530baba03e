/// One Tracker::Track() call: 2000 points sampled from a synthetic edge map, max_iterations 10,
/// the initial guess one 10 ms step at 1 m/s and 90 deg/s away from the truth (zero-motion
/// prior), at 346x260 (MVSEC) and 640x480 (DSEC), for both solvers. Counters: iterations,
/// evaluations and final rotation / translation error of the call.
///
///   build/tests/benchmarks/bench_tracking --benchmark_min_time=2

#include <benchmark/benchmark.h>

#include <cmath>

#include "synthetic_scene.hpp"
#include "the_sean/tracking/tracker.hpp"

namespace the_sean {
namespace {

struct Problem {
  StereoRig rig;
  ReferenceMap map;
  TrackingMaps maps;
  SE3 T_world_init, T_world_true;
};

Problem MakeProblem(bool dsec) {
  Problem p;
  p.rig = dsec ? testing::DsecLikeRig() : testing::MvsecLikeRig();
  p.map.points_ref = testing::MakeEdgeScene(p.rig, 77);
  p.T_world_init = testing::MotionOffset(Vec3(0.2, 1.0, -0.3), 2.7 * M_PI / 180.0, Vec3(0.02, -0.01, 0.02));
  p.T_world_true = p.T_world_init * testing::MotionOffset(Vec3(-0.5, 0.8, 0.4), 0.9 * M_PI / 180.0,
                                                          Vec3(0.006, 0.005, -0.006).normalized() * 0.010);
  testing::RenderOptions ro;
  ro.sigma_px = 2.5 * p.rig.fx() / 199.653;  // edge width in proportion to the focal length
  p.maps = testing::RenderNegativeTs(p.rig, p.map.points_ref, p.T_world_true.inverse(), ro);
  return p;
}

void BM_Track(benchmark::State& state) {
  const bool dsec = state.range(0) != 0;
  const Problem p = MakeProblem(dsec);
  TrackingOptions opt;
  opt.solver = state.range(1) != 0 ? TrackingSolver::kFullLm : TrackingSolver::kEsvoMiniBatch;
  opt.max_registration_points = 2000;
  opt.max_iterations = 10;
  Tracker tracker(opt, p.rig, cv::Mat(), 1);
  tracker.SetReference(p.map);
  TrackingResult r;
  double iterations = 0, evaluations = 0;
  for (auto _ : state) {
    r = tracker.Track(p.maps, 10'000'000, p.T_world_init);
    benchmark::DoNotOptimize(r.i_track);
    iterations += r.iterations;
    evaluations += r.evaluations;
  }
  state.SetLabel(std::string(dsec ? "640x480 " : "346x260 ") + (opt.solver == TrackingSolver::kFullLm ? "full_lm" : "esvo_minibatch"));
  state.counters["points"] = r.num_points;
  state.counters["iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
  state.counters["evaluations"] = benchmark::Counter(evaluations, benchmark::Counter::kAvgIterations);
  state.counters["rot_err_deg"] = testing::RotationErrorDeg(r.T_world_cur, p.T_world_true);
  state.counters["trans_err_mm"] = 1000.0 * testing::TranslationErrorM(r.T_world_cur, p.T_world_true);
}
BENCHMARK(BM_Track)->ArgNames({"dsec", "full_lm"})->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace the_sean
