#include "the_sean/events/sim/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "the_sean/util/error.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {

RayTable RayTable::Pinhole(int width, int height, double fx, double fy, double cx, double cy) {
  TSB_ENSURE(width > 0 && height > 0 && fx > 0 && fy > 0, DataError, "invalid pinhole grid {}x{} f=({}, {})", width,
             height, fx, fy);
  return FromFunction(width, height, [&](int x, int y) { return Vec2((x - cx) / fx, (y - cy) / fy); });
}

void RayTable::Finish() {
  const std::size_t n = x.size();
  TSB_ENSURE(n == static_cast<std::size_t>(width) * height && width >= 2 && height >= 2, DataError,
             "ray table of {} rays for a {} x {} grid", n, width, height);
  xf.resize(n);
  yf.resize(n);
  alpha.resize(n);
  mag.resize(n);
  fp.resize(n);
  alpha_min = std::numeric_limits<double>::infinity();
  mag_max = 0.0;
  x_min = y_min = std::numeric_limits<double>::infinity();
  x_max = y_max = -std::numeric_limits<double>::infinity();
  auto ray = [&](int xx, int yy) {
    const std::size_t i = static_cast<std::size_t>(yy) * width + xx;
    return Vec3(x[i], y[i], 1.0);
  };
  auto angle = [](const Vec3& a, const Vec3& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
  for (int yy = 0; yy < height; ++yy) {
    for (int xx = 0; xx < width; ++xx) {
      const std::size_t i = static_cast<std::size_t>(yy) * width + xx;
      TSB_ENSURE(std::isfinite(x[i]) && std::isfinite(y[i]), DataError, "ray of pixel ({}, {}) is not finite", xx, yy);
      xf[i] = static_cast<float>(x[i]);
      yf[i] = static_cast<float>(y[i]);
      const int xa = std::max(0, xx - 1), xb = std::min(width - 1, xx + 1);
      const int ya = std::max(0, yy - 1), yb = std::min(height - 1, yy + 1);
      const Vec3 r = ray(xx, yy);
      const double ax = angle(ray(xa, yy), ray(xb, yy)) / (xb - xa);
      const double ay = angle(ray(xx, ya), ray(xx, yb)) / (yb - ya);
      // Jacobian of the normalised coordinates w.r.t. the pixel; its smallest singular value is
      // the inverse of the largest magnification of the projection.
      Eigen::Matrix2d J;
      J.col(0) = (ray(xb, yy) - ray(xa, yy)).head<2>() / (xb - xa);
      J.col(1) = (ray(xx, yb) - ray(xx, ya)).head<2>() / (yb - ya);
      const double tr = J.squaredNorm(), det = J.determinant();
      const double smin2 = 0.5 * (tr - std::sqrt(std::max(0.0, tr * tr - 4.0 * det * det)));
      TSB_ENSURE(smin2 > 0.0, DataError, "ray table is degenerate at pixel ({}, {})", xx, yy);
      const double a = std::max(ax, ay);
      alpha[i] = static_cast<float>(a);
      mag[i] = static_cast<float>(1.0 / std::sqrt(smin2));
      fp[i] = static_cast<float>(a * r.squaredNorm());
      alpha_min = std::min(alpha_min, a);
      mag_max = std::max(mag_max, static_cast<double>(mag[i]));
      x_min = std::min(x_min, x[i]);
      x_max = std::max(x_max, x[i]);
      y_min = std::min(y_min, y[i]);
      y_max = std::max(y_max, y[i]);
    }
  }
}

TileGrid TileGrid::Build(const RayTable& rays, int tile) {
  TileGrid g;
  g.tile = tile;
  g.width = rays.width;
  g.height = rays.height;
  g.nx = (rays.width + tile - 1) / tile;
  g.ny = (rays.height + tile - 1) / tile;
  const std::size_t n = static_cast<std::size_t>(g.nx) * g.ny;
  g.bx0.assign(n, std::numeric_limits<double>::infinity());
  g.by0 = g.bx0;
  g.bx1.assign(n, -std::numeric_limits<double>::infinity());
  g.by1 = g.bx1;
  for (int y = 0; y < rays.height; ++y) {
    for (int x = 0; x < rays.width; ++x) {
      const std::size_t t = static_cast<std::size_t>(y / tile) * g.nx + x / tile;
      const std::size_t i = static_cast<std::size_t>(y) * rays.width + x;
      g.bx0[t] = std::min(g.bx0[t], rays.x[i]);
      g.bx1[t] = std::max(g.bx1[t], rays.x[i]);
      g.by0[t] = std::min(g.by0[t], rays.y[i]);
      g.by1[t] = std::max(g.by1[t], rays.y[i]);
    }
  }
  return g;
}

void BinGrid::Init(const TileGrid& grid, int tiles_per_bin) {
  TSB_ENSURE(tiles_per_bin >= 1, ConfigError, "bins of {} tiles", tiles_per_bin);
  x_lo_ = y_lo_ = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo_, y_hi = -y_lo_;
  for (std::size_t t = 0; t < grid.size(); ++t) {
    x_lo_ = std::min({x_lo_, grid.bx0[t], grid.bx1[t]});
    x_hi = std::max({x_hi, grid.bx0[t], grid.bx1[t]});
    y_lo_ = std::min({y_lo_, grid.by0[t], grid.by1[t]});
    y_hi = std::max({y_hi, grid.by0[t], grid.by1[t]});
  }
  gx_ = std::max(1, (grid.nx + tiles_per_bin - 1) / tiles_per_bin);
  gy_ = std::max(1, (grid.ny + tiles_per_bin - 1) / tiles_per_bin);
  TSB_ENSURE(grid.size() > 0 && std::isfinite(x_hi - x_lo_) && std::isfinite(y_hi - y_lo_), DataError,
             "bins need finite tile boxes");
  sx_ = x_hi > x_lo_ ? gx_ / (x_hi - x_lo_) : 0.0;
  sy_ = y_hi > y_lo_ ? gy_ / (y_hi - y_lo_) : 0.0;
  tile_range_.resize(4 * grid.size());
  for (std::size_t t = 0; t < grid.size(); ++t) Range(grid.bx0[t], grid.bx1[t], grid.by0[t], grid.by1[t], &tile_range_[4 * t]);
}

namespace {
inline Vec3 SphereCentre(const ScenePlane& sp) { return sp.origin + 0.5 * (sp.size_u * sp.axis_u + sp.size_v * sp.axis_v); }
inline double SphereRadius(const ScenePlane& sp) { return 0.5 * std::hypot(sp.size_u, sp.size_v); }
}  // namespace

std::size_t PlaneSpheresSize(std::size_t planes) { return 4 * (planes + (planes + kSphereGroup - 1) / kSphereGroup); }

std::vector<double> PlaneSpheres(const Scene& scene) {
  const std::size_t n = scene.planes.size();
  std::vector<double> s;
  s.reserve(PlaneSpheresSize(n));
  for (const auto& sp : scene.planes) {
    const Vec3 c = SphereCentre(sp);
    s.insert(s.end(), {c.x(), c.y(), c.z(), SphereRadius(sp)});
  }
  // Group spheres: centre = middle of the members' centre box, radius = max |c_i - C| + r_i,
  // inflated past its rounding so that every member sphere lies inside.
  for (std::size_t g0 = 0; g0 < n; g0 += kSphereGroup) {
    const std::size_t g1 = std::min(n, g0 + kSphereGroup);
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t k = g0; k < g1; ++k) {
      const Vec3 c(s[4 * k], s[4 * k + 1], s[4 * k + 2]);
      lo = lo.cwiseMin(c);
      hi = hi.cwiseMax(c);
    }
    const Vec3 centre = 0.5 * (lo + hi);
    double radius = 0.0;
    for (std::size_t k = g0; k < g1; ++k) {
      radius = std::max(radius, (Vec3(s[4 * k], s[4 * k + 1], s[4 * k + 2]) - centre).norm() + s[4 * k + 3]);
    }
    s.insert(s.end(), {centre.x(), centre.y(), centre.z(), radius * (1.0 + 1e-12) + 1e-9});
  }
  return s;
}

