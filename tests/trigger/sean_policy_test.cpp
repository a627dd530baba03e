#include "the_sean/trigger/sean_policy.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sean_test_utils.hpp"

namespace the_sean {
namespace {

using testing::ToyRateStream;

/// Drives a policy over a toy stream with a scripted estimator.
class Driver {
 public:
  Driver(uint64_t seed, int width = 64, int height = 48) : stream_(seed, width, height, 200, 50) {}
  TickInput Next(bool initialized, bool empty = false) {
    int64_t t_end = 0;
    stream_.Next(&events_, &t_end);
    if (empty) events_.clear();
    TickInput in;
    in.t_ns = t_end;
    in.tick_index = tick_++;
    in.events = &events_;
    in.begin = 0;
    in.end = events_.size();
    in.events_in_tick = static_cast<int64_t>(2 * events_.size());
    window_[tick_ % 3] = static_cast<int64_t>(events_.size());
    in.n_active_window = window_[0] + window_[1] + window_[2];
    in.initialized = initialized;
    return in;
  }

 private:
  ToyRateStream stream_;
  EventArray events_;
  int64_t tick_ = 0;
  int64_t window_[3] = {0, 0, 0};
};

TickOutcome Executed(const TriggerDecision& d, bool initialized) {
  TickOutcome o;
  o.mapped = d.map;
  o.initializing = d.map && !initialized;
  o.n_sgm = d.map && !initialized ? 5000 : 0;
  o.n_bm = d.map && initialized ? 700 : 0;
  o.tracked = d.track;
  o.i_track = d.track ? 2.5 : 0.0;
  return o;
}

TriggerOptions SeanTriggerOptions(SeanScope scope) {
  TriggerOptions o;
  o.policy = PolicyKind::kSean;
  o.sean_scope = scope;
  o.sean.network.cell_px = 4;
  o.sean.learning.train_every_ticks = 1;  // training at every decision (the paper's rate)
  return o;
}

/// Runs `ticks` initialised ticks of a fresh Driver(drv_seed) through `p` with an estimator that
/// executes nothing (TickOutcome{}); check(k, in, d, l) after tick k's Observe.
template <class Check>
void RunNothingExecuted(SeanPolicy* p, uint64_t drv_seed, int ticks, Check check) {
  Driver drv(drv_seed);
  for (int k = 0; k < ticks; ++k) {
    const TickInput in = drv.Next(true);
    const TriggerDecision d = p->Decide(in);
    const TickLearning l = p->Observe(in, d, TickOutcome{});
    check(k, in, d, l);
  }
}

/// Decision and learning diagnostics of one agent: finite where SEAN took the decision (the loss
/// from the second decision on, once the first transition completed), else NaN and the decision
/// of the fixed-rate policy.
void ExpectAgentRow(const char* agent, int k, bool sean, bool action, bool fixed_action, const AgentDecisionInfo& d,
                    const AgentLearningInfo& l) {
  SCOPED_TRACE(::testing::Message() << agent << " agent, tick " << k);
  if (sean) {
    EXPECT_TRUE(std::isfinite(d.q_on) && std::isfinite(d.q_off) && std::isfinite(d.epsilon));
  } else {
    EXPECT_EQ(action, fixed_action);
    EXPECT_TRUE(std::isnan(d.q_on));
  }
  EXPECT_EQ(std::isfinite(l.reward), sean);
  EXPECT_EQ(std::isfinite(l.loss), sean && k >= 1);
}

TEST(SeanPolicy, FactoryAndScopes) {
  PolicyContext ctx{64, 48, 1};
  for (SeanScope scope : {SeanScope::kBoth, SeanScope::kMap, SeanScope::kTrack, SeanScope::kNone}) {
    const TriggerOptions opt = SeanTriggerOptions(scope);
    auto p = MakeTriggerPolicy(opt, ctx);
    ASSERT_EQ(p->name(), "sean");
    FixedRatePolicy fixed(opt.fixed);
    Driver drv(3);
    for (int k = 0; k < 30; ++k) {
      const TickInput in = drv.Next(true);
      const TriggerDecision d = p->Decide(in);
      const TriggerDecision f = fixed.Decide(in);
      const bool sean_map = scope == SeanScope::kBoth || scope == SeanScope::kMap;
      const bool sean_track = scope == SeanScope::kBoth || scope == SeanScope::kTrack;
      const TickLearning l = p->Observe(in, d, Executed(d, true));
      ExpectAgentRow("map", k, sean_map, d.map, f.map, d.map_agent, l.map_agent);
      ExpectAgentRow("track", k, sean_track, d.track, f.track, d.track_agent, l.track_agent);
    }
  }
}

TEST(SeanPolicy, EmptyTicksAndInitialisation) {
  PolicyContext ctx{64, 48, 1};
  SeanPolicy p(SeanTriggerOptions(SeanScope::kBoth).sean, SeanScope::kBoth, FixedRateOptions{}, ctx);
  Driver drv(4);
  // empty tick: nothing triggers, nothing learns
  TickInput in = drv.Next(false, true);
  TriggerDecision d = p.Decide(in);
  EXPECT_FALSE(d.map || d.track);
  EXPECT_TRUE(std::isnan(d.map_agent.q_on) && std::isnan(d.track_agent.q_on));
  TickLearning l = p.Observe(in, d, TickOutcome{});
  EXPECT_TRUE(std::isnan(l.map_agent.reward) && std::isnan(l.track_agent.reward));
  // not initialised: only the mapping agent decides (the initialisation attempt)
  for (int k = 0; k < 5; ++k) {
    in = drv.Next(false);
    d = p.Decide(in);
    EXPECT_TRUE(std::isfinite(d.map_agent.q_on));
    EXPECT_FALSE(d.track);
    EXPECT_TRUE(std::isnan(d.track_agent.q_on));
    l = p.Observe(in, d, Executed(d, false));
    EXPECT_TRUE(std::isfinite(l.map_agent.reward));
    EXPECT_TRUE(std::isnan(l.track_agent.reward));
    if (!d.map) {
      EXPECT_DOUBLE_EQ(l.map_agent.reward, -SeanRewardOptions{}.alpha);
    }
  }
  EXPECT_EQ(p.track_agent()->training_steps(), 0);
  EXPECT_GT(p.cost().decisions, 0);
  EXPECT_GT(p.cost().forward_ops, 0.0);
}

TEST(SeanPolicy, RewardFollowsTheExecutedAction) {
  PolicyContext ctx{64, 48, 2};
  SeanOptions so = SeanTriggerOptions(SeanScope::kMap).sean;
  so.reward.normalize = false;
  SeanPolicy p(so, SeanScope::kMap, FixedRateOptions{}, ctx);
  // the estimator ran nothing (e.g. busy): the stored action is OFF
  RunNothingExecuted(&p, 5, 20, [&](int k, const TickInput& in, const TriggerDecision&, const TickLearning& l) {
    // OFF reward, no valid mapping ever: 0 - lambda_e N_e + R_idle
    EXPECT_DOUBLE_EQ(l.map_agent.reward, -so.reward.lambda_e * in.n_active_window + so.reward.r_idle_map) << k;
  });
  for (std::size_t i = 0; i < p.map_agent()->replay().size(); ++i) EXPECT_EQ(p.map_agent()->replay().at(i).action, 0);
}

TEST(SeanPolicy, MaxIdleSafetyRuleIsOffByDefaultAndForcesWhenSet) {
  PolicyContext ctx{64, 48, 3};
  SeanOptions so = SeanTriggerOptions(SeanScope::kMap).sean;
  EXPECT_EQ(so.max_idle_ticks_map, 0);
  EXPECT_EQ(so.max_idle_ticks_track, 0);
  so.max_idle_ticks_map = 3;
  SeanPolicy p(so, SeanScope::kMap, FixedRateOptions{}, ctx);
  // The estimator never executes a mapping, so the idle count only grows: from the fourth
  // decision on every decision is forced ON (and not counted as exploration).
  RunNothingExecuted(&p, 6, 20, [](int k, const TickInput&, const TriggerDecision& d, const TickLearning&) {
    if (k >= 3) {
      EXPECT_TRUE(d.map) << k;
      EXPECT_FALSE(d.map_agent.explored) << k;
    }
  });
}

TEST(SeanPolicy, IdleInputEntersTheState) {
  PolicyContext ctx{64, 48, 3};
  SeanOptions so = SeanTriggerOptions(SeanScope::kMap).sean;
  so.network.idle_input_ticks = 5;
  SeanPolicy p(so, SeanScope::kMap, FixedRateOptions{}, ctx);
  // nothing is ever executed: k idle ticks at decision k
  RunNothingExecuted(&p, 2, 8, [](int, const TickInput&, const TriggerDecision&, const TickLearning&) {});
  const SeanReplay& r = p.map_agent()->replay();
  ASSERT_EQ(r.size(), 7u);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const SeanState& s = *r.at(i).s;
    EXPECT_DOUBLE_EQ(s.idle, 1.0 - std::exp(-double(i) / 5.0));
    const int idle_row = p.map_agent()->network().idle_row();
    ASSERT_EQ(idle_row, p.map_agent()->network().num_inputs());
    const bool has_row = !s.trace.row.empty() && s.trace.row.back() == idle_row;
    EXPECT_EQ(has_row, i > 0);  // kappa_idle = 0 at k = 0 adds no row
    if (has_row) {
      EXPECT_DOUBLE_EQ(s.trace.kappa.back(), s.idle);
    }
  }
}

TEST(SeanPolicy, SameSeedSameDecisions) {
  auto run = [](uint64_t seed) {
    PolicyContext ctx{64, 48, seed};
    auto p = MakeTriggerPolicy(SeanTriggerOptions(SeanScope::kBoth), ctx);
    Driver drv(7);
    std::vector<double> out;
    for (int k = 0; k < 50; ++k) {
      const bool init = k >= 5;
      const TickInput in = drv.Next(init);
      const TriggerDecision d = p->Decide(in);
      const TickLearning l = p->Observe(in, d, Executed(d, init));
      for (double x : {double(d.map), double(d.track), d.map_agent.q_on, d.track_agent.q_off, l.map_agent.reward, l.track_agent.loss}) {
        out.push_back(std::isnan(x) ? -12345.0 : x);
      }
    }
    return out;
  };
  EXPECT_EQ(run(11), run(11));
  EXPECT_NE(run(11), run(12));
}

TEST(SeanPolicy, OptionsLoadStrictly) {
  TriggerOptions o;
  LoadOptions(YAML::Load("policy: sean\nsean_scope: track\nsean:\n  network: {cell_px: 2, head: dense}\n"
                         "  learning: {discount: 0.5, epsilon_schedule: multiplicative}\n"
                         "  reward: {lambda_e: 0.25, idle_decay: per_tick}\n"),
              &o);
  CheckOptions(o);
  EXPECT_EQ(o.policy, PolicyKind::kSean);
  EXPECT_EQ(o.sean_scope, SeanScope::kTrack);
  EXPECT_EQ(o.sean.network.cell_px, 2);
  EXPECT_EQ(o.sean.network.head, SeanHead::kDense);
  EXPECT_EQ(o.sean.learning.epsilon_schedule, SeanEpsilonDecay::kMultiplicative);
  EXPECT_DOUBLE_EQ(o.sean.reward.lambda_e, 0.25);
  EXPECT_EQ(o.sean.reward.idle_decay, SeanIdleDecay::kPerTick);
  EXPECT_THROW(LoadOptions(YAML::Load("sean: {network: {cellpx: 2}}"), &o), ConfigError);
  TriggerOptions bad;
  bad.sean.network.v_threshold = -1.0;
  EXPECT_THROW(CheckOptions(bad), ConfigError);
  bad = TriggerOptions{};
  bad.sean.learning.discount = 1.0;
  EXPECT_THROW(CheckOptions(bad), ConfigError);
  // a tick that is not a whole number of network steps
  PolicyContext ctx{64, 48, 1};
  SeanPolicy p(SeanTriggerOptions(SeanScope::kBoth).sean, SeanScope::kBoth, FixedRateOptions{}, ctx);
  Driver drv(1);
  TickInput in = drv.Next(true);
  in.tick_ns = 10'500'000;
  EXPECT_THROW(p.Decide(in), ConfigError);
}

}  // namespace
}  // namespace the_sean
