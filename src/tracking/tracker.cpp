#include "the_sean/tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/NonLinearOptimization>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {

namespace {

/// Eigen MINPACK functor over one mini-batch, as ESVO's RegProblemLM: x = theta (c, t) relative
/// to T_ref_cur, fvec_i = sqrt(w_i) r_i (so ||fvec||^2 = sum_i min(r_i^2, k r_i)), fjac_i = J_i
/// (ESVO applies the Huber weight to the residual only). Invalid points: fvec = sqrt(255 k), J = 0.
struct BatchFunctor {
  using Scalar = double;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;

  const RegistrationModel* model = nullptr;
  const Vec3* points = nullptr;
  int n = 0;
  SE3 T_ref_cur = SE3::Identity();
  double k = 50.0;

  int inputs() const { return 6; }
  int values() const { return n; }

  int operator()(const Eigen::VectorXd& x, Eigen::VectorXd& fvec) const {
    const SE3 T_cur_ref = ApplyCayleyIncrement(T_ref_cur, Vec6(x)).inverse();
    const Mat3 R = T_cur_ref.linear();
    const Vec3 t = T_cur_ref.translation();
    for (int i = 0; i < n; ++i) {
      const double r = model->Evaluate(points[i], R, t, Derivatives::kNone).r;
      fvec[i] = std::sqrt(HuberWeight(r, k)) * r;
    }
    return 0;
  }

  int df(const Eigen::VectorXd& x, Eigen::MatrixXd& fjac) const {
    TSB_ASSERT(x.isZero(0.0));  // the analytic Jacobian is the derivative at theta = 0
    const SE3 T_cur_ref = T_ref_cur.inverse();
    const Mat3 R = T_cur_ref.linear();
    const Vec3 t = T_cur_ref.translation();
    for (int i = 0; i < n; ++i) fjac.row(i) = model->Evaluate(points[i], R, t, Derivatives::kJacobian).J;
    return 0;
  }
};

/// Normal equations of the Huber cost over the whole sample at one pose (full_lm):
/// H = sum w J^T J (+ second-order term), g = sum w J^T r, cost = sum rho(r).
struct Linearisation {
  Mat6 H = Mat6::Zero();
  Vec6 g = Vec6::Zero();
  double cost = 0.0;
  int num_valid = 0;
  std::vector<Vec2> uv;     // projections of the valid points
  std::vector<char> valid;
};

/// H += w a^T a.
inline void AddOuter(double w, const Row6& a, Mat6* H) { H->noalias() += (w * a.transpose()) * a; }

/// Adds s * sum_k max(lambda_k, 0) (Ju^T e_k)(Ju^T e_k)^T, the positive part of Ju^T Hi Ju, to H;
/// (lambda_k, e_k) = eigenpairs of the symmetric 2x2 Hi in closed form.
void AddPositiveCurvature(const Eigen::Matrix2d& Hi, const Eigen::Matrix<double, 2, 6>& Ju, double s, Mat6* H) {
  const double a = Hi(0, 0), b = Hi(0, 1), c = Hi(1, 1);
  const double m = 0.5 * (a + c), q = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  const double l1 = m + q, l2 = m - q;  // l1 >= l2
  if (l1 <= 0.0) return;
  Vec2 e1;
  if (q == 0.0) {
    e1 = Vec2(1.0, 0.0);
  } else if (a >= c) {
    e1 = Vec2(l1 - c, b).normalized();
  } else {
    e1 = Vec2(b, l1 - a).normalized();
  }
  const Vec2 e2(-e1.y(), e1.x());
  AddOuter(s * l1, e1.transpose() * Ju, H);
  if (l2 > 0.0) AddOuter(s * l2, e2.transpose() * Ju, H);
}

void Linearise(const RegistrationModel& model, const std::vector<Vec3>& points, const SE3& T_ref_cur, double k,
               bool second_order, Linearisation* L) {
  const SE3 T_cur_ref = T_ref_cur.inverse();
  const Mat3 R = T_cur_ref.linear();
  const Vec3 t = T_cur_ref.translation();
  const double invalid_cost = HuberLoss(kInvalidResidual, k);
  const Derivatives what = second_order ? Derivatives::kSecondOrder : Derivatives::kJacobian;
  L->H.setZero();
  L->g.setZero();
  L->cost = 0.0;
  L->num_valid = 0;
  L->uv.resize(points.size());
  L->valid.assign(points.size(), 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const PointEvaluation e = model.Evaluate(points[i], R, t, what);
    if (!e.valid) {
      L->cost += invalid_cost;
      continue;
    }
    const double w = HuberWeight(e.r, k);
    AddOuter(w, e.J, &L->H);
    // Curvature term for the Huber inliers only (w = 1): near a valley bottom the local quadratic
    // model of the TS holds; beyond the threshold the image curvature belongs to other structure
    // (measured: larger basin, tests/tracking/tracking_solver_study.cpp).
    if (second_order && e.r <= k) AddPositiveCurvature(e.Hi, e.Ju, e.r, &L->H);
    L->g += (w * e.r) * e.J.transpose();
    L->cost += HuberLoss(e.r, k);
    L->uv[i] = e.uv;
    L->valid[i] = 1;
    ++L->num_valid;
  }
}

bool AllFinite(const SE3& T) { return T.matrix().allFinite(); }

}  // namespace

