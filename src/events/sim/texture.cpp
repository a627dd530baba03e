#include "the_sean/events/sim/texture.hpp"

#include <algorithm>
#include <cmath>

#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {

void TextureOptions::Check(const std::string& path) const {
  TSB_CHECK_RANGE(path, size_log2, 4, 13);
  // Anti-aliasing rule (conventions.md C.3): texel footprint <= 0.5 px and edge blur >= 1 px at
  // the nearest viewing distance; the mip levels keep both true at every farther distance.
  TSB_CHECK_GT(path, texel_px, 0.0);
  TSB_CHECK_LE(path, texel_px, 0.5);
  TSB_CHECK_GE(path, edge_blur_px, 1.0);
  TSB_CHECK_GE(path, min_feature_px, 2.0 * edge_blur_px);
  TSB_CHECK_GT(path, max_feature_frac, 0.0);
  TSB_CHECK_LE(path, max_feature_frac, 0.5);
  TSB_CHECK_RANGE(path, coverage, 0.5, 20.0);
  TSB_CHECK_GT(path, min_albedo, 0.0);
  TSB_CHECK_LE(path, max_albedo, 1.0);
  TSB_CHECK_OPTION(max_albedo > min_albedo, path, max_albedo, "> min_albedo");
  TSB_CHECK_RANGE(path, log_contrast, 0.0, 5.0);
  TSB_CHECK_RANGE(path, contrast_exponent, 0.0, 3.0);
  TSB_CHECK_RANGE(path, count, 1, 16);
  const double n = std::ldexp(1.0, size_log2);
  const double min_texels = min_feature_px / texel_px;
  TSB_CHECK_OPTION(max_feature_frac * n > min_texels, path, max_feature_frac,
                   "large enough that the largest feature exceeds the smallest (min_feature_px / texel_px texels)");
  // The blur kernel (radius 4 sigma) must fit in the period.
  TSB_CHECK_OPTION(8.0 * SigmaTexels() < n, path, edge_blur_px, "such that 8 edge sigmas fit in the texture period");
}

namespace {

struct PaintRect {
  int u_start = 0, v_start = 0;  // first texel of the profile (may be negative; wrapped)
  std::vector<float> su, sv;     // coverage profiles along u and v
  float albedo = 0.5f;
};

// Coverage of [lo, lo + w] by a Gaussian-blurred box at texel centers i + 0.5, i >= start.
std::vector<float> BoxProfile(double lo, double w, double sigma, int start, int len) {
  std::vector<float> p(static_cast<std::size_t>(len));
  const double k = 1.0 / (std::sqrt(2.0) * sigma);
  for (int i = 0; i < len; ++i) {
    const double x = start + i + 0.5;
    p[i] = static_cast<float>(0.5 * (std::erf((x - lo) * k) - std::erf((x - lo - w) * k)));
  }
  return p;
}

void Run(ThreadPool* pool, std::size_t n, const std::function<void(std::size_t)>& fn) {
  if (pool != nullptr) {
    pool->ParallelFor(n, fn);
  } else {
    for (std::size_t i = 0; i < n; ++i) fn(i);
  }
}

// Periodic Gaussian blur of an n x n image with sigma (texels) and 2x subsampling: output texel
// x (covering input [2x, 2x+2)) = sum_j g(j + 0.5 - (2x + 1)) in(j) over j in (2x - R, 2x + 1 + R].
std::vector<float> BlurDown(const std::vector<float>& in, int n, double sigma, ThreadPool* pool) {
  const int m = n / 2;
  const int r = std::max(1, static_cast<int>(std::ceil(3.5 * sigma)));
  const int taps = 2 * r;
  std::vector<float> w(static_cast<std::size_t>(taps));
  double sum = 0.0;
  std::vector<double> wd(static_cast<std::size_t>(taps));
  for (int j = 0; j < taps; ++j) {
    const double off = j - r + 0.5;  // input texel (2x - r + 1 + j) centre minus output centre (2x + 1)
    wd[static_cast<std::size_t>(j)] = std::exp(-0.5 * off * off / (sigma * sigma));
    sum += wd[static_cast<std::size_t>(j)];
  }
  for (int j = 0; j < taps; ++j) w[static_cast<std::size_t>(j)] = static_cast<float>(wd[static_cast<std::size_t>(j)] / sum);
  const int mask = n - 1;
  const float* wp = w.data();
  // Horizontal pass on periodically padded rows: n rows x m columns.
  std::vector<float> tmp(static_cast<std::size_t>(m) * n);
  Run(pool, static_cast<std::size_t>(n), [&](std::size_t y) {
    std::vector<float> pad(static_cast<std::size_t>(n + 2 * taps));
    const float* row = in.data() + y * static_cast<std::size_t>(n);
    for (int i = 0; i < n + 2 * taps; ++i) pad[static_cast<std::size_t>(i)] = row[(i - taps) & mask];
    float* out = tmp.data() + y * static_cast<std::size_t>(m);
    for (int x = 0; x < m; ++x) {
      const float* src = pad.data() + (2 * x - r + 1 + taps);
      float acc = 0.0f;
      for (int j = 0; j < taps; ++j) acc += wp[j] * src[j];
      out[x] = acc;
    }
  });
  // Vertical pass: output row y sums input rows 2y - r + 1 .. 2y + r (periodic).
  std::vector<float> out(static_cast<std::size_t>(m) * m);
  Run(pool, static_cast<std::size_t>(m), [&](std::size_t y) {
    float* o = out.data() + y * static_cast<std::size_t>(m);
    std::fill(o, o + m, 0.0f);
    const int j0 = 2 * static_cast<int>(y) - r + 1;
    for (int j = 0; j < taps; ++j) {
      const float wj = wp[j];
      const float* src = tmp.data() + static_cast<std::size_t>((j0 + j) & mask) * m;
      for (int x = 0; x < m; ++x) o[x] += wj * src[x];
    }
  });
  return out;
}

}  // namespace

