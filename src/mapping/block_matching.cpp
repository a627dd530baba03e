#include "the_sean/mapping/block_matching.hpp"

#include <emmintrin.h>  // SSE2: part of the x86-64 baseline

#include <algorithm>
#include <cstring>
#include <cmath>
#include <vector>

namespace the_sean {

double ZnccCost(const cv::Mat& img_a, int ax, int ay, const cv::Mat& img_b, int bx, int by, int w, int h) {
  int64_t sa = 0, saa = 0, sb = 0, sbb = 0, sab = 0;
  for (int y = 0; y < h; ++y) {
    const uint8_t* ra = img_a.ptr<uint8_t>(ay + y) + ax;
    const uint8_t* rb = img_b.ptr<uint8_t>(by + y) + bx;
    for (int x = 0; x < w; ++x) {
      const int a = ra[x], b = rb[x];
      sa += a;
      saa += a * a;
      sb += b;
      sbb += b * b;
      sab += a * b;
    }
  }
  return 0.5 * (1.0 - ZnccFromSums(static_cast<int64_t>(w) * h, sa, saa, sb, sbb, sab));
}

namespace {

/// Right-image column sums over the patch rows for columns [c0, c1], as prefix sums, so that
/// the sums of any window of columns cost O(1).
struct StripSums {
  int c0 = 0;
  std::vector<int64_t> s, ss;  ///< prefix sums: s[k] = sum of columns c0 .. c0 + k - 1

  void Build(const cv::Mat& img, int row0, int rows, int col0, int col1) {
    c0 = col0;
    const int n = col1 - col0 + 1;
    s.assign(static_cast<std::size_t>(n) + 1, 0);
    ss.assign(static_cast<std::size_t>(n) + 1, 0);
    std::vector<int64_t> cs(n, 0), css(n, 0);
    for (int r = 0; r < rows; ++r) {
      const uint8_t* p = img.ptr<uint8_t>(row0 + r) + col0;
      for (int k = 0; k < n; ++k) {
        cs[k] += p[k];
        css[k] += p[k] * p[k];
      }
    }
    for (int k = 0; k < n; ++k) {
      s[k + 1] = s[k] + cs[k];
      ss[k + 1] = ss[k] + css[k];
    }
  }
  /// Sums of columns [x, x + w).
  void Window(int x, int w, int64_t* sum, int64_t* sum2) const {
    const int a = x - c0;
    *sum = s[a + w] - s[a];
    *sum2 = ss[a + w] - ss[a];
  }
};

/// A patch copied once into a zero-padded buffer (rows of a multiple of 16 bytes), so that its
/// cross term with any patch of another image is an SSE2 multiply-add over whole 16-byte rows.
/// The padding multiplies whatever lies right of the other patch by 0, so the integer result is
/// exactly CrossSum's.
class FixedPatch {
 public:
  FixedPatch(const cv::Mat& img, int x, int ty, int w, int h)
      : w_(w), h_(h), stride_((w + 15) / 16 * 16), simd_(static_cast<int64_t>(w) * h < 33000) {
    buf_.assign(static_cast<std::size_t>(stride_) * h, 0);
    for (int y = 0; y < h; ++y) std::memcpy(buf_.data() + y * stride_, img.ptr<uint8_t>(ty + y) + x, w);
  }
  /// sum(patch * other patch at (ox, ty)).
  int64_t Cross(const cv::Mat& other, int ox, int ty) const {
    if (!simd_ || ox + stride_ > other.cols) {
      int64_t acc = 0;
      for (int y = 0; y < h_; ++y) {
        const uint8_t* a = buf_.data() + y * stride_;
        const uint8_t* b = other.ptr<uint8_t>(ty + y) + ox;
        int32_t row = 0;
        for (int x = 0; x < w_; ++x) row += static_cast<int32_t>(a[x]) * static_cast<int32_t>(b[x]);
        acc += row;
      }
      return acc;
    }
    const __m128i zero = _mm_setzero_si128();
    __m128i acc = _mm_setzero_si128();  // w * h * 255^2 < 2^31 (simd_)
    for (int y = 0; y < h_; ++y) {
      const uint8_t* a = buf_.data() + y * stride_;
      const uint8_t* b = other.ptr<uint8_t>(ty + y) + ox;
      for (int k = 0; k < stride_; k += 16) {
        const __m128i va = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + k));
        const __m128i vb = _mm_loadu_si128(reinterpret_cast<const __m128i*>(b + k));
        acc = _mm_add_epi32(acc, _mm_madd_epi16(_mm_unpacklo_epi8(va, zero), _mm_unpacklo_epi8(vb, zero)));
        acc = _mm_add_epi32(acc, _mm_madd_epi16(_mm_unpackhi_epi8(va, zero), _mm_unpackhi_epi8(vb, zero)));
      }
    }
    alignas(16) int32_t lanes[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lanes), acc);
    return static_cast<int64_t>(lanes[0]) + lanes[1] + lanes[2] + lanes[3];
  }

 private:
  int w_, h_, stride_;
  bool simd_;
  std::vector<uint8_t> buf_;
};

}  // namespace

