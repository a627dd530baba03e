#pragma once
/// \file
/// Ray casting of a planar scene: per-pixel ray tables of a camera (raw distorted grid from the
/// calibration's UndistortToNormalized, or a rectified pinhole grid), exact ray-plane intersection
/// with the nearest hit, depth / ground truth rendering and a geometric survey of a trajectory.
///
/// Rays are r = (x, y, 1) in the camera frame, so the ray parameter of a hit IS the depth Z along
/// the optical axis: Z = d / (n . r) for the plane n . p = d (camera frame).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <vector>

#include "the_sean/events/sim/lanes.hpp"
#include "the_sean/events/sim/scene.hpp"
#include "the_sean/events/sim/spline.hpp"
#include "the_sean/geometry/camera.hpp"

namespace the_sean {

class ThreadPool;

/// Viewing rays of every pixel of a grid (row-major, index y * width + x).
struct RayTable {
  int width = 0, height = 0;
  std::vector<double> x, y;     ///< ray (x, y, 1), normalised image coordinates
  std::vector<float> xf, yf;    ///< float copies for the event renderer
  std::vector<float> alpha;     ///< angular size of the pixel [rad] (largest of the two axes)
  std::vector<float> mag;       ///< largest singular value of d(pixel)/d(normalised) [px]
  std::vector<float> fp;        ///< alpha * |r|^2: footprint on a plane = |d| * fp / (n . r)^2 [m]
  double alpha_min = 0.0;       ///< smallest pixel angle [rad]
  double mag_max = 0.0;         ///< largest magnification [px]
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  ///< bounding box of all rays

  std::size_t size() const { return x.size(); }
  /// Raw sensor grid of a calibrated camera (pixel centres at integer coordinates, OpenCV).
  static RayTable FromCamera(const CameraIntrinsics& cam);
  /// Undistorted pinhole grid (e.g. the rectified camera of P = [fx 0 cx; 0 fy cy]).
  static RayTable Pinhole(int width, int height, double fx, double fy, double cx, double cy);
  /// From any per-pixel ray function (fills derived fields).
  template <typename F>
  static RayTable FromFunction(int width, int height, F&& ray) {
    RayTable t;
    t.width = width;
    t.height = height;
    t.x.resize(static_cast<std::size_t>(width) * height);
    t.y.resize(t.x.size());
    for (int yy = 0; yy < height; ++yy) {
      for (int xx = 0; xx < width; ++xx) {
        const Vec2 r = ray(xx, yy);
        t.x[yy * width + xx] = r.x();
        t.y[yy * width + xx] = r.y();
      }
    }
    t.Finish();
    return t;
  }
  /// Fills the derived fields from x, y.
  void Finish();
};

/// A scene plane expressed in one camera frame (n . p = d, in-plane coordinates
/// u = Z (eu . r) - ou, v = Z (ev . r) - ov for the hit Z r), with its normalised-plane bounding
/// box and nearest depth, for culling.
template <typename Real>
struct CameraPlane {
  Real nx, ny, nz, d;
  Real ux, uy, uz, ou;
  Real vx, vy, vz, ov;
  Real su, sv;
  Real zmin;                 ///< smallest depth over the (clipped) rectangle
  Real bx0, bx1, by0, by1;   ///< bounding box of its projection on the z = 1 plane
  int32_t plane;             ///< index in Scene::planes
  int32_t npoly;             ///< vertices of the projected (clipped, convex) polygon, 0 = use the box only
  float px[8], py[8];        ///< the polygon, counter-clockwise
  // Per edge k (px[k] -> px[k+1]), precomputed for TileCandidates: edge vector, reference vertex
  // (the endpoint nearer the origin) and the separation margin.
  float ex[8], ey[8], rx[8], ry[8];
  double margin[8];
};

/// Fills the per-edge culling data of p from its polygon (CameraPlanes does this).
template <typename Real>
inline void PrepareEdges(CameraPlane<Real>* p) {
  for (int k = 0; k < p->npoly; ++k) {
    const int k1 = k + 1 == p->npoly ? 0 : k + 1;
    const float ex = p->px[k1] - p->px[k], ey = p->py[k1] - p->py[k];
    // Reference: the edge's endpoint nearer the origin (clipped polygons have far vertices with
    // large float rounding); margin: float rounding of the vertices, ~0.05 px at DAVIS/Prophesee
    // focal lengths.
    const bool ka = std::abs(p->px[k]) + std::abs(p->py[k]) <= std::abs(p->px[k1]) + std::abs(p->py[k1]);
    const float rx = ka ? p->px[k] : p->px[k1], ry = ka ? p->py[k] : p->py[k1];
    p->ex[k] = ex;
    p->ey[k] = ey;
    p->rx[k] = rx;
    p->ry[k] = ry;
    // times |e| (the squares of floats are exact in double: one rounding before the sqrt)
    p->margin[k] = (1e-4 + 1e-6 * (std::abs(static_cast<double>(rx)) + std::abs(static_cast<double>(ry)))) *
                   std::sqrt(static_cast<double>(ex) * ex + static_cast<double>(ey) * ey);
  }
}

/// Square tiles of a ray table with the bounding box of their rays (culling, scheduling).
struct TileGrid {
  int tile = 16;
  int width = 0, height = 0, nx = 0, ny = 0;
  std::vector<double> bx0, bx1, by0, by1;  ///< ray bounding box per tile (index ty * nx + tx)
  static TileGrid Build(const RayTable& rays, int tile);
  std::size_t size() const { return bx0.size(); }
  int x_begin(int t) const { return (t % nx) * tile; }
  int y_begin(int t) const { return (t / nx) * tile; }
  int x_end(int t) const { return std::min(width, x_begin(t) + tile); }
  int y_end(int t) const { return std::min(height, y_begin(t) + tile); }
};

/// Separating axis test of a plane's projected polygon against the box [x0, x1] x [y0, y1] with
/// the polygon's edges (the box axes are the caller's test): true if an edge separates them.
template <typename Real>
bool EdgeSeparates(const CameraPlane<Real>& p, double x0, double x1, double y0, double y1) {
  for (int k = 0; k < p.npoly; ++k) {
    // Outward normal of a counter-clockwise polygon: (ey, -ex).
    const double ex = p.ex[k], ey = p.ey[k], rx = p.rx[k], ry = p.ry[k];
    const double cx = ey > 0 ? x0 : x1, cy = ex > 0 ? y1 : y0;  // box corner furthest inside
    if (ey * (cx - rx) - ex * (cy - ry) > p.margin[k]) return true;
  }
  return false;
}

/// Indices (into `planes`, order kept) of the planes whose box overlaps tile `t`.
template <typename Real>
void TileCandidates(const std::vector<CameraPlane<Real>>& planes, const TileGrid& grid, int t,
                    std::vector<int32_t>* out) {
  out->clear();
  const double x0 = grid.bx0[t], x1 = grid.bx1[t], y0 = grid.by0[t], y1 = grid.by1[t];
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const auto& p = planes[i];
    if (p.bx1 < x0 || p.bx0 > x1 || p.by1 < y0 || p.by0 > y1) continue;
    if (!EdgeSeparates(p, x0, x1, y0, y1)) out->push_back(static_cast<int32_t>(i));
  }
}

