#include "the_sean/events/sim/texture.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "events/sim_test_util.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/thread_pool.hpp"

namespace the_sean {
namespace {

TEST(TextureOptions, CheckRejectsAliasingTextures) {
  TextureOptions o;
  EXPECT_NO_THROW(CheckOptions(o, "texture"));
  TextureOptions coarse = o;
  coarse.texel_px = 0.6;  // texels larger than half a pixel at the nearest distance
  EXPECT_THROW(CheckOptions(coarse, "texture"), ConfigError);
  TextureOptions sharp = o;
  sharp.edge_blur_px = 0.8;  // edges sharper than one pixel at the nearest distance
  EXPECT_THROW(CheckOptions(sharp, "texture"), ConfigError);
  try {
    CheckOptions(coarse, "texture");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("texture.texel_px"), std::string::npos) << e.what();
  }
}

// Width between the 16% and 84% points of a rising edge profile (= 2 sigma for a Gaussian edge).
double EdgeWidth(const std::vector<float>& row, double lo, double hi) {
  auto cross = [&](double level) {
    for (std::size_t i = 0; i + 1 < row.size(); ++i) {
      const double a = std::exp(row[i]), b = std::exp(row[i + 1]);
      if (a <= level && b > level) return i + (level - a) / (b - a);
    }
    return -1.0;
  };
  const double x16 = cross(lo + 0.16 * (hi - lo)), x84 = cross(lo + 0.84 * (hi - lo));
  return x84 - x16;
}

TEST(Texture, EveryMipLevelKeepsTheEdgeBlurInItsOwnTexels) {
  // A vertical bar with Gaussian edges of sigma0 = 3 texels: each level must show edges of sigma0
  // of its own texels (the renderer's anti-aliasing at every distance relies on it).
  const int log2n = 9, n = 1 << log2n;
  const double sigma0 = 3.0;
  const Texture t = testing::AnalyticTexture(log2n, 1.0, sigma0, [&](double u, double) {
    const double a = 0.5 * (std::erf((u - 0.25 * n) / (std::sqrt(2.0) * sigma0)) -
                            std::erf((u - 0.75 * n) / (std::sqrt(2.0) * sigma0)));
    return std::log(0.1 + 0.8 * a);
  });
  ASSERT_EQ(t.levels(), log2n + 1);
  for (int k = 0; k <= 4; ++k) {  // beyond, the bar (n/2 wide) is narrower than 6 sigma of the level
    const int nk = n >> k;
    const std::vector<float> lk = t.level(k);
    std::vector<float> row(lk.begin(), lk.begin() + nk / 2);  // first half: rising edge at n/4
    const double w = EdgeWidth(row, 0.1, 0.9);
    EXPECT_NEAR(w, 2.0 * sigma0, 0.15 * 2.0 * sigma0) << "level " << k;
  }
  // The top level is the mean intensity (log of the mean of the linear values).
  EXPECT_NEAR(std::exp(t.mean_log()), 0.1 + 0.8 * 0.5, 1e-3);
}

TEST(Texture, GenerationIsDeterministicAndThreadCountIndependent) {
  TextureOptions o;
  o.size_log2 = 8;
  o.max_feature_frac = 0.25;
  ThreadPool pool(2);
  const Texture a = Texture::Generate(o, 42);
  const Texture b = Texture::Generate(o, 42, &pool);
  const Texture c = Texture::Generate(o, 43);
  ASSERT_EQ(a.levels(), b.levels());
  for (int k = 0; k < a.levels(); ++k) EXPECT_EQ(a.level(k), b.level(k)) << "level " << k;
  EXPECT_NE(a.level(0), c.level(0));
  // Edges at several scales: the texture has structure at level 0 and still at level 4.
  EXPECT_GT(a.MeanGradient(0), 0.0);
  EXPECT_GT(a.MeanGradient(4), 0.0);
}

TEST(Texture, TrilinearSampleIsContinuousInPositionAndLevel) {
  TextureOptions o;
  o.size_log2 = 8;
  const Texture t = Texture::Generate(o, 5);
  // Steps of 1/64 texel or 1/64 level change the sample by a bounded amount (no popping).
  double worst_pos = 0.0, worst_lod = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const float u = 3.0f + 0.031f * i, v = 100.0f + 0.017f * i, lod = 0.001f * i;
    worst_pos = std::max(worst_pos, static_cast<double>(std::abs(t.Sample(u + 1.0f / 64, v, lod) - t.Sample(u, v, lod))));
    worst_lod = std::max(worst_lod, static_cast<double>(std::abs(t.Sample(u, v, lod + 1.0f / 64) - t.Sample(u, v, lod))));
  }
  EXPECT_LT(worst_pos, 0.05);
  EXPECT_LT(worst_lod, 0.05);
  // Periodic.
  EXPECT_NEAR(t.SampleLevel(10.3f, 20.7f, 0), t.SampleLevel(10.3f + t.size(), 20.7f + 2 * t.size(), 0), 1e-5);
}