bool BlockMatcher::PatchInside(int x, int y, int width, int height) const {
  const int hx = (p_.patch_width - 1) / 2, hy = (p_.patch_height - 1) / 2;
  // The patch stays >= 1 px away from the border (ESVO isValidPatch: later bilinear reads).
  return x - hx >= 1 && y - hy >= 1 && x + hx < width - 1 && y + hy < height - 1;
}

BmStatus BlockMatcher::Verify(const cv::Mat& ts_left, const cv::Mat& ts_right, const BlockMatch& m,
                              const double* costs, int d0, int d1, int search_lo, int search_hi) const {
  if (p_.uniqueness > 0.0) {
    // Every other candidate (beyond the +-1 px neighbours of the minimum) must cost more than
    // best / (1 - uniqueness).
    const double limit = (1.0 - p_.uniqueness);
    for (int d = d0; d <= d1; ++d) {
      const double c = costs[d - d0];
      if (c < 0.0 || std::abs(d - m.disparity) <= 1) continue;
      if (c * limit <= m.cost) return BmStatus::kNotUnique;
    }
  }
  if (p_.lr_tolerance >= 0) {
    // The right patch at x2 = x1 - d searched back along the left line: left centre x2 + d'.
    const int W = ts_left.cols, H = ts_left.rows;
    const int w = p_.patch_width, h = p_.patch_height, hx = (w - 1) / 2, hy = (h - 1) / 2;
    const int64_t n = static_cast<int64_t>(w) * h;
    const int x2 = m.x1 - m.disparity, ty = m.y1 - hy;
    int64_t sr = 0, srr = 0;
    for (int y = 0; y < h; ++y) {
      const uint8_t* b = ts_right.ptr<uint8_t>(ty + y) + (x2 - hx);
      for (int x = 0; x < w; ++x) {
        sr += b[x];
        srr += b[x] * b[x];
      }
    }
    const int col0 = std::max(1, x2 + search_lo - hx), col1 = std::min(W - 2, x2 + search_hi + hx);
    if (col1 - col0 + 1 < w) return BmStatus::kLeftRightFailed;
    StripSums strip;
    strip.Build(ts_left, ty, h, col0, col1);
    const FixedPatch rpatch(ts_right, x2 - hx, ty, w, h);
    double best_c = 2.0;
    int best_d = -1;
    for (int d = search_lo; d <= search_hi; ++d) {
      const int xl = x2 + d;
      if (!PatchInside(xl, m.y1, W, H) || xl - hx < col0 || xl + hx > col1) continue;
      int64_t sl, sll;
      strip.Window(xl - hx, w, &sl, &sll);
      const double c = 0.5 * (1.0 - ZnccFromSums(n, sl, sll, sr, srr, rpatch.Cross(ts_left, xl - hx, ty)));
      if (c <= best_c) {  // ties -> the larger disparity, as the forward search
        best_c = c;
        best_d = d;
      }
    }
    if (best_d < 0 || std::abs(best_d - m.disparity) > p_.lr_tolerance) return BmStatus::kLeftRightFailed;
  }
  return BmStatus::kMatched;
}

BmStatus BlockMatcher::Prepare(const cv::Mat& ts_left, const cv::Mat& valid_mask, float xr, float yr,
                               BlockMatch* m, int64_t* sl, int64_t* sll) const {
  const int W = ts_left.cols, H = ts_left.rows;
  if (!(xr >= 0.0f && xr <= W - 1 && yr >= 0.0f && yr <= H - 1)) return BmStatus::kOutside;
  m->x_left = xr;
  m->y_left = yr;
  m->x1 = static_cast<int>(std::floor(xr));
  m->y1 = static_cast<int>(std::floor(yr));
  if (!valid_mask.empty() && valid_mask.at<uint8_t>(m->y1, m->x1) <= 125) return BmStatus::kMasked;
  if (!PatchInside(m->x1, m->y1, W, H)) return BmStatus::kBorder;
  const int hx = (p_.patch_width - 1) / 2, hy = (p_.patch_height - 1) / 2;
  int64_t s = 0, s2 = 0;
  int zeros = 0;
  for (int y = 0; y < p_.patch_height; ++y) {
    const uint8_t* a = ts_left.ptr<uint8_t>(m->y1 - hy + y) + (m->x1 - hx);
    for (int x = 0; x < p_.patch_width; ++x) {
      s += a[x];
      s2 += a[x] * a[x];
      zeros += a[x] < 1;
    }
  }
  // Low information-to-noise: more than 95% of the template is empty (ESVO, ESVO2).
  if (zeros > 0.95 * p_.patch_width * p_.patch_height) return BmStatus::kLowInformation;
  *sl = s;
  *sll = s2;
  return BmStatus::kMatched;
}

