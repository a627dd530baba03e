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
#include <initializer_list>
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

namespace detail {
/// The float lane form of the box test: for a float b and a double x, b < x exactly when b < Up(x)
/// (the smallest float >= x), and b > x exactly when b > Down(x) (the largest float <= x).
struct FloatBoxTest {
  v4f hi, lo;
  FloatBoxTest(double x0, double x1, double y0, double y1) {
    const float inf = HUGE_VALF;
    hi = v4f{Down(x1), inf, Down(y1), inf};  // bx0 > x1 or by0 > y1: outside
    lo = v4f{-inf, Up(x0), -inf, Up(y0)};    // bx1 < x0 or by1 < y0: outside
  }
  static float Up(double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) < x ? std::nextafter(f, HUGE_VALF) : f;
  }
  static float Down(double x) {
    const float f = static_cast<float>(x);
    return static_cast<double>(f) > x ? std::nextafter(f, -HUGE_VALF) : f;
  }
  /// Outside-bits of the box at b (bx0, bx1, by0, by1): 0 when it overlaps the tile's box.
  int OutsideBits(const float* b) const {
    v4f v;
    std::memcpy(&v, b, 16);
    return LaneBits((v > hi) | (v < lo));
  }
};
/// The box at b (bx0, bx1, by0, by1) meets [x0, x1] x [y0, y1] (the scalar form of the test).
template <typename Real>
inline bool BoxMeets(const Real* b, double x0, double x1, double y0, double y1) {
  return !(b[1] < x0 || b[0] > x1 || b[3] < y0 || b[2] > y1);
}
}  // namespace detail

/// The planes' boxes as TileCandidates' compact array (bx0, bx1, by0, by1 of plane i at
/// boxes[4 i .. 4 i + 3]) and, if `zmin` is given, their nearest depths (SortCandidates' keys).
template <typename Real>
void CompactBoxes(const std::vector<CameraPlane<Real>>& planes, std::vector<Real>* boxes,
                  std::vector<Real>* zmin = nullptr) {
  boxes->clear();
  boxes->reserve(4 * planes.size());
  for (const auto& p : planes) boxes->insert(boxes->end(), {p.bx0, p.bx1, p.by0, p.by1});
  if (zmin == nullptr) return;
  zmin->clear();
  zmin->reserve(planes.size());
  for (const auto& p : planes) zmin->push_back(p.zmin);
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
    const detail::FloatBoxTest box(x0, x1, y0, y1);
    // Four planes per round.
    for (; i + 4 <= n; i += 4) {
      const int m = box.OutsideBits(boxes + 4 * i) | box.OutsideBits(boxes + 4 * i + 4) << 4 |
                    box.OutsideBits(boxes + 4 * i + 8) << 8 | box.OutsideBits(boxes + 4 * i + 12) << 12;
      const int any = m | m >> 1 | m >> 2 | m >> 3;  // bit 4k: plane i + k is outside
      if ((any & 0x1111) == 0x1111) continue;         // the common case: no box overlaps
      for (int k = 0; k < 4; ++k) {
        if (((m >> (4 * k)) & 15) == 0) sat(i + static_cast<std::size_t>(k));
      }
    }
    for (; i < n; ++i) {
      if (box.OutsideBits(boxes + 4 * i) == 0) sat(i);
    }
  }
  for (; i < n; ++i) {
    if (detail::BoxMeets(boxes + 4 * i, x0, x1, y0, y1)) sat(i);
  }
}

/// A regular grid of bins over the bounding box of a tile grid's ray boxes (z = 1 plane).
///
/// Contract: Bin(x) = clamp(floor((x - x_lo) * gx / (x_hi - x_lo)), 0, gx - 1) is monotone in x
/// (IEEE subtraction, multiplication by a positive number, floor and clamp are), so if two boxes
/// meet at some x, Bin(x) lies in both boxes' bin ranges (and the same in y).
class BinGrid {
 public:
  /// Bins of about tiles_per_bin x tiles_per_bin tiles.
  void Init(const TileGrid& grid, int tiles_per_bin);
  int bins_x() const { return gx_; }
  int bins_y() const { return gy_; }
  /// Inclusive bin ranges of the box [bx0, bx1] x [by0, by1] (finite): r = {x lo, x hi, y lo, y hi}.
  void Range(double bx0, double bx1, double by0, double by1, int* r) const {
    const int a = Bin(bx0, x_lo_, sx_, gx_), b = Bin(bx1, x_lo_, sx_, gx_);
    const int c = Bin(by0, y_lo_, sy_, gy_), d = Bin(by1, y_lo_, sy_, gy_);
    r[0] = std::min(a, b), r[1] = std::max(a, b), r[2] = std::min(c, d), r[3] = std::max(c, d);
  }
  /// Bin range of tile t (its ray box).
  const int* TileRange(int t) const { return tile_range_.data() + 4 * t; }

