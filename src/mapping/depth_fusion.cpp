#include "the_sean/mapping/depth_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {

RectifiedCamera RectifiedCamera::FromRig(const StereoRig& rig) {
  RectifiedCamera c;
  c.width = rig.rect_width;
  c.height = rig.rect_height;
  c.fx = rig.P_left(0, 0);
  c.fy = rig.P_left(1, 1);
  c.cx = rig.P_left(0, 2);
  c.cy = rig.P_left(1, 2);
  c.P_left = rig.P_left;
  c.P_right = rig.P_right;
  c.baseline = rig.Baseline();
  c.fb = rig.FocalBaseline();
  TSB_ENSURE(c.width > 0 && c.height > 0 && c.fx > 0 && c.fy > 0 && c.baseline > 0, DataError,
             "mapping: invalid rectified camera ({}x{}, fx {}, baseline {})", c.width, c.height, c.fx, c.baseline);
  return c;
}

void StudentTUpdate(double rho_b, double scale2_b, double nu_b, DepthPoint* a) {
  const double nu = std::min(nu_b, a->nu);
  const double s2_sum = a->scale2 + scale2_b;
  const double mu = (scale2_b * a->inv_depth + a->scale2 * rho_b) / s2_sum;
  const double d = a->inv_depth - rho_b;
  const double s2 = (nu + d * d / s2_sum) / (nu + 1.0) * (a->scale2 * scale2_b) / s2_sum;
  a->inv_depth = mu;
  a->scale2 = s2;
  a->nu = nu + 1.0;
  a->variance = a->nu / (a->nu - 2.0) * a->scale2;
  ++a->age;
}

bool StudentTCompatible(double rho_a, double var_a, double rho_b, double var_b) {
  const double diff = std::abs(rho_a - rho_b);
  return diff < 2.0 * std::sqrt(var_a) || diff < 2.0 * std::sqrt(var_b);
}

// ---------------------------------------------------------------------------------------------

DepthMap::DepthMap(int width, int height) { Reset(width, height); }

void DepthMap::Reset(int width, int height) {
  width_ = width;
  height_ = height;
  index_.assign(static_cast<std::size_t>(width) * height, -1);
  points_.clear();
  pixels_.clear();
}

void DepthMap::Clear() {
  for (int32_t p : pixels_) index_[p] = -1;
  points_.clear();
  pixels_.clear();
}

DepthPoint& DepthMap::Insert(int row, int col, const DepthPoint& p) {
  const int32_t pix = row * width_ + col;
  TSB_ASSERT(index_[pix] < 0);
  index_[pix] = static_cast<int32_t>(points_.size());
  points_.push_back(p);
  pixels_.push_back(pix);
  return points_.back();
}

// ---------------------------------------------------------------------------------------------

bool PropagatePoint(const DepthPoint& prior, const SE3& T_frame_cam, const RectifiedCamera& cam, bool student_t,
                    DepthPoint* prop) {
  const Vec3& p = prior.p_cam;
  const Vec3 q = T_frame_cam * p;
  Vec2 x;
  if (!cam.ProjectLeft(q, &x)) return false;
  if (x.x() < 0.0 || x.x() >= cam.width || x.y() < 0.0 || x.y() >= cam.height) return false;
  const Eigen::Matrix4d& T = T_frame_cam.matrix();
  // drho'/drho at fixed (x/z, y/z), with ESVO's T(2,2) numerator (exact: T(2,0)x/z + T(2,1)y/z + T(2,2)).
  const double denom = (T(2, 0) * p.x() + T(2, 1) * p.y() + T(2, 3)) / p.z() + T(2, 2);
  const double J = T(2, 2) / (denom * denom);
  *prop = prior;
  prop->x = x;
  prop->inv_depth = 1.0 / q.z();
  prop->p_cam = q;
  if (student_t) {
    prop->scale2 = J * J * prior.scale2;
    prop->variance = prop->nu / (prop->nu - 2.0) * prop->scale2;
  } else {
    prop->variance = J * J * prior.variance;
  }
  return true;
}

namespace {

/// Target pixels of a propagated point: the 2x2 block {floor(x), floor(x)+1} (radius 0) or the
/// 3x3 block around floor(x) (any radius > 0; ESVO ignores the radius value).
int TargetPixels(const Vec2& x, int fusion_radius, int width, int height, int (*rc)[2]) {
  const int col = static_cast<int>(std::floor(x.x()));
  const int row = static_cast<int>(std::floor(x.y()));
  const int lo = fusion_radius == 0 ? 0 : -1;
  const int hi = 1;
  int n = 0;
  for (int dy = lo; dy <= hi; ++dy) {
    for (int dx = lo; dx <= hi; ++dx) {
      const int r = row + dy, c = col + dx;
      if (r < 0 || r >= height || c < 0 || c >= width) continue;
      rc[n][0] = r;
      rc[n][1] = c;
      ++n;
    }
  }
  return n;
}

std::vector<SE3> FrameFromCam(const PointSet& set, const SE3& T_world_frame) {
  const SE3 T_frame_world = T_world_frame.inverse();
  std::vector<SE3> out;
  out.reserve(set.T_world_cam.size());
  for (const SE3& T : set.T_world_cam) out.push_back(T_frame_world * T);
  return out;
}

}  // namespace