template <typename Real>
void CameraPlanes(const Scene& scene, const SE3& T_world_cam, double z_clip, double bx0, double bx1, double by0,
                  double by1, std::vector<CameraPlane<Real>>* out, const std::vector<double>* spheres,
                  PlaneOrder order, const TileMask* mask) {
  TSB_ENSURE(spheres == nullptr || spheres->size() == PlaneSpheresSize(scene.planes.size()), ConfigError,
             "plane spheres of size {}, the scene's {} planes need {}", spheres->size(), scene.planes.size(),
             PlaneSpheresSize(scene.planes.size()));
  out->clear();
  const Mat3 Rcw = T_world_cam.linear().transpose();
  const Vec3 c = T_world_cam.translation();
  const Vec3 view = T_world_cam.linear().col(2);
  // Cone around the optical axis that contains every ray (for a cheap bounding-sphere cull).
  const double tan_max = std::hypot(std::max(std::abs(bx0), std::abs(bx1)), std::max(std::abs(by0), std::abs(by1)));
  const double cos_max = 1.0 / std::sqrt(1.0 + tan_max * tan_max), sin_max = tan_max * cos_max;
  // Sphere culls (centre relative to the camera centre, world axes). A plane's sphere uses slack 0.
  // A group's sphere contains its members' spheres, and both tests are monotone in the sphere
  // (the cone distance below is 1-Lipschitz in the centre; a sub-cube projects into a sub-box with
  // a smaller pad), so a group culled with a slack that covers the rounding of the two evaluations
  // has every member culled by its own test: skipping the group changes no output.
  // Outside the cone (angle to the axis > max ray angle + the sphere's angular radius): distance
  // from the cone's surface = along sin - across cos (negative inside).
  auto outside_cone = [&](const Vec3& centre, double radius, double slack) {
    const double along = centre.dot(view);
    const double across = (centre - along * view).norm();
    return across * cos_max - along * sin_max > radius + slack;
  };
  // The sphere in camera axes: every point has z in [cz - r, cz + r] and x in [cx - r, cx + r]
  // (likewise y), so with cz - r > z_clip its projection x / z lies between the corner ratios (x / z
  // is monotone in x and in z). Padded by far more than the float box's 1e-5 and the rounding of
  // the corners, the box contains the plane's box: a plane outside every marked bin cannot meet a
  // marked tile.
  auto off_mask = [&](const Vec3& centre, double radius, double slack) {
    if (mask == nullptr) return false;
    const Vec3 cc = Rcw * centre;
    const double z0 = cc.z() - radius, z1 = cc.z() + radius;
    if (!(z0 > std::max(z_clip, 1e-3 * radius) + slack)) return false;
    const double xa = cc.x() - radius, xb = cc.x() + radius, ya = cc.y() - radius, yb = cc.y() + radius;
    const double pad = 1e-4;
    const double mx0 = std::min(xa / z0, xa / z1), mx1 = std::max(xb / z0, xb / z1);
    const double my0 = std::min(ya / z0, ya / z1), my1 = std::max(yb / z0, yb / z1);
    const double ax = 1.0 + std::max(std::abs(mx0), std::abs(mx1)), ay = 1.0 + std::max(std::abs(my0), std::abs(my1));
    const double px = pad * ax + (slack > 0.0 ? 1e-9 * ax : 0.0);
    const double py = pad * ay + (slack > 0.0 ? 1e-9 * ay : 0.0);
    return !mask->Any(mx0 - px, mx1 + px, my0 - py, my1 + py);
  };
  const std::size_t nplanes = scene.planes.size();
  for (std::size_t k = 0; k < nplanes; ++k) {
    const ScenePlane& sp = scene.planes[k];
    if (spheres != nullptr && k % kSphereGroup == 0 && k + 1 < nplanes) {  // a group of two or more
      const double* q = spheres->data() + 4 * (nplanes + k / kSphereGroup);
      const Vec3 centre = Vec3(q[0], q[1], q[2]) - c;
      const double slack = 1e-6 * (1.0 + centre.norm() + q[3]);
      if (outside_cone(centre, q[3], slack) || off_mask(centre, q[3], slack)) {
        k = std::min(nplanes, k + kSphereGroup) - 1;  // past the group's last plane
        continue;
      }
    }
    {
      Vec3 centre;
      double radius;
      if (spheres != nullptr) {
        const double* q = spheres->data() + 4 * k;
        centre = Vec3(q[0], q[1], q[2]) - c;
        radius = q[3];
      } else {
        centre = SphereCentre(sp) - c;
        radius = SphereRadius(sp);
      }
      if (outside_cone(centre, radius, 0.0) || off_mask(centre, radius, 0.0)) continue;
    }
    const Vec3 o = Rcw * (sp.origin - c);
    const Vec3 eu = Rcw * sp.axis_u, ev = Rcw * sp.axis_v;
    const Vec3 n = eu.cross(ev);
    // n . o summed as Eigen's 2-lane dot does, (x + y) + z, but from scalars: n is built in scalars,
    // and its packet reload after the stores stalled store forwarding.
    const double d = (n.x() * o.x() + n.y() * o.y()) + n.z() * o.z();
    if (std::abs(d) < 1e-9) continue;  // the camera lies in the plane: no ray hits it
    // Clip the rectangle against z >= z_clip (Sutherland-Hodgman, one plane).
    const Vec3 corners[4] = {o, o + sp.size_u * eu, o + sp.size_u * eu + sp.size_v * ev, o + sp.size_v * ev};
    Vec3 poly[8];
    int np = 0;
    for (int i = 0; i < 4; ++i) {
      const Vec3& a = corners[i];
      const Vec3& b = corners[(i + 1) % 4];
      const bool ina = a.z() >= z_clip, inb = b.z() >= z_clip;
      if (ina) poly[np++] = a;
      if (ina != inb) {
        const double s = (z_clip - a.z()) / (b.z() - a.z());
        poly[np++] = a + s * (b - a);
      }
    }
    if (np < 3) continue;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, zmin = 1e300;
    double qx[8], qy[8];  // the projected polygon
    for (int i = 0; i < np; ++i) {
      const double px = poly[i].x() / poly[i].z(), py = poly[i].y() / poly[i].z();
      qx[i] = px;
      qy[i] = py;
      x0 = std::min(x0, px);
      x1 = std::max(x1, px);
      y0 = std::min(y0, py);
      y1 = std::max(y1, py);
      zmin = std::min(zmin, poly[i].z());
    }
    if (x1 < bx0 || x0 > bx1 || y1 < by0 || y0 > by1) continue;
    CameraPlane<Real>& p = out->emplace_back();
    p.nx = static_cast<Real>(n.x());
    p.ny = static_cast<Real>(n.y());
    p.nz = static_cast<Real>(n.z());
    p.d = static_cast<Real>(d);
    p.ux = static_cast<Real>(eu.x());
    p.uy = static_cast<Real>(eu.y());
    p.uz = static_cast<Real>(eu.z());
    p.ou = static_cast<Real>(o.dot(eu));
    p.vx = static_cast<Real>(ev.x());
    p.vy = static_cast<Real>(ev.y());
    p.vz = static_cast<Real>(ev.z());
    p.ov = static_cast<Real>(o.dot(ev));
    p.su = static_cast<Real>(sp.size_u);
    p.sv = static_cast<Real>(sp.size_v);
    // Float planes: widen the culling data by a rounding margin so no hit is lost.
    const double eps = std::is_same<Real, float>::value ? 1e-5 : 0.0;
    p.zmin = static_cast<Real>(zmin * (1.0 - eps));
    p.bx0 = static_cast<Real>(x0 - eps);
    p.bx1 = static_cast<Real>(x1 + eps);
    p.by0 = static_cast<Real>(y0 - eps);
    p.by1 = static_cast<Real>(y1 + eps);
    p.plane = static_cast<int32_t>(k);
    // Projected polygon, counter-clockwise (TileCandidates tests its edges with an outward
    // margin; moving vertices instead is wrong for clipped polygons with far-away vertices).
    double area = 0.0;
    for (int i = 0; i < np; ++i) {
      const int j = i + 1 == np ? 0 : i + 1;
      area += qx[i] * qy[j] - qx[j] * qy[i];
    }
    const double span = std::max(x1 - x0, y1 - y0);
    if (std::abs(area) > 1e-6 * span * span && np <= 8) {
      for (int i = 0; i < np; ++i) {
        const int j = area > 0 ? i : np - 1 - i;
        p.px[i] = static_cast<float>(qx[j]);
        p.py[i] = static_cast<float>(qy[j]);
      }
      p.npoly = np;
    } else {
      p.npoly = 0;
    }
  }
  if (order == PlaneOrder::kScene) {
    for (auto& p : *out) PrepareEdges(&p);
    return;
  }
  // Sorted by (zmin, plane) (a total order, so the same as sorting the planes themselves), through
  // keys: the planes are large.
  thread_local std::vector<std::pair<Real, int32_t>> keys;
  thread_local std::vector<CameraPlane<Real>> tmp;
  keys.clear();
  for (std::size_t i = 0; i < out->size(); ++i) keys.emplace_back((*out)[i].zmin, static_cast<int32_t>(i));
  std::sort(keys.begin(), keys.end(), [&](const std::pair<Real, int32_t>& a, const std::pair<Real, int32_t>& b) {
    return a.first < b.first || (a.first == b.first && (*out)[a.second].plane < (*out)[b.second].plane);
  });
  tmp.swap(*out);
  out->clear();
  for (const auto& k : keys) {
    out->push_back(tmp[static_cast<std::size_t>(k.second)]);
    PrepareEdges(&out->back());
  }
}

