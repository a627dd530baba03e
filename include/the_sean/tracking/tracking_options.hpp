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
  TrackingSolver solver = TrackingSolver::kEsvoMiniBatch;  ///< esvo_minibatch|full_lm
  MotionPrior motion_prior = MotionPrior::kZero;          ///< initial guess (zero = ESVO)
  double min_valid_fraction = 0.1;     ///< fewer valid projections than this fraction = lost
  int min_points = 300;                ///< fewer reference points than this = lost (ESVO: BATCH_SIZE)
  int border_px = 1;                   ///< projections closer to the border than this are invalid

  template <class V>
  void Visit(V& v) {
    v("max_registration_points", max_registration_points);
    v("batch_size", batch_size);
    v("max_iterations", max_iterations);
    v("huber_threshold", huber_threshold);
    v.Enum("solver", solver, TrackingSolverNames());
    v.Enum("motion_prior", motion_prior, MotionPriorNames());
    v("min_valid_fraction", min_valid_fraction);
    v("min_points", min_points);
    v("border_px", border_px);
  }
  void Check(const std::string& path) const;
};

}  // namespace the_sean
