#pragma once
/// \file
/// Procedural, anti-aliased, tileable textures for the simulator.
///
/// A texture is a periodic N x N table (N = 2^size_log2) of linear albedo painted with random
/// rectangles ("Mondrian", sides log-uniform between a few edge widths and a quarter of the period,
/// so edges exist at every scale), each rectangle's coverage a Gaussian-blurred box (erf profile,
/// standard deviation sigma0 texels). A rectangle's log albedo is drawn around the mid grey with
/// a standard deviation that falls with its size, sigma(s) = log_contrast * (s / s_max)^contrast_exponent,
/// so that small features carry less contrast than large ones, as in natural images. It is stored as a mip pyramid of LOG intensity. Level k+1 is
/// level k blurred with a Gaussian of sigma sqrt(3) sigma0 (level-k texels) and subsampled by 2, so
/// every level has edges of sigma0 of its own texels (levels are stored as 16-bit log intensity over
/// the texture's range, a quantum of ~5e-5); the renderer picks the level from the pixel
/// footprint so that texels stay <= texel_px pixels and edges >= texel_px * sigma0 = edge_blur_px
/// pixels at every distance (not only at the nearest), and blends two levels (trilinear), so the
/// rendered log intensity is continuous in time.
///
/// Metric size: each textured plane maps metres to texels with its own texel size, chosen from the
/// plane's nearest viewing distance d_near and the finest pixel angle alpha_min of the cameras:
/// texel_m = texel_px * d_near * alpha_min (see scene.hpp, AssignTextureScales).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "the_sean/events/sim/huge_page_allocator.hpp"
#include "the_sean/events/sim/lanes.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

class ThreadPool;

struct TextureOptions {
  static constexpr bool kIsOptions = true;
  int size_log2 = 11;              ///< period N = 2^size_log2 texels
  double texel_px = 0.35;          ///< texel footprint at the nearest viewing distance [px] (anti-aliasing: <= 0.5)
  double edge_blur_px = 1.0;       ///< Gaussian sigma of every edge at the nearest distance [px] (>= 1)
  double min_feature_px = 10.0;    ///< smallest rectangle side at the nearest distance [px]
  double max_feature_frac = 0.25;  ///< largest rectangle side as a fraction of the period
  double coverage = 1.5;           ///< mean number of painted rectangles over a texel
  double min_albedo = 0.05;        ///< darkest rectangle (linear albedo, clamp)
  double max_albedo = 0.9;         ///< brightest rectangle (linear albedo, clamp)
  double log_contrast = 0.8;       ///< log-albedo standard deviation of the largest rectangles
  double contrast_exponent = 0.5;  ///< sigma(s) = log_contrast * (s / s_max)^contrast_exponent
  int count = 4;                   ///< textures in a scene's bank (planes pick one each)

  /// Texels per edge sigma at level 0.
  double SigmaTexels() const { return edge_blur_px / texel_px; }

  template <class V>
  void Visit(V& v) {
    v("size_log2", size_log2);
    v("texel_px", texel_px);
    v("edge_blur_px", edge_blur_px);
    v("min_feature_px", min_feature_px);
    v("max_feature_frac", max_feature_frac);
    v("coverage", coverage);
    v("min_albedo", min_albedo);
    v("max_albedo", max_albedo);
    v("log_contrast", log_contrast);
    v("contrast_exponent", contrast_exponent);
    v("count", count);
  }
  /// Rejects aliasing textures (texel_px > 0.5 or edge_blur_px < 1) and inconsistent sizes.
  void Check(const std::string& path) const;
};

/// Mip pyramid of log intensity over a periodic square domain.
class Texture {
 public:
  Texture() = default;