BmStatus BlockMatcher::MatchEsvo(const cv::Mat& ts_left, const cv::Mat& ts_right, const cv::Mat& valid_mask,
                                 float xr, float yr, BlockMatch* m) const {
  int64_t sl = 0, sll = 0;
  const BmStatus st = Prepare(ts_left, valid_mask, xr, yr, m, &sl, &sll);
  if (st != BmStatus::kMatched) return st;
  const int W = ts_left.cols, H = ts_left.rows;
  const int w = p_.patch_width, h = p_.patch_height, hx = (w - 1) / 2, hy = (h - 1) / 2;
  const int64_t n = static_cast<int64_t>(w) * h;
  const int lx = m->x1 - hx, ty = m->y1 - hy;
  const int dmin = p_.min_disparity, dmax = p_.max_disparity, step = p_.step;
  // Right columns any valid candidate can touch.
  const int col0 = std::max(1, m->x1 - dmax - hx), col1 = std::min(W - 2, m->x1 - dmin + hx);
  if (col1 - col0 + 1 < w) return BmStatus::kSearchFailed;
  StripSums strip;
  strip.Build(ts_right, ty, h, col0, col1);
  const FixedPatch lpatch(ts_left, lx, ty, w, h);

  const int n_d = dmax - dmin + 1;
  std::vector<double> cost(n_d, -1.0);  // -1 = not evaluated; 1 = invalid position (ZNCC_MAX)
  auto eval = [&](int d) {
    double& c = cost[d - dmin];
    if (c >= 0.0) return c;
    const int x2 = m->x1 - d;
    if (!PatchInside(x2, m->y1, W, H)) {
      c = 1.0;
    } else {
      int64_t sr, srr;
      strip.Window(x2 - hx, w, &sr, &srr);
      const int64_t slr = lpatch.Cross(ts_right, x2 - hx, ty);
      c = 0.5 * (1.0 - ZnccFromSums(n, sl, sll, sr, srr, slr));
    }
    return c;
  };

  double min_cost = 1.0;
  int best = -1;
  for (int d = dmin; d <= dmax; d += step) {
    const double c = eval(d);
    if (c < 1.0 && c <= min_cost) {  // ties -> the larger disparity
      min_cost = c;
      best = d;
    }
  }
  if (best < 0) return BmStatus::kSearchFailed;
  if (step > 1) {
    // Coarse success needs evaluated, valid neighbours at best +- step.
    const int lo = best - step, hi = best + step;
    if (lo < dmin || hi > dmax || cost[lo - dmin] < 0.0 || cost[hi - dmin] < 0.0 || cost[lo - dmin] >= 1.0 ||
        cost[hi - dmin] >= 1.0 || !(min_cost < p_.threshold)) {
      return BmStatus::kSearchFailed;
    }
    for (int d = std::max(dmin, best - (step - 1)); d <= std::min(dmax, best + (step - 1)); ++d) {
      const double c = eval(d);
      if (c < 1.0 && c <= min_cost) {
        min_cost = c;
        best = d;
      }
    }
  }
  if (!(min_cost < p_.threshold)) return BmStatus::kAboveThreshold;
  m->disparity = best;
  m->cost = min_cost;
  return Verify(ts_left, ts_right, *m, cost.data(), dmin, dmax, dmin, dmax);
}

