#include "the_sean/mapping/depth_problem.hpp"

#include <immintrin.h>  // SSE2 (x86-64 baseline); AVX only behind a CPU check

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "the_sean/util/cpu_features.hpp"
#include "the_sean/util/error.hpp"

namespace the_sean {

double DepthProblemParams::StdVar() const { return std::sqrt(nu / (nu - 2.0)) * scale; }

DepthProblem::DepthProblem(const DepthProblemParams& params, const RectifiedCamera& cam, const cv::Mat& ts_left,
                           const cv::Mat& ts_right)
    : params_(params), cam_(cam), ts_left_(ts_left), ts_right_(ts_right), P2_(cam.P_right) {
  TSB_ASSERT(params_.patch_width % 2 == 1 && params_.patch_height % 2 == 1 && params_.nu > 2.0);
  TSB_ASSERT(ts_left_.type() == CV_8U && ts_right_.type() == CV_8U);
  r_.resize(num_residuals());
  r2_.resize(num_residuals());
  hrow_.resize(static_cast<std::size_t>(params_.patch_width) * (params_.patch_height + 1));
  src_.resize(std::max<std::size_t>(16, static_cast<std::size_t>(params_.patch_width) + 1));
}

void DepthProblem::Set(const Vec2& x_left, const SE3& T_obs_virtual) {
  x_ = x_left;
  R_ = T_obs_virtual.linear();
  t_ = T_obs_virtual.translation();
}

namespace {

/// DepthProblem::Patch for w + 1 <= 16 with AVX: the same horizontal-then-vertical blend, four
/// doubles per operation (each operation is the correctly rounded IEEE one, so the patch is
/// bit-identical to the SSE2 / scalar path). Rows whose 16-byte load would pass the image's right
/// edge are widened byte by byte.
__attribute__((target("avx"))) void PatchAvx(const cv::Mat& img, int r0, int c0, int w, int h, double q1, double q2,
                                            double q3, double q4, double* hrow, double* src, double* out) {
  const __m256d q1v = _mm256_set1_pd(q1), q2v = _mm256_set1_pd(q2), q3v = _mm256_set1_pd(q3),
                q4v = _mm256_set1_pd(q4);
  const bool wide = c0 + 16 <= img.cols;
  for (int y = 0; y <= h; ++y) {
    const uint8_t* a = img.ptr<uint8_t>(r0 + y) + c0;
    if (wide) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a));
      _mm256_storeu_pd(src, _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(v)));
      _mm256_storeu_pd(src + 4, _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(v, 4))));
      _mm256_storeu_pd(src + 8, _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(v, 8))));
      _mm256_storeu_pd(src + 12, _mm256_cvtepi32_pd(_mm_cvtepu8_epi32(_mm_srli_si128(v, 12))));
    } else {
      for (int k = 0; k <= w; ++k) src[k] = a[k];
    }
    double* o = hrow + y * w;
    int k = 0;
    for (; k + 3 < w; k += 4) {
      _mm256_storeu_pd(o + k, _mm256_add_pd(_mm256_mul_pd(q1v, _mm256_loadu_pd(src + k)),
                                            _mm256_mul_pd(q2v, _mm256_loadu_pd(src + k + 1))));
    }
    for (; k < w; ++k) o[k] = q1 * src[k] + q2 * src[k + 1];
  }
  const int n = w * h;
  int k = 0;
  for (; k + 3 < n; k += 4) {
    _mm256_storeu_pd(out + k, _mm256_add_pd(_mm256_mul_pd(q3v, _mm256_loadu_pd(hrow + k)),
                                            _mm256_mul_pd(q4v, _mm256_loadu_pd(hrow + k + w))));
  }
  for (; k < n; ++k) out[k] = q3 * hrow[k] + q4 * hrow[k + w];
}

}  // namespace