/// TileCandidates() with the planes' boxes also given as a compact array (bx0, bx1, by0, by1 of
/// plane i at boxes[4 i .. 4 i + 3], as in `planes`): the same result, with the box test reading
/// 16 bytes per plane instead of a whole CameraPlane.
template <typename Real>
void TileCandidates(const std::vector<CameraPlane<Real>>& planes, const Real* boxes, const TileGrid& grid, int t,
                    std::vector<int32_t>* out) {
  out->clear();
  const double x0 = grid.bx0[t], x1 = grid.bx1[t], y0 = grid.by0[t], y1 = grid.by1[t];
  const std::size_t n = planes.size();
  auto sat = [&](std::size_t i) {
    if (!EdgeSeparates(planes[i], x0, x1, y0, y1)) out->push_back(static_cast<int32_t>(i));
  };
  std::size_t i = 0;
  if constexpr (std::is_same<Real, float>::value) {
    // Four lanes per plane: for a float b and a double x, b < x exactly when b < Up(x) (the
    // smallest float >= x), and b > x exactly when b > Down(x) (the largest float <= x).
    auto up = [](double x) {
      float f = static_cast<float>(x);
      return static_cast<double>(f) < x ? std::nextafter(f, HUGE_VALF) : f;
    };
    auto down = [](double x) {
      float f = static_cast<float>(x);
      return static_cast<double>(f) > x ? std::nextafter(f, -HUGE_VALF) : f;
    };
    const float inf = HUGE_VALF;
    const v4f hi = {down(x1), inf, down(y1), inf};   // bx0 > x1 or by0 > y1: outside
    const v4f lo = {-inf, up(x0), -inf, up(y0)};     // bx1 < x0 or by1 < y0: outside
    // Outside-bits of plane k: one LaneBits of its four comparisons; four planes per round.
    auto outside_bits = [&](std::size_t k) {
      v4f b;
      std::memcpy(&b, boxes + 4 * k, 16);
      const v4i outside = (b > hi) | (b < lo);
      return LaneBits(outside);
    };
    for (; i + 4 <= n; i += 4) {
      const int m = outside_bits(i) | outside_bits(i + 1) << 4 | outside_bits(i + 2) << 8 | outside_bits(i + 3) << 12;
      const int any = m | m >> 1 | m >> 2 | m >> 3;  // bit 4k: plane i + k is outside
      if ((any & 0x1111) == 0x1111) continue;         // the common case: no box overlaps
      for (int k = 0; k < 4; ++k) {
        if (((m >> (4 * k)) & 15) == 0) sat(i + static_cast<std::size_t>(k));
      }
    }
    for (; i < n; ++i) {
      if (outside_bits(i) == 0) sat(i);
    }
  }
  for (; i < n; ++i) {
    const Real* b = boxes + 4 * i;
    if (b[1] < x0 || b[0] > x1 || b[3] < y0 || b[2] > y1) continue;
    sat(i);
  }
}