template void CameraPlanes<float>(const Scene&, const SE3&, double, double, double, double, double,
                                  std::vector<CameraPlane<float>>*, const std::vector<double>*, PlaneOrder,
                                  const TileMask*);
template void CameraPlanes<double>(const Scene&, const SE3&, double, double, double, double, double,
                                   std::vector<CameraPlane<double>>*, const std::vector<double>*, PlaneOrder,
                                   const TileMask*);

namespace {
constexpr double kZClip = 1e-3;

void ForRange(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (pool != nullptr) {
    pool->ParallelFor(n, fn);
  } else {
    for (std::size_t i = 0; i < n; ++i) fn(i);
  }
}
}  // namespace

void RenderDepth(const Scene& scene, const RayTable& rays, const SE3& T_world_cam, std::vector<double>* depth,
                 std::vector<int>* plane, ThreadPool* pool) {
  const TileGrid grid = TileGrid::Build(rays, 16);
  std::vector<CameraPlane<double>> planes;
  CameraPlanes<double>(scene, T_world_cam, kZClip, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &planes);
  depth->assign(rays.size(), 0.0);
  if (plane != nullptr) plane->assign(rays.size(), -1);
  ForRange(pool, grid.size(), [&](std::size_t t) {
    std::vector<int32_t> cand;
    TileCandidates(planes, grid, static_cast<int>(t), &cand);
    if (cand.empty()) return;
    for (int y = grid.y_begin(static_cast<int>(t)); y < grid.y_end(static_cast<int>(t)); ++y) {
      for (int x = grid.x_begin(static_cast<int>(t)); x < grid.x_end(static_cast<int>(t)); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * rays.width + x;
        double z, u, v, den;
        const int hit = NearestHit<double>(planes.data(), static_cast<int>(planes.size()), cand.data(),
                                           static_cast<int>(cand.size()), rays.x[i], rays.y[i], kZClip, &z, &u, &v, &den);
        if (hit >= 0) {
          (*depth)[i] = z;
          if (plane != nullptr) (*plane)[i] = planes[hit].plane;
        }
      }
    }
  });
}