 private:
  static int Bin(double v, double lo, double scale, int n) {
    const double s = (v - lo) * scale;
    if (!(s > 0.0)) return 0;
    if (s >= static_cast<double>(n - 1)) return n - 1;
    return static_cast<int>(s);
  }
  int gx_ = 1, gy_ = 1;
  double x_lo_ = 0, y_lo_ = 0, sx_ = 0, sy_ = 0;  // bins per unit of x and y
  std::vector<int> tile_range_;                   // per tile: bin x range, bin y range (inclusive)
};

/// Conservative binning of the planes' projected boxes over a BinGrid, so that a tile tests only
/// the planes of the bins its box overlaps. A plane with a non-finite box is put in every bin. By
/// BinGrid's contract every plane TileCandidates() keeps for a tile is in one of the tile's bins,
/// and TileCandidates(planes, boxes, bins, grid, t) — the same tests, in plane order, over those
/// planes only — returns exactly TileCandidates(planes, boxes, grid, t).
class PlaneBins {
 public:
  /// Bins of about tiles_per_bin x tiles_per_bin tiles over the bounding box of the grid's tiles.
  void Init(const TileGrid& grid, int tiles_per_bin) {
    geo_.Init(grid, tiles_per_bin);
    words_ = 0;
    bits_.clear();
  }
  /// Bins n planes by their boxes (bx0, bx1, by0, by1 of plane i at boxes[4 i .. 4 i + 3]).
  template <typename Real>
  void Build(const Real* boxes, std::size_t n) {
    const int gx = geo_.bins_x(), gy = geo_.bins_y();
    words_ = (n + 63) / 64;
    bits_.assign(static_cast<std::size_t>(gx) * gy * words_, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const Real* b = boxes + 4 * i;
      int r[4];
      if (std::isfinite(b[0]) && std::isfinite(b[1]) && std::isfinite(b[2]) && std::isfinite(b[3])) {
        geo_.Range(b[0], b[1], b[2], b[3], r);
      } else {
        r[0] = 0, r[1] = gx - 1, r[2] = 0, r[3] = gy - 1;
      }
      const uint64_t bit = uint64_t{1} << (i % 64);
      for (int by = r[2]; by <= r[3]; ++by) {
        uint64_t* row = bits_.data() + (static_cast<std::size_t>(by) * gx) * words_ + i / 64;
        for (int bx = r[0]; bx <= r[1]; ++bx) row[static_cast<std::size_t>(bx) * words_] |= bit;
      }
    }
  }
  /// Calls f(i) once for every plane i (ascending) of a bin that tile t's box overlaps.
  template <typename F>
  void ForTile(int t, F&& f) const {
    const int* r = geo_.TileRange(t);
    const std::size_t gx = static_cast<std::size_t>(geo_.bins_x());
    const uint64_t* w = bits_.data() + (static_cast<std::size_t>(r[2]) * gx + r[0]) * words_;
    thread_local std::vector<uint64_t> acc;
    if (r[1] != r[0] || r[3] != r[2]) {  // several bins: their union
      acc.assign(words_, 0);
      for (int by = r[2]; by <= r[3]; ++by) {
        for (int bx = r[0]; bx <= r[1]; ++bx) {
          const uint64_t* b = bits_.data() + (static_cast<std::size_t>(by) * gx + bx) * words_;
          for (std::size_t k = 0; k < words_; ++k) acc[k] |= b[k];
        }
      }
      w = acc.data();
    }
    for (std::size_t k = 0; k < words_; ++k) {
      for (uint64_t m = w[k]; m != 0; m &= m - 1) f(k * 64 + static_cast<std::size_t>(__builtin_ctzll(m)));
    }
  }
  int bins_x() const { return geo_.bins_x(); }
  int bins_y() const { return geo_.bins_y(); }

 private:
  BinGrid geo_;
  std::size_t words_ = 0;
  std::vector<uint64_t> bits_;  // per bin (row-major), words_ words: bit i = plane i
};

