#include "the_sean/tracking/tracking_options.hpp"

namespace the_sean {

const EnumNames<TrackingSolver>& TrackingSolverNames() {
  static const EnumNames<TrackingSolver> names = {{TrackingSolver::kEsvoMiniBatch, "esvo_minibatch"},
                                                  {TrackingSolver::kFullLm, "full_lm"}};
  return names;
}

const EnumNames<MotionPrior>& MotionPriorNames() {
  static const EnumNames<MotionPrior> names = {{MotionPrior::kZero, "zero"},
                                               {MotionPrior::kConstantVelocity, "constant_velocity"}};
  return names;
}

void TrackingOptions::Check(const std::string& path) const {
  TSB_CHECK_GT(path, max_registration_points, 0);
  TSB_CHECK_GE(path, batch_size, 6);  // Eigen LM needs at least as many residuals as unknowns
  TSB_CHECK_RANGE(path, max_iterations, 1, 1000);  // Eigen LM's maxfev = 8 x this must stay an int
  TSB_CHECK_GT(path, huber_threshold, 0.0);
  TSB_CHECK_GE(path, prior_max_extrapolation_ms, 0.0);
  TSB_CHECK_RANGE(path, min_valid_fraction, 0.0, 1.0);
  TSB_CHECK_GE(path, min_points, 6);  // a 6-DoF solve needs at least 6 residuals
  TSB_CHECK_GE(path, border_px, 0);
  TSB_CHECK_GE(path, lm_ftol, 0.0);
  TSB_CHECK_GE(path, lm_xtol, 0.0);
  TSB_CHECK_GE(path, min_step_px, 0.0);
}

}  // namespace the_sean