bool DepthProblem::Warp(double rho, Vec2* x1, Vec2* x2) const {
  if (!(rho > 0.0)) return false;
  const Vec3 p = R_ * cam_.Backproject(x_, rho) + t_;
  const Vec3 h1 = cam_.P_left.leftCols<3>() * p + cam_.P_left.col(3);
  const Vec3 h2 = P2_.leftCols<3>() * p + P2_.col(3);
  if (h1.z() <= 0.0 || h2.z() <= 0.0) return false;
  *x1 = h1.head<2>() / h1.z();
  *x2 = h2.head<2>() / h2.z();
  const int hx = (params_.patch_width - 1) / 2, hy = (params_.patch_height - 1) / 2;
  const int W = cam_.width, H = cam_.height;
  for (const Vec2* x : {x1, x2}) {
    if (x->x() < hx || x->x() > W - hx || x->y() < hy || x->y() > H - hy) return false;
  }
  return true;
}

bool DepthProblem::Patch(const cv::Mat& img, const Vec2& x, double* out) const {
  const int w = params_.patch_width, h = params_.patch_height;
  const int hx = (w - 1) / 2, hy = (h - 1) / 2;
  const double fxl = std::floor(x.x()), fyl = std::floor(x.y());
  const int c0 = static_cast<int>(fxl) - hx, r0 = static_cast<int>(fyl) - hy;
  // The (w+1) x (h+1) source block must lie inside the image (ESVO patchInterpolation).
  if (c0 < 0 || r0 < 0 || c0 + w >= img.cols || r0 + h >= img.rows) return false;
  const double q2 = x.x() - fxl, q1 = 1.0 - q2;  // x weights
  const double q4 = x.y() - fyl, q3 = 1.0 - q4;  // y weights
  // Horizontal interpolation of each of the h + 1 source rows once, then the vertical blend:
  // out = q3 (q1 a_k + q2 a_k+1) + q4 (q1 b_k + q2 b_k+1) with exactly the same operations (and
  // so the same rounding) as blending the four corners per output pixel.
  double* hrow = hrow_.data();
  double* src = src_.data();
  if (w + 1 <= 16 && CpuHasAvx()) {
    PatchAvx(img, r0, c0, w, h, q1, q2, q3, q4, hrow, src, out);
    return true;
  }
  const __m128d q1v = _mm_set1_pd(q1), q2v = _mm_set1_pd(q2), q3v = _mm_set1_pd(q3), q4v = _mm_set1_pd(q4);
  for (int y = 0; y <= h; ++y) {
    const uint8_t* a = img.ptr<uint8_t>(r0 + y) + c0;
    if (w + 1 <= 16 && c0 + 16 <= img.cols) {
      // 16 source bytes (the row lies inside the image) widened to doubles with SSE2.
      const __m128i z = _mm_setzero_si128();
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a));
      const __m128i lo = _mm_unpacklo_epi8(v, z), hi = _mm_unpackhi_epi8(v, z);
      const __m128i q[4] = {_mm_unpacklo_epi16(lo, z), _mm_unpackhi_epi16(lo, z), _mm_unpacklo_epi16(hi, z),
                            _mm_unpackhi_epi16(hi, z)};
      for (int j = 0; j < 4; ++j) {
        _mm_storeu_pd(src + 4 * j, _mm_cvtepi32_pd(q[j]));
        _mm_storeu_pd(src + 4 * j + 2, _mm_cvtepi32_pd(_mm_srli_si128(q[j], 8)));
      }
    } else {
      for (int k = 0; k <= w; ++k) src[k] = a[k];
    }
    double* o = hrow + y * w;
    int k = 0;
    for (; k + 1 < w; k += 2) {
      _mm_storeu_pd(o + k, _mm_add_pd(_mm_mul_pd(q1v, _mm_loadu_pd(src + k)), _mm_mul_pd(q2v, _mm_loadu_pd(src + k + 1))));
    }
    for (; k < w; ++k) o[k] = q1 * src[k] + q2 * src[k + 1];
  }
  for (int y = 0; y < h; ++y) {
    const double* a = hrow + y * w;
    const double* b = a + w;
    double* o = out + y * w;
    int k = 0;
    for (; k + 1 < w; k += 2) {
      _mm_storeu_pd(o + k, _mm_add_pd(_mm_mul_pd(q3v, _mm_loadu_pd(a + k)), _mm_mul_pd(q4v, _mm_loadu_pd(b + k))));
    }
    for (; k < w; ++k) o[k] = q3 * a[k] + q4 * b[k];
  }
  return true;
}