/// The bins (one tile each) of a set of tiles, for CameraPlanes' pre-cull: a plane whose projection
/// lies in a box that meets no marked bin cannot be a candidate of a marked tile (BinGrid's
/// contract), so CameraPlanes may leave it out when only the marked tiles are rendered.
class TileMask {
 public:
  void Init(const TileGrid& grid) {
    geo_.Init(grid, 1);
    sat_.assign(static_cast<std::size_t>(geo_.bins_x() + 1) * (geo_.bins_y() + 1), 0);
  }
  /// Marks the bins of the tiles t with marked(t) (a predicate over the grid's tiles, 0 .. n - 1).
  template <typename F>
  void Mark(int n, F&& marked) {
    const int gx = geo_.bins_x(), gy = geo_.bins_y(), w = gx + 1;
    std::fill(sat_.begin(), sat_.end(), 0);
    for (int t = 0; t < n; ++t) {
      if (!marked(t)) continue;
      const int* r = geo_.TileRange(t);
      for (int by = r[2]; by <= r[3]; ++by) {
        for (int bx = r[0]; bx <= r[1]; ++bx) sat_[static_cast<std::size_t>(by + 1) * w + bx + 1] = 1;
      }
    }
    // Summed-area table: sat(x, y) = marked bins in [0, x) x [0, y).
    for (int y = 1; y <= gy; ++y) {
      for (int x = 1; x <= gx; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        sat_[i] += sat_[i - 1] + sat_[i - w] - sat_[i - w - 1];
      }
    }
  }
  /// True if the box [x0, x1] x [y0, y1] (finite) meets a marked bin.
  bool Any(double x0, double x1, double y0, double y1) const {
    int r[4];
    geo_.Range(x0, x1, y0, y1, r);
    const std::size_t w = static_cast<std::size_t>(geo_.bins_x()) + 1;
    const auto at = [&](int x, int y) { return sat_[static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x)]; };
    return at(r[1] + 1, r[3] + 1) - at(r[0], r[3] + 1) - at(r[1] + 1, r[2]) + at(r[0], r[2]) > 0;
  }

 private:
  BinGrid geo_;
  std::vector<int> sat_;  // (bins_x + 1) x (bins_y + 1)
};

/// TileCandidates(planes, boxes, grid, t, out) over the planes of tile t's bins only (same result).
template <typename Real>
void TileCandidates(const std::vector<CameraPlane<Real>>& planes, const Real* boxes, const PlaneBins& bins,
                    const TileGrid& grid, int t, std::vector<int32_t>* out) {
  out->clear();
  const double x0 = grid.bx0[t], x1 = grid.bx1[t], y0 = grid.by0[t], y1 = grid.by1[t];
  auto sat = [&](std::size_t i) {
    if (!EdgeSeparates(planes[i], x0, x1, y0, y1)) out->push_back(static_cast<int32_t>(i));
  };
  if constexpr (std::is_same<Real, float>::value) {
    const detail::FloatBoxTest box(x0, x1, y0, y1);
    bins.ForTile(t, [&](std::size_t i) {
      if (box.OutsideBits(boxes + 4 * i) == 0) sat(i);
    });
  } else {
    bins.ForTile(t, [&](std::size_t i) {
      if (detail::BoxMeets(boxes + 4 * i, x0, x1, y0, y1)) sat(i);
    });
  }
}

/// Order of CameraPlanes' output: by (zmin, plane) (nearest first, what NearestHit needs of a
/// candidate list), or by plane index (the scene's order; a caller then orders each candidate list,
/// SortCandidates).
enum class PlaneOrder { kByDepth, kScene };

/// Planes visible from T_world_cam (in front of z = z_clip, projection overlapping the given
/// ray box), in `order`. With `mask`, a plane whose bounding sphere lies in front of z = z_clip and
/// projects into a box (padded beyond the plane's float box) that meets no marked bin is left out:
/// the output then serves the marked tiles only (their candidate lists are unchanged).
/// `spheres` (optional, from PlaneSpheres(scene)) holds each plane's bounding sphere for the
/// cull, precomputed (the same values as computed inside), and the group spheres: a group whose
/// sphere is culled is skipped as a whole, which leaves out only planes that their own cull leaves
/// out (the output is the same as without groups).
template <typename Real>
void CameraPlanes(const Scene& scene, const SE3& T_world_cam, double z_clip, double bx0, double bx1, double by0,
                  double by1, std::vector<CameraPlane<Real>>* out, const std::vector<double>* spheres = nullptr,
                  PlaneOrder order = PlaneOrder::kByDepth, const TileMask* mask = nullptr);

/// Orders candidate positions into scene-ordered planes (PlaneOrder::kScene; the positions
/// ascending, as TileCandidates returns them) by (zmin, plane): the order the candidates of
/// by-depth planes have. Insertion sort, stable on ascending positions, i.e. ascending plane index.
template <typename Real>
inline void SortCandidates(const Real* zmin, int32_t* cand, int n) {
  for (int i = 1; i < n; ++i) {
    const int32_t c = cand[i];
    const Real z = zmin[c];
    int j = i;
    for (; j > 0 && z < zmin[cand[j - 1]]; --j) cand[j] = cand[j - 1];
    cand[j] = c;
  }
}

/// Planes per group sphere of PlaneSpheres (consecutive scene planes, e.g. one street segment).
inline constexpr int kSphereGroup = 8;
/// Bounding sphere of every plane (centre x, y, z and radius at 4 k .. 4 k + 3), then one sphere
/// containing the spheres of each group of kSphereGroup consecutive planes (group g at
/// 4 (P + g) .. 4 (P + g) + 3, P planes), for CameraPlanes' culls. Size PlaneSpheresSize(P).
std::vector<double> PlaneSpheres(const Scene& scene);
std::size_t PlaneSpheresSize(std::size_t planes);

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