SE3 PredictInitialPose(MotionPrior prior, const SE3& T_world_prev, int64_t t_prev_ns, const SE3& T_world_last,
                       int64_t t_last_ns, int64_t t_ns, int64_t max_extrapolation_ns) {
  if (prior == MotionPrior::kZero || t_prev_ns >= t_last_ns) return T_world_last;
  int64_t dt = t_ns - t_last_ns;
  if (max_extrapolation_ns > 0) dt = std::min(dt, max_extrapolation_ns);
  const double s = static_cast<double>(dt) / static_cast<double>(t_last_ns - t_prev_ns);
  const Vec6 xi = LogSE3(T_world_prev.inverse() * T_world_last);
  return T_world_last * ExpSE3(s * xi);
}

Tracker::Tracker(const TrackingOptions& options, const StereoRig& rig, const cv::Mat& valid_mask, uint64_t seed)
    : options_(options),
      rig_(rig),
      valid_mask_(valid_mask),
      seed_(seed),
      model_(rig.P_left, rig.rect_width, rig.rect_height, valid_mask, options.border_px) {
  options_.Check("tracking");
}

void Tracker::SetReference(const ReferenceMap& map) {
  ++reference_count_;
  has_reference_ = true;
  ref_t_ns_ = map.t_ns;
  T_world_ref_ = map.T_world_ref;
  points_ref_.clear();
  points_ref_.reserve(map.points_ref.size());
  for (const Vec3& p : map.points_ref) {
    if (p.allFinite()) points_ref_.push_back(p);
  }
  permutation_.resize(points_ref_.size());
  std::iota(permutation_.begin(), permutation_.end(), 0);
  calls_since_reference_ = 0;
  if (!options_.resample_each_call) DrawSample(0);
}

void Tracker::DrawSample(uint64_t stream) {
  // Partial Fisher-Yates on the persistent permutation (ESVO RegProblemLM::setProblem, with a
  // seeded counter-based stream instead of rand()).
  Rng rng(HashKeys(seed_, reference_count_, stream));
  const std::size_t size = permutation_.size();
  const std::size_t n = std::min<std::size_t>(size, static_cast<std::size_t>(options_.max_registration_points));
  sample_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = i + static_cast<std::size_t>(rng.UniformInt(size - i));
    std::swap(permutation_[i], permutation_[j]);
    sample_[i] = points_ref_[permutation_[i]];
  }
}

int Tracker::SolveMiniBatch(SE3* T_ref_cur, int* evaluations) const {
  const int N = static_cast<int>(sample_.size());
  const int batch = options_.batch_size;
  const int num_batches = std::max(N / batch, 1);
  BatchFunctor f;
  f.model = &model_;
  f.k = options_.huber_threshold;
  f.T_ref_cur = *T_ref_cur;
  Eigen::LevenbergMarquardt<BatchFunctor, double> lm(f);
  lm.resetParameters();  // factor 100: initial trust region ||diag(colnorm(J)) x|| <= 100
  lm.parameters.ftol = options_.lm_ftol;
  lm.parameters.xtol = options_.lm_xtol;
  lm.parameters.maxfev = 8 * options_.max_iterations;  // ESVO: MAX_ITERATION * 8
  int it = 0;
  while (it < options_.max_iterations) {
    const int offset = (it % num_batches) * batch;
    f.points = sample_.data() + offset;
    f.n = std::min(batch, N - offset);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    const auto init = lm.minimizeInit(x);
    TSB_ASSERT(init != Eigen::LevenbergMarquardtSpace::ImproperInputParameters);
    const auto status = lm.minimizeOneStep(x);
    *evaluations += static_cast<int>(lm.nfev);
    f.T_ref_cur = ApplyCayleyIncrement(f.T_ref_cur, Vec6(x));
    ++it;
    if (status == Eigen::LevenbergMarquardtSpace::RelativeErrorTooSmall ||
        status == Eigen::LevenbergMarquardtSpace::RelativeErrorAndReductionTooSmall)
      break;
  }
  *T_ref_cur = f.T_ref_cur;
  return it;
}