bool DepthProblem::RawResiduals(double rho, double* r) const {
  Vec2 x1, x2;
  if (!Warp(rho, &x1, &x2)) return false;
  if (!Patch(ts_left_, x1, r)) return false;
  double* tau2 = r2_.data();
  if (!Patch(ts_right_, x2, tau2)) return false;
  const int n = num_residuals();
  for (int k = 0; k < n; ++k) r[k] -= tau2[k];
  return true;
}

namespace {

// IRLS estimate of the Student-t scale (ESVO DepthProblem::operator(), Tdist branch):
// s^2 <- mean_k r_k^2 (nu + 1) / (nu + r_k^2 / s^2), written as (nu + 1) r^2 s^2 / (nu s^2 + r^2)
// (r = 0 terms vanish, as ESVO skips them), from s^2 = Tdist_scale^2 until it changes by < 5%;
// then f_k = sqrt(w_k) r_k, w_k = (nu + 1) / (nu + r_k^2 / s^2) = (nu + 1) s^2 / (nu s^2 + r_k^2).
// The sum runs in two lanes (even / odd k, each in increasing k) added at the end, then the odd
// last term: a fixed order, so the SSE2 and the AVX version (four quotients per division, the
// same two lane sums) give bit-identical results; the divisions dominate the cost.
//
// IRLS_SCALE(lane_sum) runs the fixed point with `lane_sum(a)` = sum_k rr_k / (a + rr_k) in that
// order and leaves the scale in `s2` (a macro so that the AVX copy is compiled for AVX).
#define TSB_IRLS_SCALE(lane_sum)                                     \
  double s2_prev = s2_prior, s2 = -1.0;                              \
  for (int it = 0; it < 100; ++it) {                                 \
    if (it > 0) s2_prev = s2;                                        \
    double sum = lane_sum(nu * s2_prev);                             \
    sum *= (nu + 1.0) * s2_prev;                                     \
    if (sum == 0.0) {                                                \
      s2 = s2_prior;                                                 \
      break;                                                         \
    }                                                                \
    s2 = sum / n;                                                    \
    if (!(std::abs(s2 - s2_prev) / s2_prev > 0.05)) break;           \
  }

double StudentTWeightsSse2(const double* rr, const double* r, int n, double nu, double s2_prior, double* f) {
  auto lane_sum = [rr, n](double a) {
    const __m128d av = _mm_set1_pd(a);
    __m128d acc = _mm_setzero_pd();
    int k = 0;
    for (; k + 1 < n; k += 2) {
      const __m128d x = _mm_loadu_pd(rr + k);
      acc = _mm_add_pd(acc, _mm_div_pd(x, _mm_add_pd(av, x)));
    }
    double lanes[2];
    _mm_storeu_pd(lanes, acc);
    double sum = lanes[0] + lanes[1];
    if (k < n) sum += rr[k] / (a + rr[k]);
    return sum;
  };
  TSB_IRLS_SCALE(lane_sum)
  const double a = nu * s2, b = (nu + 1.0) * s2;
  const __m128d av = _mm_set1_pd(a), bv = _mm_set1_pd(b);
  int k = 0;
  double ss = 0.0;
  for (; k + 1 < n; k += 2) {
    const __m128d w = _mm_sqrt_pd(_mm_div_pd(bv, _mm_add_pd(av, _mm_loadu_pd(rr + k))));
    _mm_storeu_pd(f + k, _mm_mul_pd(w, _mm_loadu_pd(r + k)));
    ss += f[k] * f[k];
    ss += f[k + 1] * f[k + 1];
  }
  if (k < n) {
    f[k] = std::sqrt(b / (a + rr[k])) * r[k];
    ss += f[k] * f[k];
  }
  return ss;
}

// AVX (no FMA: every operation is the correctly rounded IEEE one of the SSE2 version).
__attribute__((target("avx"))) double StudentTWeightsAvx(const double* rr, const double* r, int n, double nu,
                                                         double s2_prior, double* f) {
  auto lane_sum = [rr, n](double a) __attribute__((target("avx"))) {
    const __m256d av4 = _mm256_set1_pd(a);
    __m128d acc = _mm_setzero_pd();
    int k = 0;
    for (; k + 3 < n; k += 4) {
      const __m256d x = _mm256_loadu_pd(rr + k);
      const __m256d q = _mm256_div_pd(x, _mm256_add_pd(av4, x));
      acc = _mm_add_pd(acc, _mm256_castpd256_pd128(q));
      acc = _mm_add_pd(acc, _mm256_extractf128_pd(q, 1));
    }
    if (k + 1 < n) {
      const __m128d x = _mm_loadu_pd(rr + k);
      acc = _mm_add_pd(acc, _mm_div_pd(x, _mm_add_pd(_mm_set1_pd(a), x)));
      k += 2;
    }
    double lanes[2];
    _mm_storeu_pd(lanes, acc);
    double sum = lanes[0] + lanes[1];
    if (k < n) sum += rr[k] / (a + rr[k]);
    return sum;
  };
  TSB_IRLS_SCALE(lane_sum)
  const double a = nu * s2, b = (nu + 1.0) * s2;
  const __m256d av = _mm256_set1_pd(a), bv = _mm256_set1_pd(b);
  int k = 0;
  double ss = 0.0;
  for (; k + 3 < n; k += 4) {
    const __m256d w = _mm256_sqrt_pd(_mm256_div_pd(bv, _mm256_add_pd(av, _mm256_loadu_pd(rr + k))));
    _mm256_storeu_pd(f + k, _mm256_mul_pd(w, _mm256_loadu_pd(r + k)));
    ss += f[k] * f[k];
    ss += f[k + 1] * f[k + 1];
    ss += f[k + 2] * f[k + 2];
    ss += f[k + 3] * f[k + 3];
  }
  for (; k < n; ++k) {
    f[k] = std::sqrt(b / (a + rr[k])) * r[k];
    ss += f[k] * f[k];
  }
  return ss;
}

#undef TSB_IRLS_SCALE

}  // namespace