Texture Texture::Generate(const TextureOptions& o, uint64_t seed, ThreadPool* pool) {
  CheckOptions(o, "texture");
  const int n = 1 << o.size_log2;
  const double sigma = o.SigmaTexels();
  const double smin = o.min_feature_px / o.texel_px;
  const double smax = o.max_feature_frac * n;
  const double mean_side = (smax - smin) / std::log(smax / smin);  // E[s], s log-uniform
  const int num = std::max(1, static_cast<int>(std::lround(o.coverage * n * static_cast<double>(n) / (mean_side * mean_side))));
  Rng rng(seed);
  const double la = std::log(o.min_albedo), lb = std::log(o.max_albedo), lm = 0.5 * (la + lb);
  auto albedo = [&](double side) {
    const double sd = o.log_contrast * std::pow(side / smax, o.contrast_exponent);
    return static_cast<float>(std::exp(std::clamp(lm + sd * rng.Normal(), la, lb)));
  };
  const float base = albedo(smax);
  const int margin = static_cast<int>(std::ceil(4.0 * sigma));
  std::vector<PaintRect> rects(static_cast<std::size_t>(num));
  for (auto& r : rects) {
    const double w = std::exp(rng.Uniform(std::log(smin), std::log(smax)));
    const double h = std::exp(rng.Uniform(std::log(smin), std::log(smax)));
    const double u0 = rng.Uniform(0.0, n), v0 = rng.Uniform(0.0, n);
    r.albedo = albedo(std::sqrt(w * h));
    r.u_start = static_cast<int>(std::floor(u0)) - margin;
    r.v_start = static_cast<int>(std::floor(v0)) - margin;
    const int lu = std::min(n, static_cast<int>(std::ceil(w)) + 2 * margin + 2);
    const int lv = std::min(n, static_cast<int>(std::ceil(h)) + 2 * margin + 2);
    r.su = BoxProfile(u0, w, sigma, r.u_start, lu);
    r.sv = BoxProfile(v0, h, sigma, r.v_start, lv);
  }
  // Painter's algorithm in linear albedo, row-parallel (each row applies all rectangles in order).
  std::vector<float> img(static_cast<std::size_t>(n) * n, base);
  const int mask = n - 1;
  Run(pool, static_cast<std::size_t>(n), [&](std::size_t yy) {
    const int y = static_cast<int>(yy);
    float* row = img.data() + yy * n;
    for (const auto& r : rects) {
      const int dv = (y - r.v_start) & mask;
      if (dv >= static_cast<int>(r.sv.size())) continue;
      const float av = r.sv[dv];
      if (av < 1e-7f) continue;
      const int len = static_cast<int>(r.su.size());
      for (int i = 0; i < len; ++i) {
        const float a = av * r.su[i];
        float& px = row[(r.u_start + i) & mask];
        px += a * (r.albedo - px);
      }
    }
  });
  Texture t;
  t.n_ = n;
  t.log2n_ = o.size_log2;
  t.sigma_ = sigma;
  t.BuildPyramid(std::move(img), pool);
  return t;
}

