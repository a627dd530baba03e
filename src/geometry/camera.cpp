#include "the_sean/geometry/camera.hpp"

#include <cmath>
#include <limits>

namespace the_sean {

const EnumNames<DistortionModel>& DistortionModelNames() {
  static const EnumNames<DistortionModel> names = {
      {DistortionModel::kNone, "none"},
      {DistortionModel::kRadTan, "radtan"},
      {DistortionModel::kEquidistant, "equidistant"},
  };
  return names;
}

cv::Matx33d CameraIntrinsics::K() const { return cv::Matx33d(fx, 0, cx, 0, fy, cy, 0, 0, 1); }

cv::Mat CameraIntrinsics::D() const {
  switch (model) {
    case DistortionModel::kRadTan:
      return (cv::Mat_<double>(1, 5) << dist[0], dist[1], dist[2], dist[3], dist[4]);
    case DistortionModel::kEquidistant:
      return (cv::Mat_<double>(1, 4) << dist[0], dist[1], dist[2], dist[3]);
    case DistortionModel::kNone:
      break;
  }
  return cv::Mat();
}

namespace {

// Equidistant (Kannala-Brandt as in OpenCV fisheye / Kalibr): theta_d = theta (1 + k1 theta^2 +
// k2 theta^4 + k3 theta^6 + k4 theta^8), theta = atan(r), x_d = x_n * theta_d / r.
double EquidistantThetaD(const std::array<double, 5>& k, double theta) {
  const double t2 = theta * theta;
  return theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}
double EquidistantThetaDDerivative(const std::array<double, 5>& k, double theta) {
  const double t2 = theta * theta;
  return 1.0 + t2 * (3.0 * k[0] + t2 * (5.0 * k[1] + t2 * (7.0 * k[2] + t2 * 9.0 * k[3])));
}

// Radtan (OpenCV / ROS plumb_bob, k1 k2 p1 p2 k3): with r^2 = x^2 + y^2,
//   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y.
// Returns x_d and the 2x2 Jacobian d x_d / d x (row-major j[0..3]).
Vec2 RadTanDistort(const std::array<double, 5>& d, const Vec2& xn, double* j) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const Vec2 xd(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (j != nullptr) {
    const double dradial = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);  // d radial / d r^2
    const double off = 2.0 * x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    j[0] = radial + 2.0 * x * x * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    j[1] = off;
    j[2] = off;
    j[3] = radial + 2.0 * y * y * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return xd;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

Vec2 CameraIntrinsics::DistortNormalized(const Vec2& xn) const {
  switch (model) {
    case DistortionModel::kNone:
      return xn;
    case DistortionModel::kRadTan:
      return RadTanDistort(dist, xn, nullptr);
    case DistortionModel::kEquidistant: {
      const double r = xn.norm();
      // lim_{r->0} theta_d / r = 1 (OpenCV fisheye uses the same 1e-8 cut).
      if (r < 1e-8) return xn;
      return xn * (EquidistantThetaD(dist, std::atan(r)) / r);
    }
  }
  return xn;
}

bool CameraIntrinsics::Project(const Vec3& p_cam, Vec2* px) const {
  if (!(p_cam.z() > 0.0)) return false;
  const Vec2 xd = DistortNormalized(Vec2(p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z()));
  *px = Vec2(fx * xd.x() + cx, fy * xd.y() + cy);
  return true;
}

Vec2 CameraIntrinsics::UndistortToNormalized(const Vec2& px) const {
  const Vec2 xd((px.x() - cx) / fx, (px.y() - cy) / fy);
  switch (model) {
    case DistortionModel::kNone:
      return xd;
    case DistortionModel::kRadTan: {
      // Newton on F(x) = distort(x) - x_d from x = x_d, with step halving when |F| does not
      // decrease (the radtan polynomial is only locally invertible). Stops at machine precision.
      Vec2 x = xd;
      double jac[4];
      Vec2 f = RadTanDistort(dist, x, jac) - xd;
      double fn = f.norm();
      for (int it = 0; it < 100 && fn > 0.0; ++it) {
        const double det = jac[0] * jac[3] - jac[1] * jac[2];
        if (!(std::abs(det) > 1e-300)) break;
        const Vec2 step((jac[3] * f.x() - jac[1] * f.y()) / det, (-jac[2] * f.x() + jac[0] * f.y()) / det);
        double s = 1.0;
        bool improved = false;
        Vec2 x_new;
        Vec2 f_new;
        double jac_new[4];
        for (int h = 0; h < 30; ++h, s *= 0.5) {
          x_new = x - s * step;
          f_new = RadTanDistort(dist, x_new, jac_new) - xd;
          if (f_new.norm() < fn) {
            improved = true;
            break;
          }
        }
        if (!improved) break;  // at the rounding floor
        x = x_new;
        f = f_new;
        fn = f.norm();
        std::copy(jac_new, jac_new + 4, jac);
      }
      // Converged means |F| at the rounding level of x_d (~1e-16 relative); anything clearly
      // above it is a pixel outside the invertible range of the polynomial. A root is physical
      // only on the orientation-preserving branch before the fold: positive radial factor
      // (otherwise the ray points to the opposite side) and det J > 0.
      const double r2 = x.squaredNorm();
      const double radial = 1.0 + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
      if (!(fn <= 1e-12 * std::max(1.0, xd.norm())) || !(radial > 0.0) ||
          !(jac[0] * jac[3] - jac[1] * jac[2] > 0.0)) {
        return Vec2(kNaN, kNaN);
      }
      return x;
    }
    case DistortionModel::kEquidistant: {
      // theta_d = |x_d|; solve theta_d(theta) = theta_d by Newton (monotonic for the real
      // calibrations inside the sensor), then x_n = x_d tan(theta) / theta_d.
      const double theta_d = xd.norm();
      if (theta_d < 1e-8) return xd;  // inverse of the r < 1e-8 branch of DistortNormalized
      double theta = theta_d;
      for (int it = 0; it < 100; ++it) {
        const double fprime = EquidistantThetaDDerivative(dist, theta);
        if (!(fprime > 0.0)) return Vec2(kNaN, kNaN);
        const double fix = (EquidistantThetaD(dist, theta) - theta_d) / fprime;
        theta -= fix;
        if (std::abs(fix) < 1e-14) break;  // quadratic convergence: the next step is < 1e-20
      }
      if (!(theta > 0.0 && theta < M_PI / 2) || !(EquidistantThetaDDerivative(dist, theta) > 0.0) ||
          !(std::abs(EquidistantThetaD(dist, theta) - theta_d) <= 1e-12 * std::max(1.0, theta_d))) {
        return Vec2(kNaN, kNaN);
      }
      const Vec2 xn = xd * (std::tan(theta) / theta_d);
      // Keep the r < 1e-8 branch of DistortNormalized consistent: there distortion is identity.
      return xn.norm() < 1e-8 ? xd : xn;
    }
  }
  return xd;
}

}  // namespace the_sean
