/// Solver study (not a test): convergence basin, final error, iterations and time of the
/// tracking solvers on synthetic negative time surfaces with exact 3D points and known pose
/// offsets. The offset is a multiple s of one 10 ms step at 1 m/s and 90 deg/s (10 mm, 0.9 deg,
/// random axis and direction), applied after the camera already moved 3 such steps away from the
/// reference view (the reference map is older than the last tracked pose, as in ESVO).
///
/// Usage: study_tracking_solvers [trials=20] [scene=clean|clutter] [s ...]
///   clean:   the rendered TS shows exactly the map points;
///   clutter: 30 % of the map points have no edge in the TS, 40 % extra edges are not in the map,
///            and the map depths carry 1 % noise.
/// Prints one markdown table row per (rig, solver, s).

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "synthetic_scene.hpp"
#include "the_sean/tracking/tracker.hpp"
#include "the_sean/util/rng.hpp"

using namespace the_sean;
using namespace the_sean::testing;

namespace {

Vec3 RandomUnit(Rng& rng) {
  Vec3 v(rng.Normal(), rng.Normal(), rng.Normal());
  return v.normalized();
}

// Thread CPU time: the machine is shared, wall time would measure the neighbours.
double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// RMS image distance [px] of the map points between two poses of the camera.
double ReprojectionRmsPx(const StereoRig& rig, const std::vector<Vec3>& pts, const SE3& T_world_a,
                         const SE3& T_world_b) {
  double sum = 0;
  for (const Vec3& p : pts) {
    const Vec3 a = T_world_a.inverse() * p, b = T_world_b.inverse() * p;
    sum += (rig.fx() * (a.head<2>() / a.z() - b.head<2>() / b.z())).squaredNorm();
  }
  return std::sqrt(sum / pts.size());
}

struct Variant {
  const char* name;
  TrackingSolver solver;
  bool second_order;
  int max_iterations;
};

}  // namespace