bool DepthProblem::Evaluate(double rho, double* f, double* sum_sq) const {
  const int n = num_residuals();
  const double nu = params_.nu;
  const double s2_prior = params_.scale * params_.scale;
  double* r = r_.data();
  if (!RawResiduals(rho, r)) {
    const double w = (nu + 1.0) / (nu + 255.0 * 255.0 / s2_prior);
    const double v = std::sqrt(w) * 255.0;
    std::fill(f, f + n, v);
    if (sum_sq != nullptr) {
      double ss = 0.0;
      for (int k = 0; k < n; ++k) ss += f[k] * f[k];
      *sum_sq = ss;
    }
    return false;
  }
  double* rr = r2_.data();
  for (int k = 0; k < n; ++k) rr[k] = r[k] * r[k];
  // The sum of squares rides along the weighting loop (the same sequential order as a plain
  // loop over f), where it overlaps the divisions and square roots instead of following them.
  const double ss = CpuHasAvx() ? StudentTWeightsAvx(rr, r, n, nu, s2_prior, f)
                                : StudentTWeightsSse2(rr, r, n, nu, s2_prior, f);
  if (sum_sq != nullptr) *sum_sq = ss;
  return true;
}

namespace {

/// J.J and J.f, each summed in increasing k (as two plain dot-product loops), in one pass: the two
/// dependent add chains run side by side.
void Dots(const std::vector<double>& J, const std::vector<double>& f, double* jtj, double* jtf) {
  double a = 0.0, b = 0.0;
  for (std::size_t i = 0; i < J.size(); ++i) {
    a += J[i] * J[i];
    b += J[i] * f[i];
  }
  *jtj = a;
  *jtf = b;
}

/// Statuses of Eigen's (unsupported, NonLinearOptimization) LevenbergMarquardtSpace.
enum LmStatus {
  kRunning = -1,
  kRelativeReductionTooSmall = 1,
  kRelativeErrorTooSmall = 2,
  kRelativeErrorAndReductionTooSmall = 3,
  kCosinusTooSmall = 4,
  kTooManyFunctionEvaluation = 5,
  kFtolTooSmall = 6,
  kXtolTooSmall = 7,
  kGtolTooSmall = 8,
};

/// MINPACK lmder (as Eigen's LevenbergMarquardt::minimizeOneStep) for one parameter: the QR of
/// the m x 1 Jacobian is its norm, and lmpar's secular equation |D p(par)| = delta has the
/// closed form par = (D |J.f| / delta - J.J) / D^2.
class Lm1d {
 public:
  Lm1d(const DepthProblem& problem, int maxfev) : problem_(problem), maxfev_(maxfev) {
    const std::size_t m = problem.num_residuals();
    f_.resize(m);
    fh_.resize(m);
    fnew_.resize(m);
    J_.resize(m);
  }