  /// Random-rectangle texture (deterministic in `seed`, independent of the thread count).
  static Texture Generate(const TextureOptions& options, uint64_t seed, ThreadPool* pool = nullptr);
  /// From a level-0 table of LINEAR intensity (size N*N, row-major, N = 2^size_log2, periodic) whose
  /// edges already have Gaussian blur `sigma_texels`; builds the pyramid as Generate does.
  static Texture FromLinear(std::vector<float> linear, int size_log2, double sigma_texels, ThreadPool* pool = nullptr);

  int size() const { return n_; }
  int size_log2() const { return log2n_; }
  int levels() const { return static_cast<int>(levels_.size()); }
  double sigma_texels() const { return sigma_; }
  /// Level-k table, (N >> k)^2 log intensities (as stored: 16-bit over the texture's range).
  std::vector<float> level(int k) const;
  /// Mean log intensity (the 1x1 top level).
  float mean_log() const { return mean_; }
  /// Log-intensity quantum of the 16-bit storage.
  float quantum() const { return step_; }

  /// Bilinear sample of level k at (u, v) in LEVEL-0 texel units (texel i covers [i, i+1)),
  /// periodic. Requires u, v >= 0.
  float SampleLevel(float u, float v, int k) const {
    const Level& l = lv_[static_cast<std::size_t>(k)];
    return Bilinear(l, u * l.scale, v * l.scale);
  }
  /// Sample at continuous level `lod` (clamped to [0, levels-1]): level k = floor(lod) alone for
  /// frac(lod) <= 1/4, level k+1 alone from 3/4, linearly blended in between. Continuous in lod (no
  /// popping as a surface recedes), one bilinear lookup for half of the lods; the texels of a
  /// level with weight > 1/5 stay below 0.55 texel_px-scaled pixels.
  float Sample(float u, float v, float lod) const {
    if (!(lod > 0.0f)) return Bilinear(lv_[0], u, v);
    if (lod >= top_) return mean_;
    int k = static_cast<int>(lod);
    const float f = lod - static_cast<float>(k);
    if (f >= 0.75f) ++k;
    const Level& a = lv_[static_cast<std::size_t>(k)];
    const float s0 = Bilinear(a, u * a.scale, v * a.scale);
    if (f <= 0.25f || f >= 0.75f) return s0;
    const Level& b = lv_[static_cast<std::size_t>(k) + 1];
    const float s1 = Bilinear(b, u * b.scale, v * b.scale);
    return s0 + 2.0f * (f - 0.25f) * (s1 - s0);
  }

  /// Prefetches (into L2) the texels that Sample(u, v, lod) reads (a hint: no effect on values).
  void Prefetch(float u, float v, float lod) const {
    if (!(lod > 0.0f)) return PrefetchLevel(lv_[0], u, v);
    if (lod >= top_) return;
    int k = static_cast<int>(lod);
    const float f = lod - static_cast<float>(k);
    if (f >= 0.75f) ++k;
    const Level& a = lv_[static_cast<std::size_t>(k)];
    PrefetchLevel(a, u * a.scale, v * a.scale);
    if (f <= 0.25f || f >= 0.75f) return;
    const Level& b = lv_[static_cast<std::size_t>(k) + 1];
    PrefetchLevel(b, u * b.scale, v * b.scale);
  }

  /// Per lane, the levels Sample(u, v, lod) reads: lod clamped to [0, levels-1], k = its floor, f its
  /// fraction; level k alone for f <= 1/4, k+1 alone from 3/4, blended in between.
  template <int N>
  struct alignas(sizeof(typename Lanes<N>::F)) LodSplit {  // explicit: see RenderTile's Group
    typename Lanes<N>::I above;  // -1 where the top level (mean) applies
    typename Lanes<N>::I k;
    typename Lanes<N>::F f;
    typename Lanes<N>::I first;  // level of the first lookup: k+1 where it is used alone, else k
    typename Lanes<N>::I mid;    // -1 where k and k+1 are blended
    bool any_mid;
  };
  template <int N>
  __attribute__((always_inline)) LodSplit<N> SplitLod(typename Lanes<N>::F lod) const {
    using F = typename Lanes<N>::F;
    using I = typename Lanes<N>::I;
    LodSplit<N> s;
    const F zero = {};
    const F lc = lod > zero ? lod : zero;
    s.above = lc >= top_;
    const F lcc = s.above ? zero : lc;
    s.k = __builtin_convertvector(lcc, I);
    s.f = lcc - __builtin_convertvector(s.k, F);
    s.first = s.f >= 0.75f ? s.k + 1 : s.k;
    s.mid = (s.f > 0.25f) & (s.f < 0.75f);
    s.any_mid = AnyLane(s.mid);
    return s;
  }