/// Planes visible from T_world_cam (in front of z = z_clip, projection overlapping the given
/// ray box), sorted by zmin (nearest first).
/// `spheres` (optional, from PlaneSpheres(scene)) holds each plane's bounding sphere for the
/// cull, precomputed: the same values as computed inside.
template <typename Real>
void CameraPlanes(const Scene& scene, const SE3& T_world_cam, double z_clip, double bx0, double bx1, double by0,
                  double by1, std::vector<CameraPlane<Real>>* out, const std::vector<double>* spheres = nullptr);

/// Bounding sphere of every plane (centre x, y, z and radius at 4 k .. 4 k + 3) for CameraPlanes.
std::vector<double> PlaneSpheres(const Scene& scene);

/// Nearest hit of ray (rx, ry, 1) among `planes` (sorted by zmin). Returns the plane's position
/// in `planes` or -1; *z = depth, (*u, *v) in-plane coordinates, *den = n . r.
template <typename Real>
inline int NearestHit(const CameraPlane<Real>* planes, int n, const int32_t* candidates, int num_candidates, Real rx,
                      Real ry, Real z_clip, Real* z, Real* u, Real* v, Real* den) {
  int best = -1;
  Real bz = Real(1e30), bu = 0, bv = 0, bd = 0;
  for (int c = 0; c < num_candidates; ++c) {
    const CameraPlane<Real>& p = planes[candidates[c]];
    if (p.zmin >= bz) break;
    const Real dn = p.nx * rx + p.ny * ry + p.nz;
    if (dn == Real(0)) continue;
    const Real zz = p.d / dn;
    if (!(zz > z_clip) || zz >= bz) continue;
    const Real uu = zz * (p.ux * rx + p.uy * ry + p.uz) - p.ou;
    if (uu < Real(0) || uu > p.su) continue;
    const Real vv = zz * (p.vx * rx + p.vy * ry + p.vz) - p.ov;
    if (vv < Real(0) || vv > p.sv) continue;
    best = candidates[c];
    bz = zz;
    bu = uu;
    bv = vv;
    bd = dn;
  }
  (void)n;
  *z = bz;
  *u = bu;
  *v = bv;
  *den = bd;
  return best;
}

/// Depth image (double, exact ray-plane intersection, 0 where nothing is hit) of `rays` from the
/// camera at T_world_cam; optional index of the hit plane (-1 none).
void RenderDepth(const Scene& scene, const RayTable& rays, const SE3& T_world_cam, std::vector<double>* depth,
                 std::vector<int>* plane = nullptr, ThreadPool* pool = nullptr);

/// A camera of the simulated rig: its ray table and its pose in the left camera frame.
struct SimCamera {
  RayTable rays;
  SE3 T_left_cam = SE3::Identity();
};

/// Body twist of a camera rigidly attached to the left camera (T_left_cam), in its own axes.
void CameraTwist(const SplineState& left, const SE3& T_left_cam, Vec3* v_cam, Vec3* w_cam);

/// Geometric statistics of a scene seen along a trajectory (sampled in time and pixels).
struct SurveyResult {
  std::vector<double> plane_near_m;  ///< nearest observed distance per plane (+inf never seen)
  double min_depth_m = 0, p01_depth_m = 0, median_depth_m = 0, p99_depth_m = 0, max_depth_m = 0;
  double max_nohit_fraction = 0;     ///< worst frame: fraction of pixels hitting nothing
  double mean_nohit_fraction = 0;
  double max_flow_px_s = 0;          ///< largest image speed of a static point [px/s]
  double p99_flow_px_s = 0;          ///< 99th percentile over frames of the frame's largest speed
  double median_flow_px_s = 0;       ///< median over samples of the pixel speed
  double mean_flow_px_s = 0;         ///< mean over samples of the pixel speed
  /// Mean over samples of pixel speed x texture log-intensity gradient per texel at the sampled
  /// mip level x plane contrast [log intensity per texel x px/s] (0 without level_gradient):
  /// events per second per pixel ~ this / (texel_px C).
  double mean_flow_gradient = 0;
  int frames = 0;
};

/// Samples every `stride_px` pixel of every camera every `dt_ns` in [t0, t1].
/// With `level_gradient` (mean |dL| per texel of each mip level, Texture::MeanGradient) and the
/// planes' texel sizes assigned, also estimates the texture-driven event rate.
SurveyResult SurveyScene(const Scene& scene, const std::vector<SimCamera>& cameras, const Se3Spline& spline,
                         int64_t t0_ns, int64_t t1_ns, int64_t dt_ns, int stride_px, ThreadPool* pool = nullptr,
                         const std::vector<double>* level_gradient = nullptr, double texel_px = 0.35);

}  // namespace the_sean