int main(int argc, char** argv) {
  const int trials = argc > 1 ? std::atoi(argv[1]) : 20;
  const std::string scene = argc > 2 ? argv[2] : "clean";
  const bool clutter = scene == "clutter";
  const std::vector<Variant> variants = {
      {"esvo_minibatch", TrackingSolver::kEsvoMiniBatch, false, 10},
      {"esvo_minibatch, 20 it", TrackingSolver::kEsvoMiniBatch, false, 20},
      {"full_lm, Gauss-Newton H", TrackingSolver::kFullLm, false, 10},
      {"full_lm", TrackingSolver::kFullLm, true, 10},
  };
  std::vector<double> scales = {0.5, 1.0, 2.0, 3.0, 4.0};
  if (argc > 3) {
    scales.clear();
    for (int i = 3; i < argc; ++i) scales.push_back(std::atof(argv[i]));
  }
  struct RigCase {
    const char* name;
    StereoRig rig;
    double sigma;
  };
  // Edge width of the negative TS in proportion to the focal length (the TS trail length
  // v * tau grows with the image velocity): 2.5 px at f = 200.
  const std::vector<RigCase> rigs = {{"mvsec 346x260", MvsecLikeRig(), 2.5}, {"dsec 640x480", DsecLikeRig(), 2.5 * 534.094 / 199.653}};
  std::printf("scene %s, %d trials per cell; success = rotation error < 0.09 deg and translation error < 1 mm\n\n",
              scene.c_str(), trials);
  std::printf("| rig | solver | s | success %% | median rot err [deg] | median trans err [mm] | median reproj RMS [px] | mean iterations | mean evals | mean CPU time [ms] |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const RigCase& rc : rigs) {
    // Pre-build the trials (scene, truth, maps) once per rig and scale; every solver sees the same.
    for (double s : scales) {
      struct Trial {
        ReferenceMap map;
        TrackingMaps maps;
        SE3 T_world_last, T_world_true;
      };
      std::vector<Trial> cases(trials);
      for (int k = 0; k < trials; ++k) {
        Rng rng(HashKeys(7, static_cast<uint64_t>(k), static_cast<uint64_t>(s * 1000)));
        std::vector<Vec3> pts = MakeEdgeScene(rc.rig, 1000 + k);
        std::vector<Vec3> rendered = pts;
        if (clutter) {
          EdgeSceneOptions extra;
          extra.num_segments = 24;
          extra.num_circles = 5;
          const std::vector<Vec3> other = MakeEdgeScene(rc.rig, 5000 + k, extra);
          rendered.clear();
          std::vector<Vec3> mapped;
          for (std::size_t i = 0; i < pts.size(); ++i) {
            // Whole edges drop out (blocks of 200 consecutive points), not single points.
            const bool seen = HashKeys(11, k, i / 200) % 10 >= 3;
            if (seen) rendered.push_back(pts[i]);
            const double z_noise = 1.0 + 0.01 * rng.Normal();
            mapped.push_back(pts[i] * z_noise);
          }
          rendered.insert(rendered.end(), other.begin(), other.end());
          pts = mapped;
        }
        Trial& t = cases[k];
        t.map.t_ns = 0;
        t.map.T_world_ref = SE3::Identity();
        t.map.points_ref = pts;
        t.T_world_last = MotionOffset(RandomUnit(rng), 3 * 0.9 * M_PI / 180.0, 0.030 * RandomUnit(rng));
        t.T_world_true =
            t.T_world_last * MotionOffset(RandomUnit(rng), s * 0.9 * M_PI / 180.0, s * 0.010 * RandomUnit(rng));
        RenderOptions ro;
        ro.sigma_px = rc.sigma;
        t.maps = RenderNegativeTs(rc.rig, rendered, t.T_world_true.inverse() * t.map.T_world_ref, ro);
      }
      {
        std::vector<double> r0;
        for (const auto& c : cases) r0.push_back(ReprojectionRmsPx(rc.rig, c.map.points_ref, c.T_world_last, c.T_world_true));
        std::sort(r0.begin(), r0.end());
        std::printf("| %s | (initial guess) | %.1f | | %.4f | %.3f | %.3f | | | |\n", rc.name, s, s * 0.9, s * 10.0,
                    r0[trials / 2]);
      }
      for (const Variant& v : variants) {
        TrackingOptions opt;
        opt.solver = v.solver;
        opt.second_order = v.second_order;
        opt.max_iterations = v.max_iterations;
        std::vector<double> rot, trans, reproj;
        int success = 0;
        double iters = 0, evals = 0, ms = 0;
        for (int k = 0; k < trials; ++k) {
          Tracker tracker(opt, rc.rig, cv::Mat(), 42);
          tracker.SetReference(cases[k].map);
          const double t0 = ThreadCpuMs();
          const TrackingResult r = tracker.Track(cases[k].maps, 10'000'000, cases[k].T_world_last);
          ms += ThreadCpuMs() - t0;
          const double er = RotationErrorDeg(r.T_world_cur, cases[k].T_world_true);
          const double et = TranslationErrorM(r.T_world_cur, cases[k].T_world_true);
          rot.push_back(er);
          reproj.push_back(ReprojectionRmsPx(rc.rig, cases[k].map.points_ref, r.T_world_cur, cases[k].T_world_true));
          trans.push_back(et * 1000);
          if (r.ok && er < 0.09 && et < 0.001) ++success;
          iters += r.iterations;
          evals += r.evaluations;
        }
        std::sort(rot.begin(), rot.end());
        std::sort(trans.begin(), trans.end());
        std::sort(reproj.begin(), reproj.end());
        std::printf("| %s | %s | %.1f | %.0f | %.4f | %.3f | %.3f | %.1f | %.1f | %.3f |\n", rc.name, v.name, s,
                    100.0 * success / trials, rot[trials / 2], trans[trials / 2], reproj[trials / 2], iters / trials,
                    evals / trials, ms / trials);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