int FuseSet(const PointSet& set, const SE3& T_world_frame, const RectifiedCamera& cam, int fusion_radius,
            DepthMap* map) {
  const std::vector<SE3> T_frame_cam = FrameFromCam(set, T_world_frame);
  int n_fused = 0;
  int rc[9][2];
  DepthPoint prop;
  for (const DepthPoint& prior : set.points) {
    if (!PropagatePoint(prior, T_frame_cam[prior.pose], cam, true, &prop)) continue;
    const int n = TargetPixels(prop.x, fusion_radius, cam.width, cam.height, rc);
    for (int k = 0; k < n; ++k) {
      const int row = rc[k][0], col = rc[k][1];
      DepthPoint* cur = map->at(row, col);
      if (cur == nullptr) {
        // Case 1: empty pixel -> a new estimate at the pixel centre (age starts at 0, as ESVO).
        DepthPoint d;
        d.x = Vec2(col, row);
        d.inv_depth = prop.inv_depth;
        d.scale2 = prop.scale2;
        d.variance = prop.variance;
        d.nu = prop.nu;
        d.residual = prop.residual;
        d.p_cam = cam.Backproject(d.x, d.inv_depth);
        map->Insert(row, col, d);
      } else if (StudentTCompatible(prop.inv_depth, prop.variance, cur->inv_depth, cur->variance)) {
        // Case 2.1: compatible -> Student-t fusion. ESVO increments the age twice (in
        // update_studentT and in fusion()); kept, since age thresholds are tuned with it.
        StudentTUpdate(prop.inv_depth, prop.scale2, prop.nu, cur);
        ++cur->age;
        cur->residual = std::min(cur->residual, prop.residual);
        // ESVO recomputes p_cam from the propagated rho; we use the fused one (what the point now says).
        cur->p_cam = cam.Backproject(cur->x, cur->inv_depth);
        ++n_fused;
      } else {
        // Case 2.2: incompatible. Occlusion: the stored estimate is clearly nearer -> keep it.
        if (cur->inv_depth - 2.0 * std::sqrt(cur->variance) > prop.inv_depth) continue;
        if (prop.variance < cur->variance && prop.residual < cur->residual) *cur = prop;
      }
    }
  }
  return n_fused;
}

void NaivePropagation(const PointSet& set, const SE3& T_world_frame, const RectifiedCamera& cam, DepthMap* map) {
  const std::vector<SE3> T_frame_cam = FrameFromCam(set, T_world_frame);
  int rc[9][2];
  DepthPoint prop;
  for (const DepthPoint& prior : set.points) {
    if (!PropagatePoint(prior, T_frame_cam[prior.pose], cam, false, &prop)) continue;
    // Keep the Student-t parameters consistent with the propagated variance for later fusion.
    prop.scale2 = prop.nu > 2.0 ? prop.variance * (prop.nu - 2.0) / prop.nu : prop.variance;
    const int n = TargetPixels(prop.x, 0, cam.width, cam.height, rc);
    for (int k = 0; k < n; ++k) {
      const int row = rc[k][0], col = rc[k][1];
      DepthPoint* cur = map->at(row, col);
      if (cur == nullptr) {
        DepthPoint d = prop;
        d.x = Vec2(col, row);
        d.p_cam = cam.Backproject(d.x, d.inv_depth);
        map->Insert(row, col, d);
      } else if (cur->inv_depth <= prop.inv_depth && prop.residual < cur->residual) {
        *cur = prop;
      }
    }
  }
}

void CleanMap(double var_threshold, int age_threshold, double rho_min, double rho_max, DepthMap* map) {
  map->KeepIf([&](const DepthPoint& p) { return p.Valid(var_threshold, age_threshold, rho_max, rho_min); });
}