void CameraTwist(const SplineState& left, const SE3& T_left_cam, Vec3* v_cam, Vec3* w_cam) {
  const Mat3 Rcl = T_left_cam.linear().transpose();
  *w_cam = Rcl * left.w_body;
  *v_cam = Rcl * (left.v_body + left.w_body.cross(T_left_cam.translation()));
}

namespace {
// Log-spaced histogram for percentiles of positive values.
struct LogHist {
  double lo, hi;
  int bins;
  std::vector<double> count;
  LogHist(double l, double h, int b) : lo(std::log(l)), hi(std::log(h)), bins(b), count(static_cast<std::size_t>(b), 0.0) {}
  void Add(double v, double w = 1.0) {
    if (!(v > 0.0)) v = std::exp(lo);
    int k = static_cast<int>((std::log(v) - lo) / (hi - lo) * bins);
    k = std::clamp(k, 0, bins - 1);
    count[static_cast<std::size_t>(k)] += w;
  }
  void Merge(const LogHist& o) {
    for (std::size_t i = 0; i < count.size(); ++i) count[i] += o.count[i];
  }
  double Quantile(double q) const {
    double total = 0.0;
    for (double c : count) total += c;
    if (total <= 0.0) return 0.0;
    double acc = 0.0;
    for (int k = 0; k < bins; ++k) {
      acc += count[static_cast<std::size_t>(k)];
      if (acc > 0.0 && acc >= q * total) return std::exp(lo + (k + 0.5) * (hi - lo) / bins);
    }
    return std::exp(hi);
  }
};

// Image speed [px/s] of a static point at normalised (x, y) with inverse depth iz for the camera
// twist (v, w) (image Jacobian of a point, e.g. Chaumette & Hutchinson 2006), times the pixel
// magnification.
inline double PointFlow(double x, double y, double iz, const Vec3& v, const Vec3& w, double mag) {
  const double fx = (-v.x() + x * v.z()) * iz + x * y * w.x() - (1.0 + x * x) * w.y() + y * w.z();
  const double fy = (-v.y() + y * v.z()) * iz + (1.0 + y * y) * w.x() - x * y * w.y() - x * w.z();
  return mag * std::sqrt(fx * fx + fy * fy);
}
}  // namespace