  void Init(double x) {
    x_ = x;
    double ss = 0.0;
    problem_.Evaluate(x_, f_.data(), &ss);
    nfev_ = 1;
    fnorm_ = std::sqrt(ss);
    iter_ = 1;
    par_ = 0.0;
    delta_ = 0.0;
    diag_ = 0.0;
  }

  LmStatus Step() {
    const double eps = DBL_EPSILON;
    double xnorm = 0.0;
    // Forward-difference Jacobian (Eigen NumericalDiff: h = sqrt(eps) |x|; it re-evaluates f(x),
    // which is deterministic, so f_ is reused but the evaluation is still counted).
    double h = std::sqrt(eps) * std::abs(x_);
    if (h == 0.0) h = std::sqrt(eps);
    problem_.Evaluate(x_ + h, fh_.data());
    nfev_ += 2;
    for (std::size_t k = 0; k < J_.size(); ++k) J_[k] = (fh_[k] - f_[k]) / h;
    double jtf = 0.0;
    Dots(J_, f_, &jtj_, &jtf);
    const double jnorm = std::sqrt(jtj_);
    if (iter_ == 1) {
      diag_ = jnorm == 0.0 ? 1.0 : jnorm;
      xnorm = diag_ * std::abs(x_);
      delta_ = kFactor * xnorm;
      if (delta_ == 0.0) delta_ = kFactor;
    }
    double gnorm = 0.0;
    if (fnorm_ != 0.0 && jnorm != 0.0) gnorm = std::abs(jtf / fnorm_) / jnorm;
    if (gnorm <= 0.0) return kCosinusTooSmall;  // gtol = 0
    diag_ = std::max(diag_, jnorm);

    double ratio = 0.0;
    do {
      // Levenberg-Marquardt parameter for the trust region delta.
      double p = -jtf / jtj_;
      if (diag_ * std::abs(p) - delta_ <= 0.1 * delta_) {
        par_ = 0.0;
      } else {
        par_ = std::max(0.0, (diag_ * std::abs(jtf) / delta_ - jtj_) / (diag_ * diag_));
        p = -jtf / (jtj_ + par_ * diag_ * diag_);
      }
      const double pnorm = diag_ * std::abs(p);
      if (iter_ == 1) delta_ = std::min(delta_, pnorm);
      const double x_new = x_ + p;
      double ss1 = 0.0;
      problem_.Evaluate(x_new, fnew_.data(), &ss1);
      ++nfev_;
      const double fnorm1 = std::sqrt(ss1);
      double actred = -1.0;
      if (0.1 * fnorm1 < fnorm_) actred = 1.0 - (fnorm1 / fnorm_) * (fnorm1 / fnorm_);
      const double temp1 = (jnorm * std::abs(p) / fnorm_) * (jnorm * std::abs(p) / fnorm_);
      const double temp2 = (std::sqrt(par_) * pnorm / fnorm_) * (std::sqrt(par_) * pnorm / fnorm_);
      const double prered = temp1 + temp2 / 0.5;
      const double dirder = -(temp1 + temp2);
      ratio = prered != 0.0 ? actred / prered : 0.0;
      if (ratio <= 0.25) {
        double temp = actred >= 0.0 ? 0.5 : 0.5 * dirder / (dirder + 0.5 * actred);
        if (0.1 * fnorm1 >= fnorm_ || temp < 0.1) temp = 0.1;
        delta_ = temp * std::min(delta_, pnorm / 0.1);
        par_ /= temp;
      } else if (!(par_ != 0.0 && ratio < 0.75)) {
        delta_ = pnorm / 0.5;
        par_ = 0.5 * par_;
      }
      if (ratio >= 1e-4) {
        x_ = x_new;
        f_.swap(fnew_);
        xnorm = diag_ * std::abs(x_);
        fnorm_ = fnorm1;
        ++iter_;
      }
      const bool small_red = std::abs(actred) <= kTol && prered <= kTol && 0.5 * ratio <= 1.0;
      if (small_red && delta_ <= kTol * xnorm) return kRelativeErrorAndReductionTooSmall;
      if (small_red) return kRelativeReductionTooSmall;
      if (delta_ <= kTol * xnorm) return kRelativeErrorTooSmall;
      if (nfev_ >= maxfev_) return kTooManyFunctionEvaluation;
      if (std::abs(actred) <= eps && prered <= eps && 0.5 * ratio <= 1.0) return kFtolTooSmall;
      if (delta_ <= eps * xnorm) return kXtolTooSmall;
      if (gnorm <= eps) return kGtolTooSmall;
    } while (ratio < 1e-4);
    return kRunning;
  }