void RegularizeMap(const RegularizationParams& params, const RectifiedCamera& cam, ThreadPool* pool,
                   DepthMap* map) {
  const std::size_t n = map->size();
  std::vector<double> rho_new(n);
  const DepthMap& m = *map;
  const int R = params.radius, W = m.width(), H = m.height();
  // The valid points in row-major pixel order (a per-row list, CSR), with the fields the window
  // scan reads copied contiguously, and an integral image of their count: the neighbour count is
  // O(1) and the window scan visits only valid points of each window row, in the same order
  // (row by row, increasing column) as a dense scan of the window, so the sequential fusion below
  // is bit-identical to it.
  std::vector<int32_t> idx(static_cast<std::size_t>(W) * H, -1);
  for (std::size_t i = 0; i < n; ++i) {
    if (m.points()[i].valid()) idx[m.pixel(i)] = static_cast<int32_t>(i);
  }
  std::vector<int32_t> integral(static_cast<std::size_t>(W + 1) * (H + 1), 0);
  std::vector<int32_t> row_ptr(static_cast<std::size_t>(H) + 1, 0);
  struct Neighbour {
    double inv_depth, two_sigma, nu, scale2;
  };
  std::vector<Neighbour> nb;
  nb.reserve(n);
  for (int r = 0; r < H; ++r) {
    int32_t row_sum = 0;
    row_ptr[r] = static_cast<int32_t>(nb.size());
    for (int c = 0; c < W; ++c) {
      const int32_t j = idx[static_cast<std::size_t>(r) * W + c];
      if (j >= 0) {
        const DepthPoint& q = m.points()[j];
        nb.push_back({q.inv_depth, 2.0 * std::sqrt(q.variance), q.nu, q.scale2});
        ++row_sum;
      }
      integral[static_cast<std::size_t>(r + 1) * (W + 1) + c + 1] = integral[static_cast<std::size_t>(r) * (W + 1) + c + 1] + row_sum;
    }
  }
  row_ptr[H] = static_cast<int32_t>(nb.size());
  // Valid points in row r with column < c.
  auto row_count = [&](int r, int c) {
    return integral[static_cast<std::size_t>(r + 1) * (W + 1) + c] - integral[static_cast<std::size_t>(r) * (W + 1) + c];
  };
  auto one = [&](std::size_t i) {
    const DepthPoint& c = m.points()[i];
    rho_new[i] = c.inv_depth;
    if (!c.valid()) return;
    const int row = m.pixel(i) / W, col = m.pixel(i) % W;
    const int r0 = std::max(0, row - R), r1 = std::min(H - 1, row + R);
    const int c0 = std::max(0, col - R), c1 = std::min(W - 1, col + R);
    const int n_valid = integral[static_cast<std::size_t>(r1 + 1) * (W + 1) + c1 + 1] -
                        integral[static_cast<std::size_t>(r0) * (W + 1) + c1 + 1] -
                        integral[static_cast<std::size_t>(r1 + 1) * (W + 1) + c0] +
                        integral[static_cast<std::size_t>(r0) * (W + 1) + c0];
    if (n_valid <= params.min_neighbours) {
      rho_new[i] = -1.0;
      return;
    }
    const double rho_c = c.inv_depth;
    const double ts = 2.0 * std::sqrt(c.variance);
    int n_close = 0;
    double nu_post = 0, rho_post = 0, s2_post = 0;
    for (int r = r0; r <= r1; ++r) {
      const Neighbour* q = nb.data() + row_ptr[r] + row_count(r, c0);
      const Neighbour* q_end = nb.data() + row_ptr[r] + row_count(r, c1 + 1);
      for (; q != q_end; ++q) {
        const double diff = std::abs(rho_c - q->inv_depth);
        if (!(diff < ts || diff < q->two_sigma)) continue;
        if (n_close == 0) {
          nu_post = q->nu;
          rho_post = q->inv_depth;
          s2_post = q->scale2;
        } else {
          // Sequential Student-t fusion of the close set (ESVO: nu is not incremented here).
          const double nu = std::min(nu_post, q->nu);
          const double s2_sum = s2_post + q->scale2;
          const double mu = (q->scale2 * rho_post + s2_post * q->inv_depth) / s2_sum;
          const double d = rho_post - q->inv_depth;
          s2_post = (nu + d * d / s2_sum) / (nu + 1.0) * (s2_post * q->scale2) / s2_sum;
          nu_post = nu;
          rho_post = mu;
        }
        ++n_close;
      }
    }
    rho_new[i] = n_close > params.min_close ? rho_post : -1.0;
  };
  if (pool != nullptr) {
    pool->ParallelFor(n, one);
  } else {
    for (std::size_t i = 0; i < n; ++i) one(i);
  }
  std::vector<DepthPoint>& pts = map->mutable_points();
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].inv_depth = rho_new[i];
    if (params.update_map && rho_new[i] > 0.0) pts[i].p_cam = cam.Backproject(pts[i].x, rho_new[i]);
  }
  if (params.update_map) map->KeepIf([](const DepthPoint& p) { return p.inv_depth > 0.0; });
}

}  // namespace the_sean