BmStatus BlockMatcher::MatchEsvo2(const cv::Mat& ts_left, const cv::Mat& ts_right, const cv::Mat& valid_mask,
                                  float xr, float yr, BlockMatch* m) const {
  int64_t sl = 0, sll = 0;
  const BmStatus st = Prepare(ts_left, valid_mask, xr, yr, m, &sl, &sll);
  if (st != BmStatus::kMatched) return st;
  const int W = ts_left.cols, H = ts_left.rows;
  const int w = p_.patch_width, h = p_.patch_height, hx = (w - 1) / 2, hy = (h - 1) / 2;
  const int64_t n = static_cast<int64_t>(w) * h;
  const int lx = m->x1 - hx, ty = m->y1 - hy;
  const int low = 1;
  // The right strip must stay inside the image (ESVO2 bounds with the raw x; we use the
  // rectified patch centre).
  const int up = std::min(p_.max_disparity, m->x1 - (w + 1) / 2);
  if (up < low) return BmStatus::kBorder;
  const int step = p_.step;
  const double thr = p_.threshold;
  const int col0 = std::max(1, m->x1 - up - hx), col1 = std::min(W - 2, m->x1 - low + hx);
  if (col1 - col0 + 1 < w) return BmStatus::kSearchFailed;
  StripSums strip;
  strip.Build(ts_right, ty, h, col0, col1);
  const FixedPatch lpatch(ts_left, lx, ty, w, h);
  const double mean_l = static_cast<double>(sl) / n;

  std::vector<uint8_t> marked(up - low + 1, 0);
  const bool keep_costs = p_.uniqueness > 0.0;
  std::vector<double> costs(keep_costs ? up - low + 1 : 0, -1.0);  // evaluated costs (uniqueness test)
  double min_cost = 1.0;
  int best = -1;
  for (int d = low; d <= up; d += step) {
    const int x2 = m->x1 - d;
    if (!PatchInside(x2, m->y1, W, H)) continue;
    int64_t sr, srr;
    strip.Window(x2 - hx, w, &sr, &srr);
    double mean_r = static_cast<double>(sr) / n;
    if (mean_r == 0.0) mean_r = 1e-3;
    double corr = 0.0;
    // Mean-ratio guard of ESVO2's zncc_cost_fast: very different brightness -> no correlation.
    if (!(std::abs(mean_l - mean_r) / mean_l > 5.0 || std::abs(mean_l - mean_r) / mean_r > 5.0)) {
      corr = ZnccFromSums(n, sl, sll, sr, srr, lpatch.Cross(ts_right, x2 - hx, ty));
    }
    const double c = 0.5 * (1.0 - corr);
    if (keep_costs) costs[d - low] = c;
    if (c <= 1.035 * thr) {
      for (int i = d - low - step; i <= d - low + step; ++i) {
        if (i >= 0 && i < static_cast<int>(marked.size())) marked[i] = 1;
      }
    }
    if (c <= min_cost) {
      min_cost = c;
      best = d;
    }
  }
  if (best < 0 || !(min_cost < 1.03 * thr)) return BmStatus::kSearchFailed;
  if (step > 1) {
    for (int i = 0; i < static_cast<int>(marked.size()); ++i) {
      if (!marked[i]) continue;
      const int d = low + i;
      const int x2 = m->x1 - d;
      if (!PatchInside(x2, m->y1, W, H)) continue;
      int64_t sr, srr;
      strip.Window(x2 - hx, w, &sr, &srr);
      const double c =
          0.5 * (1.0 - ZnccFromSums(n, sl, sll, sr, srr, lpatch.Cross(ts_right, x2 - hx, ty)));
      if (keep_costs) costs[i] = c;
      if (c <= min_cost) {
        min_cost = c;
        best = d;
      }
    }
    if (!(min_cost < 1.02 * thr)) return BmStatus::kSearchFailed;
  }
  if (!(min_cost <= 1.02 * thr)) return BmStatus::kAboveThreshold;
  m->disparity = best;
  m->cost = min_cost;
  m->subpixel = 0.0;
  // Sub-pixel vertex of the exact costs around the minimum (c(d) = 0.5 (1 - ZNCC)).
  double c_nb[2] = {-1.0, -1.0};
  for (int k = 0; k < 2; ++k) {
    const int d = best + (k == 0 ? -1 : 1);
    const int x2 = m->x1 - d;
    if (d < low || d > up || !PatchInside(x2, m->y1, W, H) || x2 - hx < col0 || x2 + hx > col1) continue;
    int64_t sr, srr;
    strip.Window(x2 - hx, w, &sr, &srr);
    c_nb[k] = 0.5 * (1.0 - ZnccFromSums(n, sl, sll, sr, srr, lpatch.Cross(ts_right, x2 - hx, ty)));
    if (keep_costs) costs[d - low] = c_nb[k];
  }
  if (c_nb[0] >= 0.0 && c_nb[1] >= 0.0) {
    const double curv = c_nb[0] - 2.0 * min_cost + c_nb[1];
    if (curv > 1e-12) m->subpixel = std::clamp(0.5 * (c_nb[0] - c_nb[1]) / curv, -0.5, 0.5);
  }
  return Verify(ts_left, ts_right, *m, keep_costs ? costs.data() : nullptr, low, up, low, p_.max_disparity);
}

}  // namespace the_sean
