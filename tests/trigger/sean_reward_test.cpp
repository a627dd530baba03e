#include "the_sean/trigger/sean_reward.hpp"

#include <gtest/gtest.h>

namespace the_sean {
namespace {

SeanRewardOptions RawOptions() {
  SeanRewardOptions o;
  o.normalize = false;
  o.alpha = 3.0;
  o.lambda_e = 0.5;
  o.gamma_map = 0.9;
  o.gamma_track = 0.8;
  o.r_idle_map = 1.1;
  o.r_idle_track = 0.6;
  return o;
}

TickOutcome Init(int n_sgm, bool success) {
  TickOutcome o;
  o.initializing = true;
  o.mapped = true;
  o.n_sgm = n_sgm;
  o.init_success = success;
  return o;
}

TickOutcome Map(int n_bm) {
  TickOutcome o;
  o.mapped = true;
  o.n_bm = n_bm;
  return o;
}

TickOutcome Track(double i, bool lost = false) {
  TickOutcome o;
  o.tracked = true;
  o.i_track = i;
  o.track_ok = !lost;
  o.lost = lost;
  return o;
}

TEST(SeanReward, InitialisationReward) {
  SeanMapReward r(RawOptions());
  // R_init = N_SGM(t) - N_SGM(t_prev) if attempted, else -alpha
  EXPECT_DOUBLE_EQ(r.Compute(true, true, Init(100, false), 500), 100.0);
  EXPECT_DOUBLE_EQ(r.Compute(true, false, TickOutcome{}, 500), -3.0);
  EXPECT_DOUBLE_EQ(r.Compute(true, true, Init(150, false), 500), 50.0);
  EXPECT_DOUBLE_EQ(r.Compute(true, true, Init(120, true), 500), -30.0);
  // mapping after init: N_BM(t_last) unset (0) until the first valid mapping
  EXPECT_DOUBLE_EQ(r.Compute(false, false, TickOutcome{}, 1000), 0.0 - 0.5 * 1000 + 1.1);
  // lost -> a new initialisation phase starts from N_SGM = 0
  EXPECT_DOUBLE_EQ(r.Compute(true, true, Init(80, false), 500), 80.0);
}

TEST(SeanReward, MappingRewardOnceAndPerTick) {
  SeanRewardOptions o = RawOptions();
  SeanMapReward r(o);
  // R_map = N_BM(t) + lambda_e N_e(t) (ON); gamma N_BM(t_last) - lambda_e N_e + R_idle (OFF)
  EXPECT_DOUBLE_EQ(r.Compute(false, true, Map(200), 1000), 200 + 500.0);
  EXPECT_DOUBLE_EQ(r.Compute(false, false, TickOutcome{}, 800), 0.9 * 200 - 400 + 1.1);
  EXPECT_DOUBLE_EQ(r.Compute(false, false, TickOutcome{}, 800), 0.9 * 200 - 400 + 1.1);  // once: no further decay
  EXPECT_DOUBLE_EQ(r.Compute(false, true, Map(0), 600), 0 + 300.0);                      // invalid: t_last kept
  EXPECT_DOUBLE_EQ(r.Compute(false, false, TickOutcome{}, 0), 0.9 * 200 + 1.1);
  o.idle_decay = SeanIdleDecay::kPerTick;
  SeanMapReward p(o);
  p.Compute(false, true, Map(200), 1000);
  EXPECT_DOUBLE_EQ(p.Compute(false, false, TickOutcome{}, 0), 0.9 * 200 + 1.1);        // k = 1
  EXPECT_DOUBLE_EQ(p.Compute(false, false, TickOutcome{}, 0), 0.81 * 200 + 1.1);       // k = 2
  EXPECT_NEAR(p.Compute(false, true, Map(0), 0), 0.0, 1e-15);                         // invalid, k = 3
  EXPECT_NEAR(p.Compute(false, false, TickOutcome{}, 0), 0.9 * 0.9 * 0.9 * 0.9 * 200 + 1.1, 1e-12);  // k = 4
}

TEST(SeanReward, TrackingReward) {
  SeanRewardOptions o = RawOptions();
  o.lost_penalty = 2.0;
  SeanTrackReward r(o);
  // R_track = I_track + lambda_e N_e (ON); gamma I_track(t_last) - lambda_e N_e + R_idle (OFF)
  EXPECT_DOUBLE_EQ(r.Compute(true, Track(3.5), 100), 3.5 + 50);
  EXPECT_DOUBLE_EQ(r.Compute(false, TickOutcome{}, 40), 0.8 * 3.5 - 20 + 0.6);
  EXPECT_DOUBLE_EQ(r.Compute(true, Track(0.5, true), 10), 0.5 + 5 - 2.0);  // lost: penalty, t_last kept
  EXPECT_DOUBLE_EQ(r.Compute(false, TickOutcome{}, 0), 0.8 * 3.5 + 0.6);
  r.ResetLast();
  EXPECT_DOUBLE_EQ(r.Compute(false, TickOutcome{}, 0), 0.6);
}

TEST(SeanReward, OffRewardIsComputeOffWithoutSideEffects) {
  for (bool normalize : {false, true}) {
    for (SeanIdleDecay decay : {SeanIdleDecay::kOnce, SeanIdleDecay::kPerTick}) {
      SeanRewardOptions o = RawOptions();
      o.normalize = normalize;
      o.idle_decay = decay;
      SeanMapReward m(o), m2(o);
      SeanTrackReward tr(o), tr2(o);
      EXPECT_DOUBLE_EQ(m.OffReward(true, 500), -3.0);
      const int n_e[] = {1000, 700, 1300, 900, 400};
      const int n_bm[] = {200, 0, 150, 300, 0};
      for (int k = 0; k < 5; ++k) {
        // the counterfactual OFF equals what an OFF would have given at this tick
        const double off = m.OffReward(false, n_e[k]);
        SeanMapReward copy = m;
        EXPECT_DOUBLE_EQ(copy.Compute(false, false, TickOutcome{}, n_e[k]), off) << k;
        const double t_off = tr.OffReward(n_e[k]);
        SeanTrackReward t_copy = tr;
        EXPECT_DOUBLE_EQ(t_copy.Compute(false, TickOutcome{}, n_e[k]), t_off) << k;
        // and OffReward changes nothing: m and m2 (never asked) give the same rewards
        const bool on = (k % 2 == 0);
        EXPECT_DOUBLE_EQ(m.Compute(false, on, Map(n_bm[k]), n_e[k]), m2.Compute(false, on, Map(n_bm[k]), n_e[k]));
        EXPECT_DOUBLE_EQ(tr.Compute(on, Track(1.0 + k), n_e[k]), tr2.Compute(on, Track(1.0 + k), n_e[k]));
      }
    }
  }
}

TEST(SeanReward, RunningMeanIsBiasCorrected) {
  RunningMean m(0.1);
  EXPECT_TRUE(m.empty());
  EXPECT_EQ(m.Normalize(5.0), 0.0);
  m.Add(10.0);
  EXPECT_DOUBLE_EQ(m.mean(), 10.0);  // first observation maps to 1
  m.Add(20.0);
  EXPECT_NEAR(m.mean(), (0.9 * 10.0 + 20.0) / 1.9, 1e-12);
  for (int i = 0; i < 2000; ++i) m.Add(4.0);
  EXPECT_NEAR(m.mean(), 4.0, 1e-9);
}

TEST(SeanReward, RunningMeanWithRateZeroIsTheArithmeticMean) {
  RunningMean m(0.0);
  EXPECT_TRUE(m.empty());
  const double x[] = {10.0, 20.0, 4.0, 6.0};
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    m.Add(x[k]);
    sum += x[k];
    EXPECT_DOUBLE_EQ(m.mean(), sum / (k + 1)) << k;
  }
}

TEST(SeanReward, NeNormRateKeepsASlowRateChangeInTheOnReward) {
  // N_e doubles after 500 ticks and stays there (the camera got faster). With a 1 s EMA
  // (ne_norm_rate 0.01) the normalised N_e returns to ~1 within a few seconds; with the
  // arithmetic mean (0) it stays above 1, so the ON reward stays higher after the change.
  auto on_reward_at = [](double rate, int tick) {
    SeanRewardOptions o;
    o.ne_norm_rate = rate;
    SeanTrackReward tr(o);
    double r = 0.0;
    for (int k = 0; k <= tick; ++k) r = tr.Compute(true, Track(1.0), k < 500 ? 1000 : 2000);
    return r;
  };
  const double lambda = SeanRewardOptions{}.lambda_e;
  // reward = 1 (I_track / its mean) + lambda_e * N_e / mean(N_e)
  EXPECT_NEAR(on_reward_at(0.01, 999), 1.0 + lambda * 1.0, 0.01 * lambda);
  EXPECT_NEAR(on_reward_at(0.0, 999), 1.0 + lambda * 2000.0 / 1500.0, 1e-3 * lambda);
}

TEST(SeanReward, NormalisedRewardsAreScaleFree) {
  // Scaling every count by 1000 leaves the normalised rewards unchanged.
  SeanRewardOptions o;  // normalize = true, defaults
  SeanMapReward a(o), b(o);
  SeanTrackReward ta(o), tb(o);
  const int bm[] = {300, 0, 450, 0, 0, 250};
  const int ne[] = {2000, 1500, 3000, 800, 400, 2500};
  for (int k = 0; k < 6; ++k) {
    const bool on = bm[k] > 0;
    const double ra = a.Compute(false, on, Map(bm[k]), ne[k]);
    const double rb = b.Compute(false, on, Map(bm[k] * 1000), int64_t(ne[k]) * 1000);
    EXPECT_NEAR(ra, rb, 1e-12 * std::abs(ra)) << k;
    const double qa = ta.Compute(on, Track(0.01 * bm[k]), ne[k]);
    const double qb = tb.Compute(on, Track(10.0 * bm[k]), int64_t(ne[k]) * 1000);
    EXPECT_NEAR(qa, qb, 1e-12 * (1 + std::abs(qa))) << k;
  }
  // first ON with average activity: n_BM = 1, n_e = 1 -> 1 + lambda_e
  SeanMapReward c(o);
  EXPECT_DOUBLE_EQ(c.Compute(false, true, Map(777), 1234), 1.0 + o.lambda_e);
  // then OFF at the same activity: gamma * 1 - lambda_e + R_idle; the defaults make it indifferent
  EXPECT_NEAR(c.Compute(false, false, TickOutcome{}, 1234), o.gamma_map - o.lambda_e + o.r_idle_map, 1e-12);
  EXPECT_NEAR(o.gamma_map - o.lambda_e + o.r_idle_map, 1.0 + o.lambda_e, 1e-12);
}

}  // namespace
}  // namespace the_sean
