#include "the_sean/representation/adaptive_accumulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "representation/identity_maps.hpp"

namespace the_sean {
namespace {

using testing::IdentityMaps;

/// A(k) after k events at constant spacing dt, from A(0) = 0 (beta = 1 / (1 + A dt)).
double Activity(int k, double dt) {
  double a = 0.0;
  for (int i = 0; i < k; ++i) a = a / (1.0 + a * (i == 0 ? 0.0 : dt)) + 1.0;
  return a;
}

/// Events accumulated newest-first by a cell with `n` events at spacing dt (the convergence
/// rule of esvo.md 5.1, evaluated from the closed-form recurrence above).
int ExpectedAccumulated(int n, double dt, int every, double conv) {
  const double a_final = Activity(n, dt);
  double prev_check = 0.0;
  for (int k = every; k <= n; k += every) {
    const double a = Activity(k, dt);
    if (prev_check != 0.0 && std::abs(a - a_final) < conv) return k;
    prev_check = a;
  }
  return n;
}

TEST(AdaptiveAccumulation, SteadyRateConvergesToFixedPoint) {
  // The activity of a steady stream tends to the fixed point 1/2 + sqrt(1/4 + 1/dt) ~ sqrt(rate).
  const double dt = 1e-4;
  EXPECT_NEAR(Activity(20000, dt), 0.5 + std::sqrt(0.25 + 1.0 / dt), 1e-6);
}

TEST(AdaptiveAccumulation, AccumulatesUntilConvergencePerCell) {
  const int W = 80, H = 60;
  RectificationMaps maps = IdentityMaps(W, H);
  AdaptiveAccumulationOptions o;
  o.cells_x = 2;
  o.cells_y = 1;
  AdaptiveAccumulator aa(o, maps);
  // Cell 0 (x < 40): 200 kHz; cell 1 (x >= 40): 2 kHz; over 10 ms. Each event on its own pixel.
  // The activity of a steady cell approaches A* ~ 1/sqrt(dt) after ~3 A* events (A ~ A* tanh(k/A*)),
  // so the busy cell converges after ~1300 of its 2000 events and the quiet one never does.
  EventArray ev;
  const int64_t t0 = 2'000'000'000;
  const int64_t dt_fast = 5'000, dt_slow = 500'000;
  const int n_fast_all = 2000;
  std::vector<std::pair<int64_t, int>> stream;
  for (int i = 0; i < n_fast_all; ++i) stream.push_back({t0 + i * dt_fast, 0});
  for (int i = 0; i < 20; ++i) stream.push_back({t0 + i * dt_slow + 1, 1});
  std::sort(stream.begin(), stream.end());
  int k0 = 0, k1 = 0;
  for (const auto& [t, cell] : stream) {
    if (cell == 0) {
      ev.push_back(static_cast<uint16_t>(k0 % 40), static_cast<uint16_t>(k0 / 40), t, 1);
      ++k0;
    } else {
      ev.push_back(static_cast<uint16_t>(40 + k1 % 40), static_cast<uint16_t>(30 + k1 / 40), t, 0);
      ++k1;
    }
  }
  // One extra event after the render time must be ignored.
  const int64_t t_render = t0 + 10'000'000;
  ev.push_back(5, 50, t_render + 10, 1);

  AdaptiveAccumulationFrame f;
  aa.Render(ev, 0, ev.size(), t_render, &f);
  EXPECT_EQ(f.t_ns, t_render);
  const int n_fast = ExpectedAccumulated(n_fast_all, dt_fast * 1e-9, 10, 0.95);
  const int n_slow = ExpectedAccumulated(20, dt_slow * 1e-9, 10, 0.95);
  EXPECT_LT(n_fast, 1800);  // the busy cell stops early
  EXPECT_GT(n_fast, 1000);
  EXPECT_EQ(f.accumulated, n_fast + n_slow);
  // The newest n_fast events of cell 0 are in the count map, the older ones are not.
  int count0 = 0, count1 = 0;
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const int c = f.count_raw.at<uint8_t>(y, x);
      EXPECT_LE(c, 1);
      (x < 40 ? count0 : count1) += c;
      // Identity rectification: the binary map is 255 exactly at accumulated pixels.
      EXPECT_EQ(f.binary_rect.at<uint8_t>(y, x), c > 0 ? 255 : 0);
    }
  }
  EXPECT_EQ(count0, n_fast);
  EXPECT_EQ(count1, n_slow);
  for (int k = 0; k < n_fast_all; ++k) {
    EXPECT_EQ(f.count_raw.at<uint8_t>(k / 40, k % 40), k >= n_fast_all - n_fast ? 1 : 0) << k;
  }
  EXPECT_EQ(f.count_raw.at<uint8_t>(50, 5), 0);
  // Time windows: the busy cell's accumulation spans a shorter time than the quiet one's.
  EXPECT_LT((n_fast - 1) * dt_fast, (n_slow - 1) * dt_slow);
}

TEST(AdaptiveAccumulation, CountsRepeatedPixels) {
  RectificationMaps maps = IdentityMaps(16, 12);
  AdaptiveAccumulationOptions o;
  o.cells_x = 1;
  o.cells_y = 1;
  AdaptiveAccumulator aa(o, maps);
  EventArray ev;
  for (int i = 0; i < 7; ++i) ev.push_back(3, 4, 1000 + i, 1);  // fewer than one check period
  AdaptiveAccumulationFrame f;
  aa.Render(ev, 0, ev.size(), 2000, &f);
  EXPECT_EQ(f.accumulated, 7);
  EXPECT_EQ(f.count_raw.at<uint8_t>(4, 3), 7);
  EXPECT_EQ(aa.CellOf(15, 11), 0);
}

}  // namespace
}  // namespace the_sean