  /// Prefetches the texels that SampleN(u, v, lod) reads (the same levels, for every lane).
  template <int N>
  __attribute__((always_inline)) void PrefetchN(typename Lanes<N>::F u, typename Lanes<N>::F v,
                                                typename Lanes<N>::F lod) const {
    using I = typename Lanes<N>::I;
    const LodSplit<N> s = SplitLod<N>(lod);
    const I top = I{} + (static_cast<int32_t>(lv_.size()) - 1);
    // Per level: the corners the lookup reads (first and last texel of the 2 x 2 footprint), with
    // the index arithmetic in vectors when all lanes are on one level (the usual case).
    auto level = [&](I k) {
      k = k < top ? k : top;
      if (AllLanes(k == (I{} + k[0]))) {
        const Level& l = lv_[static_cast<std::size_t>(k[0])];
        const Footprint<N> f = FootprintN<N>(l, u, v);
        for (int j = 0; j < N; ++j) {
          __builtin_prefetch(l.data + f.i00[j], 0, 2);
          __builtin_prefetch(l.data + f.i00[j] + l.stride + 1, 0, 2);
        }
      } else {
        for (int j = 0; j < N; ++j) {
          const Level& l = lv_[static_cast<std::size_t>(k[j])];
          PrefetchLevel(l, u[j] * l.scale, v[j] * l.scale);
        }
      }
    };
    level(s.first);
    if (s.any_mid) level(s.k + 1);
  }
  void Prefetch4(v4f u, v4f v, v4f lod) const { PrefetchN<4>(u, v, lod); }

  /// Sample() of N points at once (bit-identical to N scalar calls).
  template <int N>
  __attribute__((always_inline)) typename Lanes<N>::F SampleN(typename Lanes<N>::F u, typename Lanes<N>::F v,
                                                              typename Lanes<N>::F lod) const {
    using F = typename Lanes<N>::F;
    using I = typename Lanes<N>::I;
    const LodSplit<N> s = SplitLod<N>(lod);
    // Each lane's first lookup is at the level it uses alone or first: k+1 for lanes with f >= 3/4
    // (k + 1 <= top there, as lod < top), k otherwise; a second lookup at k+1 only where some lane
    // blends. Per lane the same texels and the same arithmetic as Sample().
    const F s0 = BilinearN<N>(s.first, u, v);
    F out = s0;
    if (s.any_mid) {
      const I top = I{} + (static_cast<int32_t>(lv_.size()) - 1);
      const I k1 = s.k + 1 < top ? s.k + 1 : top;
      const F s1 = BilinearN<N>(k1, u, v);
      const F w = 2.0f * (s.f - 0.25f);
      out = s.mid ? s0 + w * (s1 - s0) : s0;
    }
    const F mean = F{} + mean_;
    return s.above ? mean : out;
  }
  v4f Sample4(v4f u, v4f v, v4f lod) const { return SampleN<4>(u, v, lod); }

  /// Mean |dL/du| per level-k texel along the u axis (a texture statistic for event-rate estimates).
  double MeanGradient(int k) const;