TEST(Texture, SamplesAreBilinearInterpolationsOfTheLevelTablesAndSample4MatchesSample) {
  // The levels are stored with a repeated row and column (the period); level(k) is the plain
  // n x n table. Bilinear interpolation of level(k) at texel centres i + 0.5 (periodic) must give
  // SampleLevel, also on the seam (footprints on the last and the first row or column), and
  // Sample4 four scalar Samples bit for bit, at every level including the 1 x 1 and 2 x 2 ones.
  TextureOptions o;
  o.size_log2 = 6;
  o.min_feature_px = 2.0;
  o.edge_blur_px = 1.0;
  o.texel_px = 0.5;
  const Texture t = Texture::Generate(o, 11);
  uint64_t h = 7;
  auto uni = [&](float a, float b) {
    h = h * 6364136223846793005ULL + 1442695040888963407ULL;
    return a + (b - a) * static_cast<float>((h >> 40) * (1.0 / 16777216.0));
  };
  for (int k = 0; k < t.levels(); ++k) {
    const std::vector<float> lk = t.level(k);
    const int n = t.size() >> k;
    double worst = 0.0;
    for (int i = 0; i < 304; ++i) {
      float u = uni(0.0f, 3.0f * t.size()), v = uni(0.0f, 3.0f * t.size());
      if (i >= 300) {  // footprints across the seam: x0 = n - 1 and/or y0 = n - 1, x1 and/or y1 = 0
        const float seam = static_cast<float>(std::ldexp(n - 0.25, k));
        u = (i & 1) != 0 ? seam : u;
        v = (i & 2) != 0 ? seam : v;
      }
      const double uu = u * std::ldexp(1.0, -k) - 0.5, vv = v * std::ldexp(1.0, -k) - 0.5;
      const int x0 = static_cast<int>(std::floor(uu)), y0 = static_cast<int>(std::floor(vv));
      const double fx = uu - x0, fy = vv - y0;
      auto at = [&](int x, int y) { return lk[static_cast<std::size_t>(((y % n) + n) % n) * n + ((x % n) + n) % n]; };
      const double ref = (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x0 + 1, y0)) + fy * ((1 - fx) * at(x0, y0 + 1) + fx * at(x0 + 1, y0 + 1));
      worst = std::max(worst, std::abs(ref - t.SampleLevel(u, v, k)));
    }
    EXPECT_LT(worst, 1e-4) << "level " << k;
  }
  for (int i = 0; i < 500; ++i) {
    const v4f u = {uni(0, 500), uni(0, 500), uni(0, 500), uni(0, 500)};
    const v4f v = {uni(0, 500), uni(0, 500), uni(0, 500), uni(0, 500)};
    const float l0 = uni(-1.0f, 8.0f);
    // Same lod, independent lods, and lods around an integer (lanes on levels k and k+1 that
    // use level k+1 alone or blend, e.g. {2.8, 3.1, 2.9, 3.2}).
    const float c = std::floor(uni(0.0f, 7.0f));
    const v4f lod = i % 3 == 0   ? v4f{l0, l0, l0, l0}
                    : i % 3 == 1 ? v4f{uni(-1, 8), uni(-1, 8), uni(-1, 8), uni(-1, 8)}
                                 : v4f{c + uni(-0.35f, 0.3f), c + uni(-0.35f, 0.3f), c + uni(-0.35f, 0.3f), c + uni(-0.35f, 0.3f)};
    t.Prefetch4(u, v, lod);  // a hint only
    const v4f s = t.Sample4(u, v, lod);
    for (int j = 0; j < 4; ++j) {
      const float r = t.Sample(u[j], v[j], lod[j]);
      EXPECT_EQ(std::memcmp(&r, &s[j], 4), 0) << i << " " << j;
      t.Prefetch(u[j], v[j], lod[j]);  // a hint only: must not fault anywhere in range
    }
  }
}

}  // namespace
}  // namespace the_sean
