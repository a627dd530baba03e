#pragma once
/// \file
/// Options of time-surface registration (ESVO tracking_*.yaml, esvo.md 6.4 / 6.7).

#include <string>

#include "the_sean/util/config.hpp"

namespace the_sean {

enum class TrackingSolver { kEsvoMiniBatch, kFullLm };
const EnumNames<TrackingSolver>& TrackingSolverNames();  // esvo_minibatch|full_lm
enum class MotionPrior { kZero, kConstantVelocity };
const EnumNames<MotionPrior>& MotionPriorNames();  // zero|constant_velocity

struct TrackingOptions {
  static constexpr bool kIsOptions = true;
  int max_registration_points = 2000;  ///< reference points sampled per map (MAX_REGISTRATION_POINTS)
  int batch_size = 300;                ///< points per mini-batch (BATCH_SIZE)
  int max_iterations = 10;             ///< LM iterations per tracking call (MAX_ITERATION)
  double huber_threshold = 50.0;       ///< Huber threshold on the negative-TS residual [0..255]
  /// esvo_minibatch (ESVO's Eigen-LM step per mini-batch) | full_lm (LM on all sampled points);
  /// see tracker.hpp and the solver study in tests/tracking/tracking_solver_study.cpp.
  TrackingSolver solver = TrackingSolver::kEsvoMiniBatch;
  /// Initial guess the caller passes to Track() (zero = ESVO; PredictInitialPose implements both).
  MotionPrior motion_prior = MotionPrior::kZero;
  /// constant_velocity: extrapolate at most this much motion past the last tracked pose [ms],
  /// 0 = no cap (the whole gap since the last tracking).
  double prior_max_extrapolation_ms = 0.0;
  double min_valid_fraction = 0.1;     ///< fewer valid projections than this fraction = lost
  int min_points = 300;                ///< fewer sampled reference points than this = lost (ESVO: BATCH_SIZE)
  int border_px = 1;                   ///< projections closer to the border than this are invalid
  /// Draw a fresh seeded sample of max_registration_points on every Track() call, as ESVO does
  /// (RegProblemLM::setProblem re-shuffles on each call); false = one sample per reference map.
  bool resample_each_call = true;
  /// full_lm: add the positive part of the second-order term sum_i r_i d^2 r_i / d theta^2 of the
  /// Huber inliers (image Hessian of the negative TS) to the Gauss-Newton matrix; false = plain
  /// Gauss-Newton (J^T W J).
  bool second_order = true;
  double lm_ftol = 1e-3;   ///< esvo_minibatch: Eigen LM ftol (ESVO 1e-3)
  double lm_xtol = 1e-3;   ///< esvo_minibatch: Eigen LM xtol (ESVO 1e-3; status 2/3 ends the solve)
  /// full_lm: an accepted step that moves no valid projection by more than this ends the solve [px].
  double min_step_px = 0.01;

  template <class V>
  void Visit(V& v) {
    v("max_registration_points", max_registration_points);
    v("batch_size", batch_size);
    v("max_iterations", max_iterations);
    v("huber_threshold", huber_threshold);
    v.Enum("solver", solver, TrackingSolverNames());
    v.Enum("motion_prior", motion_prior, MotionPriorNames());
    v("prior_max_extrapolation_ms", prior_max_extrapolation_ms);
    v("min_valid_fraction", min_valid_fraction);
    v("min_points", min_points);
    v("border_px", border_px);
    v("resample_each_call", resample_each_call);
    v("second_order", second_order);
    v("lm_ftol", lm_ftol);
    v("lm_xtol", lm_xtol);
    v("min_step_px", min_step_px);
  }
  void Check(const std::string& path) const;
};

}  // namespace the_sean