Texture Texture::FromLinear(std::vector<float> linear, int size_log2, double sigma_texels, ThreadPool* pool) {
  const int n = 1 << size_log2;
  TSB_ENSURE(linear.size() == static_cast<std::size_t>(n) * n, ConfigError,
             "texture table has {} values, expected {} x {}", linear.size(), n, n);
  TSB_ENSURE(sigma_texels > 0.0, ConfigError, "texture edge sigma must be > 0, got {}", sigma_texels);
  for (float v : linear) TSB_ENSURE(v > 0.0f, ConfigError, "texture intensities must be > 0 (log is taken)");
  Texture t;
  t.n_ = n;
  t.log2n_ = size_log2;
  t.sigma_ = sigma_texels;
  t.BuildPyramid(std::move(linear), pool);
  return t;
}

void Texture::Index() {
  lv_.clear();
  for (std::size_t k = 0; k < levels_.size(); ++k) {
    const int nk = n_ >> k;
    lv_.push_back(Level{levels_[k].data(), nk, nk - 1, static_cast<float>(std::ldexp(1.0, -static_cast<int>(k))), nk + 1,
                        log2n_ - static_cast<int>(k)});
  }
  top_ = static_cast<float>(levels_.size()) - 1.0f;
  mean_ = levels_.empty() ? 0.0f : lo_ + step_ * static_cast<float>(levels_.back()[0]);
}

std::vector<float> Texture::level(int k) const {
  const auto& q = levels_[static_cast<std::size_t>(k)];
  const int nk = n_ >> k;
  std::vector<float> out(static_cast<std::size_t>(nk) * nk);
  for (int y = 0; y < nk; ++y) {
    for (int x = 0; x < nk; ++x) out[static_cast<std::size_t>(y) * nk + x] = lo_ + step_ * static_cast<float>(q[Offset(nk, x, y)]);
  }
  return out;
}

void Texture::BuildPyramid(std::vector<float> linear, ThreadPool* pool) {
  levels_.clear();
  std::vector<std::vector<float>> logs;
  int n = n_;
  // sigma_{k+1} (level-k texels) = 2 sigma0 = sqrt(sigma0^2 + s_add^2)  ->  s_add = sqrt(3) sigma0.
  const double s_add = std::sqrt(3.0) * sigma_;
  for (int k = 0;; ++k) {
    std::vector<float> lg(linear.size());
    for (std::size_t i = 0; i < linear.size(); ++i) lg[i] = std::log(linear[i]);
    logs.push_back(std::move(lg));
    if (n == 1) break;
    linear = BlurDown(linear, n, s_add, pool);
    n /= 2;
  }
  // 16-bit storage over the range of level 0 (blurring never leaves it).
  float lo = logs[0][0], hi = logs[0][0];
  for (const auto& l : logs) {
    for (float v : l) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  lo_ = lo;
  step_ = hi > lo ? (hi - lo) / 65535.0f : 1.0f;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const auto& l = logs[k];
    const int nk = n_ >> static_cast<int>(k);
    // + 1 texel: the 32-bit word of the last padded texel stays inside the table.
    std::vector<uint16_t, HugePageAllocator<uint16_t>> q(static_cast<std::size_t>(nk + 1) * (nk + 1) + 1);
    for (int y = 0; y <= nk; ++y) {
      for (int x = 0; x <= nk; ++x) {  // row and column nk repeat row and column 0
        const float v = l[static_cast<std::size_t>(y & (nk - 1)) * nk + (x & (nk - 1))];
        q[Offset(nk, x, y)] = static_cast<uint16_t>(std::clamp(std::lround((v - lo_) / step_), 0L, 65535L));
      }
    }
    levels_.push_back(std::move(q));
  }
  Index();
}

double Texture::MeanGradient(int k) const {
  const int nk = n_ >> k;
  if (nk < 2) return 0.0;
  const std::vector<float> t = level(k);
  double acc = 0.0;
  for (int y = 0; y < nk; ++y) {
    for (int x = 0; x < nk; ++x) acc += std::abs(t[y * nk + ((x + 1) & (nk - 1))] - t[y * nk + x]);
  }
  return acc / (static_cast<double>(nk) * nk);
}

}  // namespace the_sean