SurveyResult SurveyScene(const Scene& scene, const std::vector<SimCamera>& cameras, const Se3Spline& spline,
                         int64_t t0_ns, int64_t t1_ns, int64_t dt_ns, int stride_px, ThreadPool* pool,
                         const std::vector<double>* level_gradient, double texel_px) {
  TSB_ENSURE(t1_ns >= t0_ns && dt_ns > 0 && stride_px >= 1, ConfigError, "invalid survey sampling");
  const int frames = static_cast<int>((t1_ns - t0_ns) / dt_ns) + 1;
  std::vector<TileGrid> grids;
  std::vector<PlaneBins> bins0(cameras.size());  // bins of 2 x 2 tiles (64 px)
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    grids.push_back(TileGrid::Build(cameras[c].rays, 32));
    bins0[c].Init(grids.back(), 2);
  }
  struct FrameOut {
    std::vector<double> near;
    LogHist depth{0.01, 1e4, 1200};
    LogHist flow{0.01, 1e6, 1200};
    double max_flow = 0, nohit = 0, flow_sum = 0, samples = 0, grad_sum = 0;
    double zmin = std::numeric_limits<double>::infinity(), zmax = 0;
  };
  std::vector<FrameOut> out(static_cast<std::size_t>(frames));
  const std::vector<double> spheres = PlaneSpheres(scene);
  ForRange(pool, static_cast<std::size_t>(frames), [&](std::size_t f) {
    const int64_t t = std::min(t1_ns, t0_ns + static_cast<int64_t>(f) * dt_ns);
    const SplineState st = spline.Evaluate(t);
    FrameOut& o = out[f];
    o.near.assign(scene.planes.size(), std::numeric_limits<double>::infinity());
    double nohit_worst = 0.0;
    std::vector<CameraPlane<double>> planes;
    std::vector<double> boxes, zmin;
    std::vector<int32_t> cand;
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      const RayTable& rays = cameras[c].rays;
      const SE3 T = st.T_world_body * cameras[c].T_left_cam;
      Vec3 v, w;
      CameraTwist(st, cameras[c].T_left_cam, &v, &w);
      // Scene order, binned; each tile's candidates then nearest first (the same lists as
      // TileCandidates over by-depth planes).
      CameraPlanes<double>(scene, T, kZClip, rays.x_min, rays.x_max, rays.y_min, rays.y_max, &planes, &spheres,
                           PlaneOrder::kScene);
      CompactBoxes(planes, &boxes, &zmin);
      PlaneBins bins = bins0[c];
      bins.Build(boxes.data(), planes.size());
      double nohit = 0, count = 0;
      const TileGrid& g = grids[c];
      for (int tile = 0; tile < static_cast<int>(g.size()); ++tile) {
        TileCandidates(planes, boxes.data(), bins, g, tile, &cand);
        SortCandidates(zmin.data(), cand.data(), static_cast<int>(cand.size()));
        for (int y = g.y_begin(tile); y < g.y_end(tile); ++y) {
          if (y % stride_px != 0) continue;
          for (int x = g.x_begin(tile); x < g.x_end(tile); ++x) {
            if (x % stride_px != 0) continue;
            const std::size_t i = static_cast<std::size_t>(y) * rays.width + x;
            double z = 0, u, vv, den;
            const int hit = cand.empty() ? -1
                                         : NearestHit<double>(planes.data(), static_cast<int>(planes.size()), cand.data(),
                                                              static_cast<int>(cand.size()), rays.x[i], rays.y[i], kZClip,
                                                              &z, &u, &vv, &den);
            count += 1;
            const double iz = hit >= 0 ? 1.0 / z : 0.0;
            if (hit < 0) {
              nohit += 1;
            } else {
              const double dist = z * std::sqrt(1.0 + rays.x[i] * rays.x[i] + rays.y[i] * rays.y[i]);
              double& nr = o.near[static_cast<std::size_t>(planes[hit].plane)];
              nr = std::min(nr, dist);
              o.depth.Add(z);
              o.zmin = std::min(o.zmin, z);
              o.zmax = std::max(o.zmax, z);
            }
            const double fl = PointFlow(rays.x[i], rays.y[i], iz, v, w, rays.mag[i]);
            if (hit >= 0 && level_gradient != nullptr && !level_gradient->empty()) {
              const ScenePlane& sp = scene.planes[static_cast<std::size_t>(planes[hit].plane)];
              if (sp.texture >= 0 && sp.texel_m > 0.0) {
                // Mip level as the renderer picks it: footprint over the level-0 footprint.
                const double fpm = std::abs(planes[hit].d) * rays.fp[i] / (den * den);
                const double lod = std::max(0.0, std::log2(fpm * texel_px / sp.texel_m));
                const auto& g = *level_gradient;
                const std::size_t k = std::min(g.size() - 1, static_cast<std::size_t>(lod));
                const double fr = std::min(1.0, lod - static_cast<double>(k));
                const double gl = k + 1 < g.size() ? g[k] + fr * (g[k + 1] - g[k]) : g[k];
                o.grad_sum += fl * gl * sp.contrast;
              }
            }
            o.flow.Add(fl);
            o.flow_sum += fl;
            o.samples += 1;
            o.max_flow = std::max(o.max_flow, fl);
          }
        }
      }
      nohit_worst = std::max(nohit_worst, count > 0 ? nohit / count : 0.0);
    }
    o.nohit = nohit_worst;
  });
  SurveyResult r;
  r.frames = frames;
  r.plane_near_m.assign(scene.planes.size(), std::numeric_limits<double>::infinity());
  LogHist depth{0.01, 1e4, 1200}, flow{0.01, 1e6, 1200};
  std::vector<double> frame_max;
  double nohit_sum = 0, flow_sum = 0, samples = 0, grad_sum = 0;
  r.min_depth_m = std::numeric_limits<double>::infinity();
  for (const auto& o : out) {
    r.min_depth_m = std::min(r.min_depth_m, o.zmin);
    r.max_depth_m = std::max(r.max_depth_m, o.zmax);
    for (std::size_t k = 0; k < o.near.size(); ++k) r.plane_near_m[k] = std::min(r.plane_near_m[k], o.near[k]);
    depth.Merge(o.depth);
    flow.Merge(o.flow);
    frame_max.push_back(o.max_flow);
    r.max_nohit_fraction = std::max(r.max_nohit_fraction, o.nohit);
    nohit_sum += o.nohit;
    flow_sum += o.flow_sum;
    grad_sum += o.grad_sum;
    samples += o.samples;
  }
  r.mean_nohit_fraction = frames > 0 ? nohit_sum / frames : 0.0;
  r.p01_depth_m = depth.Quantile(0.01);
  r.median_depth_m = depth.Quantile(0.5);
  r.p99_depth_m = depth.Quantile(0.99);
  std::sort(frame_max.begin(), frame_max.end());
  r.max_flow_px_s = frame_max.empty() ? 0.0 : frame_max.back();
  r.p99_flow_px_s = frame_max.empty() ? 0.0 : frame_max[static_cast<std::size_t>(0.99 * (frame_max.size() - 1))];
  r.median_flow_px_s = flow.Quantile(0.5);
  r.mean_flow_px_s = samples > 0 ? flow_sum / samples : 0.0;
  r.mean_flow_gradient = samples > 0 ? grad_sum / samples : 0.0;
  return r;
}

}  // namespace the_sean