  double x() const { return x_; }
  double fnorm() const { return fnorm_; }
  double jtj() const { return jtj_; }
  int nfev() const { return nfev_; }

 private:
  static constexpr double kFactor = 100.0;
  static constexpr double kTol = 1e-6;  // ftol = xtol (ESVO)
  const DepthProblem& problem_;
  int maxfev_;
  std::vector<double> f_, fh_, fnew_, J_;
  double x_ = 0, fnorm_ = 0, par_ = 0, delta_ = 0, diag_ = 0, jtj_ = 0;
  int iter_ = 1, nfev_ = 0;
};

}  // namespace

bool RefineInverseDepth(const DepthProblem& problem, double rho0, int max_iterations, DepthEstimate* out) {
  Lm1d lm(problem, 3 * std::max(1, max_iterations));
  lm.Init(rho0);
  int iterations = 0;
  int small_steps = 0;
  bool has_jacobian = false;
  // ESVO DepthProblemSolver::solve_single_problem_numerical: stop at the iteration cap or at the
  // second "relative error too small" status (2 or 3).
  while (true) {
    const LmStatus status = lm.Step();
    has_jacobian = true;
    ++iterations;
    if (iterations >= max_iterations) break;
    if (status == kCosinusTooSmall) break;  // zero gradient: further steps repeat this one exactly
    if (status == kRelativeErrorTooSmall || status == kRelativeErrorAndReductionTooSmall) {
      if (++small_steps == 2) break;
    }
  }
  if (!has_jacobian || !(lm.x() > 0.001) || !(lm.jtj() > 0.0)) return false;
  const double sd = problem.params().StdVar();
  out->inv_depth = lm.x();
  out->variance = sd * sd / lm.jtj();
  out->residual = lm.fnorm() * lm.fnorm();
  out->iterations = iterations;
  out->evaluations = lm.nfev();
  return true;
}

void EvaluateInverseDepthVariance(const DepthProblem& problem, double rho, DepthEstimate* out) {
  const int n = problem.num_residuals();
  std::vector<double> f1(n), f2(n);
  problem.Evaluate(rho, f1.data());
  const double h = 0.05 * rho;
  problem.Evaluate(rho + h, f2.data());
  double jj = 0.0, ff = 0.0;
  for (int k = 0; k < n; ++k) {
    const double j = (f2[k] - f1[k]) / h;
    jj += j * j;
    ff += f1[k] * f1[k];
  }
  double R = std::sqrt(jj);
  if (R < 0.1) R = 0.1;
  const double sd = problem.params().StdVar();
  out->inv_depth = rho;
  out->variance = sd * sd / (R * R);
  out->residual = ff;
  out->iterations = 0;
  out->evaluations = 2;
}

}  // namespace the_sean
