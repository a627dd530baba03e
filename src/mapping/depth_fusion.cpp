#include "the_sean/mapping/depth_fusion.hpp"

#include <immintrin.h>  // SSE2 (x86-64 baseline); AVX only behind a CPU check

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "the_sean/util/cpu_features.hpp"
#include "dynamic_batches.hpp"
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

namespace {

/// The valid points of a depth frame in row-major pixel order, structure of arrays: the fields
/// the regularisation's compatibility test (inv_depth, 2 sigma) and its fusion (scale2, nu) read.
struct RegPoints {
  std::vector<double> inv_depth, two_sigma, scale2, nu;
};

/// Sequential Student-t fusion step of the close set (ESVO DepthRegularization: nu is not
/// incremented): the posterior (nu_p, rho_p, s2_p) absorbs neighbour j.
inline void RegFuse(const RegPoints& q, uint32_t j, double* nu_p, double* rho_p, double* s2_p) {
  const double nu = std::min(*nu_p, q.nu[j]);
  const double s2_sum = *s2_p + q.scale2[j];
  const double mu = (q.scale2[j] * *rho_p + *s2_p * q.inv_depth[j]) / s2_sum;
  const double d = *rho_p - q.inv_depth[j];
  *s2_p = (nu + d * d / s2_sum) / (nu + 1.0) * (*s2_p * q.scale2[j]) / s2_sum;
  *nu_p = nu;
  *rho_p = mu;
}

/// Two fusion chains in the two lanes of SSE2 registers: every lane performs the operations of
/// RegFuse in the same order (IEEE add/mul/div/min are lane-wise and correctly rounded, so each
/// lane is bit-identical to the scalar chain). min(nu_p, q.nu) = (q.nu < nu_p ? q.nu : nu_p) =
/// MINPD(q.nu, nu_p).
struct RegLanes {
  __m128d nu, rho, s2;
  void Load(const RegPoints& q, uint32_t a, uint32_t b) {
    nu = _mm_set_pd(q.nu[b], q.nu[a]);
    rho = _mm_set_pd(q.inv_depth[b], q.inv_depth[a]);
    s2 = _mm_set_pd(q.scale2[b], q.scale2[a]);
  }
  void Fuse(const RegPoints& q, uint32_t a, uint32_t b) {
    const __m128d qnu = _mm_set_pd(q.nu[b], q.nu[a]), qrho = _mm_set_pd(q.inv_depth[b], q.inv_depth[a]),
                  qs2 = _mm_set_pd(q.scale2[b], q.scale2[a]);
    const __m128d n = _mm_min_pd(qnu, nu);
    const __m128d s2_sum = _mm_add_pd(s2, qs2);
    const __m128d mu = _mm_div_pd(_mm_add_pd(_mm_mul_pd(qs2, rho), _mm_mul_pd(s2, qrho)), s2_sum);
    const __m128d d = _mm_sub_pd(rho, qrho);
    const __m128d t = _mm_div_pd(_mm_add_pd(n, _mm_div_pd(_mm_mul_pd(d, d), s2_sum)), _mm_add_pd(n, _mm_set1_pd(1.0)));
    s2 = _mm_div_pd(_mm_mul_pd(t, _mm_mul_pd(s2, qs2)), s2_sum);
    nu = n;
    rho = mu;
  }
  void Store(int lane, double* nu_p, double* rho_p, double* s2_p) const {
    double a[2], b[2], c[2];
    _mm_storeu_pd(a, nu);
    _mm_storeu_pd(b, rho);
    _mm_storeu_pd(c, s2);
    *nu_p = a[lane];
    *rho_p = b[lane];
    *s2_p = c[lane];
  }
};

/// Appends to `out` the indices j in [j0, j1) compatible with (rho_c, ts = 2 sigma_c):
/// |rho_c - rho_j| < ts or < 2 sigma_j (ESVO studentTCompatibleTest), in increasing j; returns
/// the new end. `out` needs room for j1 - j0 entries (every candidate is written, the count
/// advances only on a hit).
uint32_t* CompatibleSse2(const RegPoints& q, uint32_t j0, uint32_t j1, double rho_c, double ts, uint32_t* out) {
  const double* rho = q.inv_depth.data();
  const double* two_sigma = q.two_sigma.data();
  const __m128d rc = _mm_set1_pd(rho_c), tsv = _mm_set1_pd(ts);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  uint32_t j = j0;
  for (; j + 1 < j1; j += 2) {
    const __m128d diff = _mm_and_pd(_mm_sub_pd(rc, _mm_loadu_pd(rho + j)), abs_mask);
    const int m = _mm_movemask_pd(_mm_or_pd(_mm_cmplt_pd(diff, tsv), _mm_cmplt_pd(diff, _mm_loadu_pd(two_sigma + j))));
    *out = j;
    out += m & 1;
    *out = j + 1;
    out += m >> 1;
  }
  if (j < j1) {
    const double diff = std::abs(rho_c - rho[j]);
    *out = j;
    out += (diff < ts) | (diff < two_sigma[j]);
  }
  return out;
}

__attribute__((target("avx"))) uint32_t* CompatibleAvx(const RegPoints& q, uint32_t j0, uint32_t j1, double rho_c,
                                                      double ts, uint32_t* out) {
  const double* rho = q.inv_depth.data();
  const double* two_sigma = q.two_sigma.data();
  const __m256d rc = _mm256_set1_pd(rho_c), tsv = _mm256_set1_pd(ts);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  uint32_t j = j0;
  for (; j + 3 < j1; j += 4) {
    const __m256d diff = _mm256_and_pd(_mm256_sub_pd(rc, _mm256_loadu_pd(rho + j)), abs_mask);
    const int m = _mm256_movemask_pd(_mm256_or_pd(_mm256_cmp_pd(diff, tsv, _CMP_LT_OQ),
                                                  _mm256_cmp_pd(diff, _mm256_loadu_pd(two_sigma + j), _CMP_LT_OQ)));
    out[0] = j;
    out += m & 1;
    out[0] = j + 1;
    out += (m >> 1) & 1;
    out[0] = j + 2;
    out += (m >> 2) & 1;
    out[0] = j + 3;
    out += m >> 3;
  }
  return CompatibleSse2(q, j, j1, rho_c, ts, out);  // the last < 4 candidates, same test and order
}

/// Fusion chains of the sorted close sets, eight at a time in two AVX registers of four lanes
/// (the operations of RegLanes::Fuse, lane-wise): groups of order[g..g+8) with ascending lengths;
/// returns the first group index not done. Lanes 1-3 of each register finish their longer chains
/// with RegFuse.
__attribute__((target("avx"))) std::size_t FuseChainsAvx(const RegPoints& q, const uint32_t* cl,
                                                         const std::pair<uint32_t, uint32_t>* spans,
                                                         const std::size_t* who, const uint32_t* order,
                                                         std::size_t n_order, double* rho_new) {
  struct Lanes4 {
    __m256d nu, rho, s2;
  };
  auto load = [&q](const uint32_t* const* p, uint32_t k, __m256d* nu, __m256d* rho, __m256d* s2)
                  __attribute__((target("avx"))) {
    *nu = _mm256_set_pd(q.nu[p[3][k]], q.nu[p[2][k]], q.nu[p[1][k]], q.nu[p[0][k]]);
    *rho = _mm256_set_pd(q.inv_depth[p[3][k]], q.inv_depth[p[2][k]], q.inv_depth[p[1][k]], q.inv_depth[p[0][k]]);
    *s2 = _mm256_set_pd(q.scale2[p[3][k]], q.scale2[p[2][k]], q.scale2[p[1][k]], q.scale2[p[0][k]]);
  };
  auto fuse = [&load](const uint32_t* const* p, uint32_t k, Lanes4* L) __attribute__((target("avx"))) {
    __m256d qnu, qrho, qs2;
    load(p, k, &qnu, &qrho, &qs2);
    const __m256d n = _mm256_min_pd(qnu, L->nu);
    const __m256d s2_sum = _mm256_add_pd(L->s2, qs2);
    const __m256d mu = _mm256_div_pd(_mm256_add_pd(_mm256_mul_pd(qs2, L->rho), _mm256_mul_pd(L->s2, qrho)), s2_sum);
    const __m256d d = _mm256_sub_pd(L->rho, qrho);
    const __m256d t = _mm256_div_pd(_mm256_add_pd(n, _mm256_div_pd(_mm256_mul_pd(d, d), s2_sum)),
                                    _mm256_add_pd(n, _mm256_set1_pd(1.0)));
    L->s2 = _mm256_div_pd(_mm256_mul_pd(t, _mm256_mul_pd(L->s2, qs2)), s2_sum);
    L->nu = n;
    L->rho = mu;
  };
  auto finish = [&](const Lanes4& L, const uint32_t* s, uint32_t from) __attribute__((target("avx"))) {
    double nu[4], rho[4], s2[4];
    _mm256_storeu_pd(nu, L.nu);
    _mm256_storeu_pd(rho, L.rho);
    _mm256_storeu_pd(s2, L.s2);
    rho_new[who[s[0]]] = rho[0];  // the shortest chain of the register ended at `from`
    for (int j = 1; j < 4; ++j) {
      for (uint32_t k = spans[s[j]].first + from; k < spans[s[j]].second; ++k) RegFuse(q, cl[k], &nu[j], &rho[j], &s2[j]);
      rho_new[who[s[j]]] = rho[j];
    }
  };
  std::size_t g = 0;
  for (; g + 8 <= n_order; g += 8) {
    const uint32_t* s = order + g;
    const uint32_t* p[8];
    uint32_t len[8];
    for (int j = 0; j < 8; ++j) {
      p[j] = cl + spans[s[j]].first;
      len[j] = spans[s[j]].second - spans[s[j]].first;
    }
    Lanes4 A, B;
    load(p, 0, &A.nu, &A.rho, &A.s2);
    load(p + 4, 0, &B.nu, &B.rho, &B.s2);
    uint32_t k = 1;
    for (; k < len[0]; ++k) {
      fuse(p, k, &A);
      fuse(p + 4, k, &B);
    }
    const uint32_t ka = k;
    for (; k < len[4]; ++k) fuse(p + 4, k, &B);
    finish(A, s, ka);
    finish(B, s + 4, k);
  }
  return g;
}

}  // namespace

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
  RegPoints nb;
  for (std::vector<double>* v : {&nb.inv_depth, &nb.two_sigma, &nb.scale2, &nb.nu}) v->reserve(n);
  for (int r = 0; r < H; ++r) {
    int32_t row_sum = 0;
    row_ptr[r] = static_cast<int32_t>(nb.inv_depth.size());
    for (int c = 0; c < W; ++c) {
      const int32_t j = idx[static_cast<std::size_t>(r) * W + c];
      if (j >= 0) {
        const DepthPoint& q = m.points()[j];
        nb.inv_depth.push_back(q.inv_depth);
        nb.two_sigma.push_back(2.0 * std::sqrt(q.variance));
        nb.scale2.push_back(q.scale2);
        nb.nu.push_back(q.nu);
        ++row_sum;
      }
      integral[static_cast<std::size_t>(r + 1) * (W + 1) + c + 1] = integral[static_cast<std::size_t>(r) * (W + 1) + c + 1] + row_sum;
    }
  }
  row_ptr[H] = static_cast<int32_t>(nb.inv_depth.size());
  // Valid points in row r with column < c.
  auto row_count = [&](int r, int c) {
    return integral[static_cast<std::size_t>(r + 1) * (W + 1) + c] - integral[static_cast<std::size_t>(r) * (W + 1) + c];
  };
  const bool avx = CpuHasAvx();
  // Per point: its close set (indices of the window's points compatible with it, in window
  // raster order) or none (invalid, too few neighbours, or at most min_close close points:
  // rho_new = -1 or unchanged without running the fusion). The fusion of a close set is one long
  // chain of dependent divisions; points are independent, so the chains of a batch of points are
  // sorted by length and run two per SSE2 register, two registers at a time, which fills the
  // divider instead of waiting on its latency. Each point's arithmetic is exactly the sequential
  // one.
  constexpr std::size_t kBatch = 128;
  struct Scratch {
    std::vector<uint32_t> close;
    std::vector<std::pair<uint32_t, uint32_t>> spans;  // [begin, end) in `close`
    std::vector<std::size_t> who;                      // point of each span
    std::vector<uint32_t> order;
  };
  auto batch = [&](std::size_t b0, std::size_t b1, Scratch& scratch) {
    std::vector<uint32_t>& close = scratch.close;
    std::vector<std::pair<uint32_t, uint32_t>>& spans = scratch.spans;
    std::vector<std::size_t>& who = scratch.who;
    std::vector<uint32_t>& order = scratch.order;
    close.clear();
    spans.clear();
    who.clear();
    for (std::size_t i = b0; i < b1; ++i) {
      const DepthPoint& c = m.points()[i];
      rho_new[i] = c.inv_depth;
      if (!c.valid()) continue;
      const int row = m.pixel(i) / W, col = m.pixel(i) % W;
      const int r0 = std::max(0, row - R), r1 = std::min(H - 1, row + R);
      const int c0 = std::max(0, col - R), c1 = std::min(W - 1, col + R);
      const int n_valid = integral[static_cast<std::size_t>(r1 + 1) * (W + 1) + c1 + 1] -
                          integral[static_cast<std::size_t>(r0) * (W + 1) + c1 + 1] -
                          integral[static_cast<std::size_t>(r1 + 1) * (W + 1) + c0] +
                          integral[static_cast<std::size_t>(r0) * (W + 1) + c0];
      if (n_valid <= params.min_neighbours) {
        rho_new[i] = -1.0;
        continue;
      }
      const double rho_c = c.inv_depth;
      const double ts = 2.0 * std::sqrt(c.variance);
      const std::size_t begin = close.size();
      close.resize(begin + static_cast<std::size_t>(n_valid));
      uint32_t* out = close.data() + begin;
      for (int r = r0; r <= r1; ++r) {
        const uint32_t j0 = static_cast<uint32_t>(row_ptr[r] + row_count(r, c0));
        const uint32_t j1 = static_cast<uint32_t>(row_ptr[r] + row_count(r, c1 + 1));
        out = avx ? CompatibleAvx(nb, j0, j1, rho_c, ts, out) : CompatibleSse2(nb, j0, j1, rho_c, ts, out);
      }
      const std::size_t n_close = static_cast<std::size_t>(out - (close.data() + begin));
      if (!(static_cast<int>(n_close) > params.min_close) || n_close == 0) {
        rho_new[i] = static_cast<int>(n_close) > params.min_close ? 0.0 : -1.0;  // empty set: rho_post = 0
        close.resize(begin);
        continue;
      }
      close.resize(begin + n_close);
      spans.emplace_back(static_cast<uint32_t>(begin), static_cast<uint32_t>(close.size()));
      who.push_back(i);
    }
    order.resize(spans.size());
    for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
      const uint32_t la = spans[a].second - spans[a].first, lb = spans[b].second - spans[b].first;
      return la != lb ? la < lb : a < b;
    });
    const uint32_t* cl = close.data();
    // Scalar tail of one chain from position `from` of its span.
    auto finish = [&](uint32_t s, uint32_t from, double nu_p, double rho_p, double s2_p) {
      for (uint32_t k = spans[s].first + from; k < spans[s].second; ++k) RegFuse(nb, cl[k], &nu_p, &rho_p, &s2_p);
      rho_new[who[s]] = rho_p;
    };
    std::size_t g = avx ? FuseChainsAvx(nb, cl, spans.data(), who.data(), order.data(), order.size(), rho_new.data()) : 0;
    for (; g + 4 <= order.size(); g += 4) {
      // Lengths ascending: len[0] <= len[1] <= len[2] <= len[3].
      const uint32_t s[4] = {order[g], order[g + 1], order[g + 2], order[g + 3]};
      const uint32_t* p[4];
      uint32_t len[4];
      for (int j = 0; j < 4; ++j) {
        p[j] = cl + spans[s[j]].first;
        len[j] = spans[s[j]].second - spans[s[j]].first;
      }
      RegLanes A, B;
      A.Load(nb, p[0][0], p[1][0]);
      B.Load(nb, p[2][0], p[3][0]);
      uint32_t k = 1;
      for (; k < len[0]; ++k) {
        A.Fuse(nb, p[0][k], p[1][k]);
        B.Fuse(nb, p[2][k], p[3][k]);
      }
      const uint32_t ka = k;
      for (; k < len[2]; ++k) B.Fuse(nb, p[2][k], p[3][k]);
      double nu_p, rho_p, s2_p;
      A.Store(0, &nu_p, &rho_p, &s2_p);
      rho_new[who[s[0]]] = rho_p;
      A.Store(1, &nu_p, &rho_p, &s2_p);
      finish(s[1], ka, nu_p, rho_p, s2_p);
      B.Store(0, &nu_p, &rho_p, &s2_p);
      rho_new[who[s[2]]] = rho_p;
      B.Store(1, &nu_p, &rho_p, &s2_p);
      finish(s[3], k, nu_p, rho_p, s2_p);
    }
    for (; g < order.size(); ++g) {
      const uint32_t s = order[g];
      const uint32_t j = cl[spans[s].first];
      finish(s, 1, nb.nu[j], nb.inv_depth[j], nb.scale2[j]);
    }
  };
  mapping_detail::DynamicBatches(pool, n, kBatch, [](int) { return Scratch(); }, batch);
  std::vector<DepthPoint>& pts = map->mutable_points();
  for (std::size_t i = 0; i < n; ++i) {
    pts[i].inv_depth = rho_new[i];
    if (params.update_map && rho_new[i] > 0.0) pts[i].p_cam = cam.Backproject(pts[i].x, rho_new[i]);
  }
  if (params.update_map) map->KeepIf([](const DepthPoint& p) { return p.inv_depth > 0.0; });
}

}  // namespace the_sean