int Tracker::SolveFullLm(SE3* T_ref_cur, int* evaluations) const {
  // Marquardt damping (H + lambda diag(H)) with Nielsen's update of lambda (Madsen, Nielsen,
  // Tingleff, "Methods for non-linear least squares problems", 2004, sec. 3.2).
  constexpr double kInitialLambda = 1e-3;
  constexpr int kMaxRejections = 10;
  const double k = options_.huber_threshold;
  SE3 T = *T_ref_cur;
  Linearisation cur, trial;
  Linearise(model_, sample_, T, k, options_.second_order, &cur);
  ++*evaluations;
  double lambda = kInitialLambda, nu = 2.0;
  int it = 0;
  while (it < options_.max_iterations) {
    ++it;
    const double max_diag = cur.H.diagonal().maxCoeff();
    if (cur.num_valid < 6 || !(max_diag > 0.0)) break;
    const Vec6 damping = cur.H.diagonal().cwiseMax(1e-12 * max_diag);
    bool accepted = false;
    double max_move = 0.0;
    for (int rej = 0; rej <= kMaxRejections; ++rej) {
      Mat6 A = cur.H;
      A.diagonal() += lambda * damping;
      const Vec6 dx = A.ldlt().solve(-cur.g);
      if (!dx.allFinite()) break;
      // Predicted decrease of the quadratic model C + 2 g.dx + dx^T H dx.
      const double predicted = -(2.0 * cur.g.dot(dx) + dx.dot(cur.H * dx));
      const SE3 Tn = ApplyCayleyIncrement(T, dx);
      Linearise(model_, sample_, Tn, k, options_.second_order, &trial);
      ++*evaluations;
      if (trial.cost < cur.cost) {
        const double rho = predicted > 0.0 ? (cur.cost - trial.cost) / predicted : 0.0;
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
        nu = 2.0;
        max_move = 0.0;
        for (std::size_t i = 0; i < sample_.size(); ++i) {
          if (cur.valid[i] && trial.valid[i]) max_move = std::max(max_move, (trial.uv[i] - cur.uv[i]).norm());
        }
        T = Tn;
        std::swap(cur, trial);
        accepted = true;
        break;
      }
      lambda *= nu;
      nu *= 2.0;
    }
    if (!accepted || max_move < options_.min_step_px) break;
  }
  *T_ref_cur = T;
  return it;
}

void Tracker::EvaluateInformation(const SE3& T_ref_cur, TrackingResult* res) const {
  const SE3 T_cur_ref = T_ref_cur.inverse();
  const Mat3 R = T_cur_ref.linear();
  const Vec3 t = T_cur_ref.translation();
  const double k = options_.huber_threshold;
  Mat6 H = Mat6::Zero();
  double ssr = 0.0, ssr_valid = 0.0, cost = 0.0, sum_abs = 0.0;
  int num_valid = 0;
  for (const Vec3& p : sample_) {
    const PointEvaluation e = model_.Evaluate(p, R, t, Derivatives::kJacobian);
    ssr += e.r * e.r;
    cost += HuberLoss(e.r, k);
    if (!e.valid) continue;
    AddOuter(1.0, e.J, &H);
    ssr_valid += e.r * e.r;
    sum_abs += std::abs(e.r);
    ++num_valid;
  }
  res->JtJ = H;
  res->num_valid = num_valid;
  res->trace_JtJ = H.trace();
  res->trace_rot = H.topLeftCorner<3, 3>().trace();
  res->trace_trans = H.bottomRightCorner<3, 3>().trace();
  res->min_eigenvalue = H.allFinite() ? Eigen::SelfAdjointEigenSolver<Mat6>(H, Eigen::EigenvaluesOnly).eigenvalues()(0)
                                      : std::numeric_limits<double>::quiet_NaN();
  res->ssr = ssr;
  res->ssr_valid = ssr_valid;
  res->huber_cost = cost;
  res->i_track = ssr > 0.0 ? res->trace_JtJ / ssr : std::numeric_limits<double>::infinity();
  res->mean_residual = num_valid > 0 ? sum_abs / num_valid : 0.0;
}

TrackingResult Tracker::Track(const TrackingMaps& maps, int64_t t_ns, const SE3& T_world_init) {
  TSB_ENSURE(has_reference_, InternalError, "Tracker::Track at t = {} ns called without a reference map", t_ns);
  model_.SetMaps(maps);
  ++calls_since_reference_;
  if (options_.resample_each_call) DrawSample(calls_since_reference_);

  TrackingResult res;
  res.T_world_cur = T_world_init;
  res.num_points = static_cast<int>(sample_.size());
  SE3 T_ref_cur = T_world_ref_.inverse() * T_world_init;
  if (res.num_points < options_.min_points || !AllFinite(T_ref_cur)) {
    if (AllFinite(T_ref_cur)) EvaluateInformation(T_ref_cur, &res);
    res.ok = false;
    return res;
  }

  SE3 T_solved = T_ref_cur;
  res.iterations = options_.solver == TrackingSolver::kFullLm ? SolveFullLm(&T_solved, &res.evaluations)
                                                              : SolveMiniBatch(&T_solved, &res.evaluations);
  const bool pose_finite = AllFinite(T_solved);
  if (pose_finite) T_ref_cur = T_solved;
  EvaluateInformation(T_ref_cur, &res);
  res.T_world_cur = T_world_ref_ * T_ref_cur;

  const bool finite = pose_finite && AllFinite(res.T_world_cur) && res.JtJ.allFinite() && std::isfinite(res.ssr) &&
                      std::isfinite(res.i_track) && std::isfinite(res.min_eigenvalue);
  const bool enough_valid =
      res.num_valid >= 6 && res.num_valid >= options_.min_valid_fraction * static_cast<double>(res.num_points);
  res.ok = finite && enough_valid;
  return res;
}

}  // namespace the_sean