 private:
  // Storage of a level: (n + 1) x (n + 1) texels row-major, row and column n repeating row and
  // column 0 (the period). A bilinear footprint's right neighbour is then always the next texel
  // and its lower row always one stride on, wrap-around included: the two texels of a footprint
  // row are one 32-bit word, and the footprint is two words (values are unaffected).
  struct Level {
    const uint16_t* data;
    int n;        // texels per side
    int mask;     // n - 1
    float scale;  // level-0 texel units -> level texels
    int stride;   // n + 1
    int log2n;
    /// Offset of the upper left texel (x0, y0) = (xi - 1, yi - 1) mod n of the footprint whose
    /// shifted coordinates truncate to (xi, yi); the others are at + 1, + stride, + stride + 1.
    int Corner(int xi, int yi) const { return ((yi - 1) & mask) * stride + ((xi - 1) & mask); }
  };
  static std::size_t Offset(int n, int x, int y) { return static_cast<std::size_t>(y) * (n + 1) + x; }
  /// The word of texels i and i + 1 (little endian: texel i in the low half).
  static uint32_t Pair(const uint16_t* t, int32_t i) {
    uint32_t w;
    std::memcpy(&w, t + i, sizeof(w));
    return w;
  }
  /// (uu, vv) in level texels, >= 0; texel centres at i + 0.5.
  float Bilinear(const Level& l, float uu, float vv) const {
    uu += 0.5f;  // = uu - 0.5 + 1: positive, so truncation is floor
    vv += 0.5f;
    const int xi = static_cast<int>(uu), yi = static_cast<int>(vv);
    const float fx = uu - static_cast<float>(xi), fy = vv - static_cast<float>(yi);
    const int i = l.Corner(xi, yi);
    const uint16_t* t = l.data;
    const float a = t[i], b = t[i + 1], c = t[i + l.stride], d = t[i + l.stride + 1];
    const float top = a + fx * (b - a), bot = c + fx * (d - c);
    return lo_ + step_ * (top + fy * (bot - top));
  }
  void PrefetchLevel(const Level& l, float uu, float vv) const {
    uu += 0.5f;
    vv += 0.5f;
    const int xi = static_cast<int>(uu), yi = static_cast<int>(vv);
    const int i = l.Corner(xi, yi);
    __builtin_prefetch(l.data + i, 0, 2);
    __builtin_prefetch(l.data + i + l.stride + 1, 0, 2);
  }
  /// Per lane the words Pair(t, i[j]) (texels i and i + 1).
  template <int N>
  static __attribute__((always_inline)) typename Lanes<N>::I GatherPairs(const uint16_t* t, typename Lanes<N>::I i) {
    using I = typename Lanes<N>::I;
    I w;
    for (int j = 0; j < N; ++j) w[j] = static_cast<int32_t>(Pair(t, i[j]));
    return w;
  }
  /// Bilinear footprint of N points on level l (what Bilinear computes per point): the offset of
  /// the upper left texel (the others at + 1, + stride, + stride + 1) and the fractions.
  template <int N>
  struct alignas(sizeof(typename Lanes<N>::F)) Footprint {  // explicit: see RenderTile's Group
    typename Lanes<N>::I i00;
    typename Lanes<N>::F fx, fy;
  };
  template <int N>
  __attribute__((always_inline)) Footprint<N> FootprintN(const Level& l, typename Lanes<N>::F u,
                                                         typename Lanes<N>::F v) const {
    using F = typename Lanes<N>::F;
    using I = typename Lanes<N>::I;
    Footprint<N> f;
    F uu = u * l.scale, vv = v * l.scale;
    uu += 0.5f;
    vv += 0.5f;
    const I xi = __builtin_convertvector(uu, I), yi = __builtin_convertvector(vv, I);
    f.fx = uu - __builtin_convertvector(xi, F);
    f.fy = vv - __builtin_convertvector(yi, F);
    const I y0 = (yi - 1) & l.mask;
    f.i00 = ((y0 << l.log2n) + y0) + ((xi - 1) & l.mask);  // Level::Corner, y0 * stride by shift and add
    return f;
  }
  template <int N>
  __attribute__((always_inline)) typename Lanes<N>::F BilinearN(typename Lanes<N>::I k, typename Lanes<N>::F u,
                                                                typename Lanes<N>::F v) const {
    using F = typename Lanes<N>::F;
    using I = typename Lanes<N>::I;
    if (AllLanes(k == (I{} + k[0]))) return BilinearLevelN<N>(lv_[static_cast<std::size_t>(k[0])], u, v);
    int k0 = k[0], k1 = k[0];
    for (int j = 1; j < N; ++j) {
      k0 = std::min<int>(k0, k[j]);
      k1 = std::max<int>(k1, k[j]);
    }
    if (k1 == k0 + 1) {  // two adjacent levels (a surface at the lod boundary): both, per lane its own
      const F s0 = BilinearLevelN<N>(lv_[static_cast<std::size_t>(k0)], u, v);
      const F s1 = BilinearLevelN<N>(lv_[static_cast<std::size_t>(k1)], u, v);
      return k == (I{} + k0) ? s0 : s1;
    }
    F out;  // lanes on further apart levels: one by one
    for (int j = 0; j < N; ++j) {
      const Level& l = lv_[static_cast<std::size_t>(k[j])];
      out[j] = Bilinear(l, u[j] * l.scale, v[j] * l.scale);
    }
    return out;
  }
  /// Bilinear() of N points on one level.
  template <int N>
  __attribute__((always_inline)) typename Lanes<N>::F BilinearLevelN(const Level& l, typename Lanes<N>::F u,
                                                                     typename Lanes<N>::F v) const {
    using F = typename Lanes<N>::F;
    using I = typename Lanes<N>::I;
    const Footprint<N> f = FootprintN<N>(l, u, v);
    // Two words per lane, gathered as integer vectors (no float stores reloaded as a vector: no
    // store-forwarding stall): (a, b) from the upper row, (c, d) from the lower one.
    const I w0 = GatherPairs<N>(l.data, f.i00), w1 = GatherPairs<N>(l.data + l.stride, f.i00);
    const I lo16 = I{} + 0xFFFF;
    const F a = __builtin_convertvector(w0 & lo16, F), b = __builtin_convertvector((w0 >> 16) & lo16, F);
    const F c = __builtin_convertvector(w1 & lo16, F), d = __builtin_convertvector((w1 >> 16) & lo16, F);
    const F top = a + f.fx * (b - a), bot = c + f.fx * (d - c);
    return lo_ + step_ * (top + f.fy * (bot - top));
  }
  void BuildPyramid(std::vector<float> linear, ThreadPool* pool);
  void Index();

  int n_ = 0, log2n_ = 0;
  double sigma_ = 0.0;
  std::vector<std::vector<uint16_t, HugePageAllocator<uint16_t>>> levels_;  // log intensity = lo_ + step_ * q
  float lo_ = 0.0f, step_ = 1.0f;
  std::vector<Level> lv_;
  float top_ = 0.0f, mean_ = 0.0f;

 public:
  Texture(const Texture& o)
      : n_(o.n_), log2n_(o.log2n_), sigma_(o.sigma_), levels_(o.levels_), lo_(o.lo_), step_(o.step_) {
    Index();
  }
  Texture(Texture&& o) noexcept
      : n_(o.n_), log2n_(o.log2n_), sigma_(o.sigma_), levels_(std::move(o.levels_)), lo_(o.lo_), step_(o.step_) {
    Index();
  }
  Texture& operator=(Texture o) {
    n_ = o.n_;
    log2n_ = o.log2n_;
    sigma_ = o.sigma_;
    levels_ = std::move(o.levels_);
    lo_ = o.lo_;
    step_ = o.step_;
    Index();
    return *this;
  }
};

}  // namespace the_sean
