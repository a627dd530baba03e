#include "the_sean/events/sim/spline.hpp"

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"

namespace the_sean {

Se3Spline::Se3Spline(const Trajectory& knots) : knots_(knots) {
  const std::size_t n = knots.size();
  TSB_ENSURE(n >= 2, DataError, "SE(3) spline needs at least 2 poses, got {}", n);
  y_.resize(n);
  Eigen::Quaterniond q_prev = Eigen::Quaterniond::Identity();
  for (std::size_t i = 0; i < n; ++i) {
    const SE3& T = knots.pose(i);
    Eigen::Quaterniond q(T.linear());
    q.normalize();
    if (i > 0 && q.coeffs().dot(q_prev.coeffs()) < 0.0) q.coeffs() = -q.coeffs();
    q_prev = q;
    y_[i] = {T.translation().x(), T.translation().y(), T.translation().z(), q.x(), q.y(), q.z(), q.w()};
  }
  h_.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) h_[i] = static_cast<double>(knots.stamp_ns(i + 1) - knots.stamp_ns(i)) * 1e-9;

  // Natural cubic spline: h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (s_i - s_{i-1}),
  // s_i = (y_{i+1} - y_i) / h_i, M_0 = M_{n-1} = 0. Thomas algorithm, all 7 components at once.
  m_.assign(n, std::array<double, 7>{});
  if (n == 2) return;
  const std::size_t k = n - 2;  // unknowns M_1 .. M_{n-2}
  std::vector<double> c(k);
  std::vector<std::array<double, 7>> d(k);
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t i = j + 1;
    const double a = h_[i - 1], b = 2.0 * (h_[i - 1] + h_[i]), cc = h_[i];
    std::array<double, 7> rhs;
    for (int comp = 0; comp < 7; ++comp) {
      rhs[comp] = 6.0 * ((y_[i + 1][comp] - y_[i][comp]) / h_[i] - (y_[i][comp] - y_[i - 1][comp]) / h_[i - 1]);
    }
    if (j == 0) {
      c[j] = cc / b;
      for (int comp = 0; comp < 7; ++comp) d[j][comp] = rhs[comp] / b;
    } else {
      const double denom = b - a * c[j - 1];
      c[j] = cc / denom;
      for (int comp = 0; comp < 7; ++comp) d[j][comp] = (rhs[comp] - a * d[j - 1][comp]) / denom;
    }
  }
  for (std::size_t j = k; j-- > 0;) {
    for (int comp = 0; comp < 7; ++comp) {
      m_[j + 1][comp] = d[j][comp] - (j + 1 < k ? c[j] * m_[j + 2][comp] : 0.0);
    }
  }
}

std::size_t Se3Spline::Segment(int64_t t_ns) const {
  TSB_ENSURE(!knots_.empty() && t_ns >= knots_.t_begin_ns() && t_ns <= knots_.t_end_ns(), DataError,
             "spline evaluated at {} outside its knots [{}, {}]", FormatStampSec(t_ns),
             knots_.empty() ? std::string("-") : FormatStampSec(knots_.t_begin_ns()),
             knots_.empty() ? std::string("-") : FormatStampSec(knots_.t_end_ns()));
  const auto& st = knots_.stamps_ns();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(st.begin(), st.end(), t_ns) - st.begin());
  if (i == 0) i = 1;
  if (i >= st.size()) i = st.size() - 1;
  return i - 1;
}

void Se3Spline::Components(int64_t t_ns, std::array<double, 7>* value, std::array<double, 7>* d1,
                           std::array<double, 7>* d2) const {
  const std::size_t i = Segment(t_ns);
  const double h = h_[i];
  // Local coordinates from exact integer offsets (no cancellation of absolute stamps).
  const double b = static_cast<double>(t_ns - knots_.stamp_ns(i)) * 1e-9 / h;
  const double a = 1.0 - b;
  const bool at_knot = t_ns == knots_.stamp_ns(i);
  for (int c = 0; c < 7; ++c) {
    const double y0 = y_[i][c], y1 = y_[i + 1][c], m0 = m_[i][c], m1 = m_[i + 1][c];
    if (value != nullptr) {
      (*value)[c] = at_knot ? y0 : a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
    }
    if (d1 != nullptr) {
      (*d1)[c] = (y1 - y0) / h - (3.0 * a * a - 1.0) / 6.0 * h * m0 + (3.0 * b * b - 1.0) / 6.0 * h * m1;
    }
    if (d2 != nullptr) (*d2)[c] = a * m0 + b * m1;
  }
}

SE3 Se3Spline::Pose(int64_t t_ns) const {
  std::array<double, 7> v;
  Components(t_ns, &v, nullptr, nullptr);
  return MakeSE3(Eigen::Quaterniond(v[6], v[3], v[4], v[5]), Vec3(v[0], v[1], v[2]));
}

SplineState Se3Spline::Evaluate(int64_t t_ns) const {
  std::array<double, 7> v, d1, d2;
  Components(t_ns, &v, &d1, &d2);
  SplineState s;
  const Eigen::Vector4d p(v[3], v[4], v[5], v[6]);  // x y z w
  const Eigen::Vector4d dp(d1[3], d1[4], d1[5], d1[6]);
  const double np = p.norm();
  const Eigen::Vector4d q = p / np;
  // d/dt (p / |p|) = (dp - q (q . dp)) / |p|
  const Eigen::Vector4d dq = (dp - q * q.dot(dp)) / np;
  const Eigen::Quaterniond qq(q[3], q[0], q[1], q[2]);
  const Eigen::Quaterniond dqq(dq[3], dq[0], dq[1], dq[2]);
  // Body angular velocity: [0, w] = 2 q^* (x) dq.
  const Eigen::Quaterniond w = qq.conjugate() * dqq;
  s.T_world_body = MakeSE3(qq, Vec3(v[0], v[1], v[2]));
  s.w_body = 2.0 * Vec3(w.x(), w.y(), w.z());
  s.v_world = Vec3(d1[0], d1[1], d1[2]);
  s.v_body = s.T_world_body.linear().transpose() * s.v_world;
  s.a_world = Vec3(d2[0], d2[1], d2[2]);
  return s;
}

}  // namespace the_sean
