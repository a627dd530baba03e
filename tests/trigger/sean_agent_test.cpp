#include "the_sean/trigger/sean_agent.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "sean_test_utils.hpp"

namespace the_sean {
namespace {

using testing::ToyRateStream;

/// The ticks of a ToyRateStream as states of an agent (10 network steps per 10 ms tick).
class ToyStates {
 public:
  ToyStates(uint64_t seed, int width, int height, double high_per_tick, double low_per_tick)
      : stream_(seed, width, height, high_per_tick, low_per_tick) {}
  /// State of the next tick for `agent`; `is_high`: whether the tick's rate is the high one.
  std::shared_ptr<const SeanState> Next(const SeanAgent& agent, bool* is_high = nullptr) {
    const bool high = stream_.Next(&ev_, &t_);
    if (is_high != nullptr) *is_high = high;
    return agent.MakeState(std::make_shared<SeanCounts>(agent.network().Count(ev_, 0, ev_.size(), t_, 10)));
  }

 private:
  ToyRateStream stream_;
  EventArray ev_;
  int64_t t_ = 0;
};

std::shared_ptr<const SeanState> DummyState(int id) {
  auto c = std::make_shared<SeanCounts>();
  c->steps = 10;
  c->offset = {0};
  c->n_events = id;
  auto s = std::make_shared<SeanState>();
  s->counts = c;
  return s;
}

TEST(SeanReplay, RingOverwritesOldest) {
  SeanReplay r(3);
  for (int i = 0; i < 5; ++i) r.Push(SeanTransition{DummyState(i), DummyState(i + 1), i % 2, double(i)});
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.at(0).reward, 2.0);
  EXPECT_EQ(r.at(1).reward, 3.0);
  EXPECT_EQ(r.at(2).reward, 4.0);
  EXPECT_EQ(r.at(2).s->counts->n_events, 4);
}

TEST(SeanReplay, DefaultCapacityRule) {
  EXPECT_EQ(SeanDefaultReplayCapacity(346, 260), 100);
  EXPECT_EQ(SeanDefaultReplayCapacity(240, 180), 100);
  EXPECT_EQ(SeanDefaultReplayCapacity(640, 480), 10);
  EXPECT_EQ(SeanDefaultReplayCapacity(347, 260), 10);
}

/// Replay of capacity 100 holding `n` transitions (states DummyState(i), action OFF, reward 0).
SeanReplay ReplayOf(int n) {
  SeanReplay r(100);
  for (int i = 0; i < n; ++i) r.Push(SeanTransition{DummyState(i), DummyState(i), 0, 0.0});
  return r;
}

/// Chi-square statistic of counts against the uniform distribution.
double ChiSquare(const std::vector<int>& counts) {
  double total = 0;
  for (int c : counts) total += c;
  const double e = total / counts.size();
  double x2 = 0;
  for (int c : counts) x2 += (c - e) * (c - e) / e;
  return x2;
}

TEST(SeanReplay, SamplesWithReplacementWhileSmallerThanBatch) {
  const SeanReplay r = ReplayOf(10);
  Rng rng(42);
  std::vector<int> freq(10, 0), idx;
  for (int k = 0; k < 2000; ++k) {
    r.Sample(32, &rng, &idx);
    ASSERT_EQ(idx.size(), 32u);
    for (int i : idx) {
      ASSERT_GE(i, 0);
      ASSERT_LT(i, 10);
      ++freq[i];
    }
  }
  // 64000 draws over 10 bins: chi-square with 9 dof, P(X > 27.9) = 0.001
  EXPECT_LT(ChiSquare(freq), 27.9);
  // i.i.d. draws: two positions of a batch hold the same index with probability 1/10
  int same = 0, pairs = 0;
  for (int k = 0; k < 500; ++k) {
    r.Sample(32, &rng, &idx);
    for (int b = 0; b + 1 < 32; b += 2) {
      same += idx[b] == idx[b + 1];
      ++pairs;
    }
  }
  EXPECT_NEAR(double(same) / pairs, 0.1, 4 * std::sqrt(0.09 / pairs));
  // same seed, same indices; another seed, others
  Rng a(7), b(7), c(8);
  std::vector<int> ia, ib, ic;
  r.Sample(32, &a, &ia);
  r.Sample(32, &b, &ib);
  r.Sample(32, &c, &ic);
  EXPECT_EQ(ia, ib);
  EXPECT_NE(ia, ic);
}

TEST(SeanReplay, SamplesWithoutReplacementOnceLargeEnough) {
  const SeanReplay r = ReplayOf(100);
  Rng rng(3);
  std::vector<int> freq(100, 0), idx;
  for (int k = 0; k < 1000; ++k) {
    r.Sample(32, &rng, &idx);
    std::vector<int> sorted = idx;
    std::sort(sorted.begin(), sorted.end());
    ASSERT_EQ(std::unique(sorted.begin(), sorted.end()), sorted.end()) << "duplicate index";
    for (int i : idx) ++freq[i];
  }
  // 32000 draws over 100 bins (marginally uniform): 99 dof, P(X > 148.2) = 0.001
  EXPECT_LT(ChiSquare(freq), 148.2);
}

TEST(SeanSchedule, EpsilonLinearAndMultiplicative) {
  SeanLearnOptions o;  // 0.8, 0.001 per step, linear, floor 0.01
  EXPECT_DOUBLE_EQ(SeanEpsilon(o, 0), 0.8);
  EXPECT_NEAR(SeanEpsilon(o, 1), 0.799, 1e-15);
  EXPECT_NEAR(SeanEpsilon(o, 500), 0.3, 1e-12);
  EXPECT_NEAR(SeanEpsilon(o, 790), 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(SeanEpsilon(o, 795), 0.01);
  EXPECT_DOUBLE_EQ(SeanEpsilon(o, 100000), 0.01);
  o.epsilon_min = 0.0;
  EXPECT_DOUBLE_EQ(SeanEpsilon(o, 800), 0.0);
  EXPECT_DOUBLE_EQ(SeanEpsilon(o, 900), 0.0);
  o.epsilon_schedule = SeanEpsilonDecay::kMultiplicative;
  EXPECT_NEAR(SeanEpsilon(o, 1), 0.8 * 0.999, 1e-15);
  EXPECT_NEAR(SeanEpsilon(o, 2771), 0.8 * std::pow(0.999, 2771), 1e-15);
  EXPECT_NEAR(SeanEpsilon(o, 2771), 0.05, 1e-3);  // research/sean.md 1.2
}

/// 12 decisions of a new agent on the next ticks of `toy`, each rewarded 1; check(k, d, agent)
/// runs right after decision k.
template <class Check>
void TwelveDecisions(const SeanNetworkOptions& no, const SeanLearnOptions& lo, ToyStates* toy, Check check) {
  SeanAgent agent(no, lo, 64, 48, 1);
  for (int k = 0; k < 12; ++k) {
    const SeanAgentDecision d = agent.Decide(toy->Next(agent));
    check(k, d, agent);
    agent.Reward(1.0, d.on);
  }
}

TEST(SeanSchedule, AgentEpsilonDecaysPerTrainingStep) {
  SeanNetworkOptions no;
  SeanLearnOptions lo;
  ToyStates toy(5, 64, 48, 80, 20);  // one stream, continued by the four agents
  lo.train_every_ticks = 1;  // the paper's schedule: one training step per decision
  TwelveDecisions(no, lo, &toy, [](int k, const SeanAgentDecision& d, const SeanAgent& agent) {
    // first decision: nothing to learn from yet; from the second on one training step per decision,
    // run before the action is chosen
    EXPECT_EQ(agent.training_steps(), k);
    EXPECT_NEAR(d.epsilon, std::max(0.01, 0.8 - 0.001 * agent.training_steps()), 1e-12);
  });
  lo.train_every_ticks = 3;  // decisions 3, 6, 9, ... train
  TwelveDecisions(no, lo, &toy, [](int k, const SeanAgentDecision& d, const SeanAgent& sparse) {
    EXPECT_EQ(sparse.training_steps(), k / 3);
    EXPECT_EQ(std::isnan(sparse.last_loss()), k == 0 || k % 3 != 0);
    // default clock: decisions, so exploration lasts as long in time as with training every tick
    EXPECT_NEAR(d.epsilon, 0.8 - 0.001 * k, 1e-12);
  });
  lo.epsilon_clock = SeanEpsilonClock::kTrainingStep;
  TwelveDecisions(no, lo, &toy, [](int k, const SeanAgentDecision& d, const SeanAgent&) {
    EXPECT_NEAR(d.epsilon, 0.8 - 0.001 * (k / 3), 1e-12);
  });
  // network_step clock: k = 1 ms network steps of the decisions so far (10 per decision here)
  lo.epsilon_clock = SeanEpsilonClock::kNetworkStep;
  TwelveDecisions(no, lo, &toy, [](int k, const SeanAgentDecision& d, const SeanAgent& per_net) {
    EXPECT_NEAR(d.epsilon, 0.8 - 0.001 * 10 * k, 1e-12);
    EXPECT_EQ(per_net.network_steps(), 10 * (k + 1));
  });
}

TEST(SeanSchedule, EpsilonGreedyExploresWithProbabilityEpsilon) {
  SeanNetworkOptions no;
  no.cell_px = 8;
  SeanLearnOptions lo;
  lo.epsilon_start = 0.3;
  lo.epsilon_decay = 0.0;
  lo.epsilon_min = 0.0;
  lo.train_every_ticks = 1000000;  // no training: the greedy action is fixed per state
  SeanAgent agent(no, lo, 64, 48, 8);
  ToyStates toy(9, 64, 48, 100, 30);
  int explored = 0, explored_on = 0, n = 4000;
  for (int k = 0; k < n; ++k) {
    const auto d = agent.Decide(toy.Next(agent));
    EXPECT_DOUBLE_EQ(d.epsilon, 0.3);
    if (d.explored) {
      ++explored;
      explored_on += d.on;
    } else {
      EXPECT_EQ(d.on, d.q_on >= d.q_off);  // greedy: a = Theta(Q_ON - Q_OFF)
    }
    agent.Reward(0.0, d.on);
  }
  EXPECT_NEAR(double(explored) / n, 0.3, 4 * std::sqrt(0.21 / n));
  EXPECT_NEAR(double(explored_on) / explored, 0.5, 4 * std::sqrt(0.25 / explored));
}

TEST(SeanLoss, HuberAndSquaredError) {
  SeanLearnOptions o;
  double d = 0;
  EXPECT_DOUBLE_EQ(SeanLoss(o, 0.5, &d), 0.125);
  EXPECT_DOUBLE_EQ(d, 0.5);
  EXPECT_DOUBLE_EQ(SeanLoss(o, -3.0, &d), 2.5);
  EXPECT_DOUBLE_EQ(d, -1.0);
  o.huber_delta = 2.0;
  EXPECT_DOUBLE_EQ(SeanLoss(o, 3.0, &d), 4.0);
  EXPECT_DOUBLE_EQ(d, 2.0);
  o.loss = SeanLoss::kMse;
  EXPECT_DOUBLE_EQ(SeanLoss(o, -3.0, &d), 9.0);
  EXPECT_DOUBLE_EQ(d, -6.0);
  for (auto kind : {SeanLoss::kHuber, SeanLoss::kMse}) {
    o.loss = kind;
    for (double x : {-2.7, -0.4, 0.3, 1.9, 3.3}) {
      double dd = 0, tmp = 0;
      SeanLoss(o, x, &dd);
      const double h = 1e-6;
      EXPECT_NEAR(dd, (SeanLoss(o, x + h, &tmp) - SeanLoss(o, x - h, &tmp)) / (2 * h), 1e-6);
    }
  }
}

/// Network options of the small agents below: `hidden` LI neurons, 4 px cells.
SeanNetworkOptions SmallNet(int hidden) {
  SeanNetworkOptions no;
  no.hidden = hidden;
  no.cell_px = 4;
  return no;
}

/// Central difference (loss(x + h) - loss(x - h)) / (stored step) of `loss` in *x; restores *x.
template <class Loss>
double CentralDifference(double* x, double h, Loss loss) {
  const double x0 = *x, xp = x0 + h, xm = x0 - h;
  *x = xp;
  const double lp = loss();
  *x = xm;
  const double lm = loss();
  *x = x0;
  return (lp - lm) / (xp - xm);
}

/// Agent with a filled replay from a toy stream (rewards random).
std::unique_ptr<SeanAgent> FilledAgent(const SeanNetworkOptions& no, const SeanLearnOptions& lo, int n, uint64_t seed) {
  auto agent = std::make_unique<SeanAgent>(no, lo, 40, 30, seed);
  ToyStates toy(seed, 40, 30, 120, 30);
  Rng rng(seed + 1);
  for (int k = 0; k <= n; ++k) {
    const auto d = agent->Decide(toy.Next(*agent));
    agent->Reward(rng.Uniform(-1.5, 1.5), d.on);
  }
  return agent;
}

TEST(SeanAgent, BatchGradientMatchesFiniteDifferences) {
  for (auto loss : {SeanLoss::kHuber, SeanLoss::kMse}) {
    const SeanNetworkOptions no = SmallNet(8);
    SeanLearnOptions lo;
    lo.loss = loss;
    lo.discount = 0.6;  // target network in the targets (held fixed by the derivative)
    lo.reward_scale = 0.5;
    auto agent = FilledAgent(no, lo, 12, 21);
    const std::vector<int> idx = {0, 3, 3, 5, 7, 7, 7, 9};  // duplicates weigh by multiplicity
    SeanGrad g;
    agent->network().ResetGrad(&g);
    const double batch_loss = agent->BatchLossAndGradient(idx, &g);
    // the loss is the mean over the B indices of l(Q(s, a) - y), y = r' + discount max Q_target(s')
    double expect = 0.0;
    for (int i : idx) {
      const SeanTransition& t = agent->replay().at(i);
      SeanEval e, et;
      agent->network().Evaluate(t.s->trace, &e);
      agent->target()->Evaluate(t.s_next->trace, &et);
      const double y = (1 - lo.discount) * agent->QZero() + lo.reward_scale * t.reward + lo.discount * std::max(et.q[0], et.q[1]);
      double d = 0;
      expect += SeanLoss(lo, e.q[t.action] - y, &d) / idx.size();
    }
    EXPECT_NEAR(batch_loss, expect, 1e-12 * expect);
    SeanGrad scratch;
    agent->network().ResetGrad(&scratch);
    auto loss_fn = [&]() { return agent->BatchLossAndGradient(idx, &scratch); };
    SeanNetwork& net = agent->network();
    const double h = 1e-6;
    int checked = 0;
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < net.hidden(); ++j) {
        for (Eigen::MatrixXd* p : {&net.head_w(), &net.head_b()}) {
          const double fd = CentralDifference(&(*p)(a, j), h, loss_fn);
          const double analytic = (p == &net.head_w()) ? g.head_w(a, j) : g.head_b(a, j);
          EXPECT_NEAR(analytic, fd, 1e-6 + 1e-5 * std::abs(analytic));
          ++checked;
        }
      }
    }
    for (std::size_t k = 0; k < g.rows().size(); k += 3) {
      const int32_t r = g.rows()[k];
      for (int j = 0; j < net.hidden(); j += 2) {
        const double fd = CentralDifference(&net.W(r, j), h, loss_fn);
        EXPECT_NEAR(g.RowData(k)[j], fd, 1e-6 + 1e-5 * std::abs(fd));
        ++checked;
      }
    }
    EXPECT_GT(checked, 60);
  }
}

TEST(SeanAgent, FusedUpdateEqualsMaterialisedGradientStep) {
  const SeanNetworkOptions no = SmallNet(16);
  SeanLearnOptions lo;
  lo.grad_clip_norm = 0.05;  // small, so clipping is active
  auto agent = FilledAgent(no, lo, 20, 4);
  SeanNetwork copy = agent->network();
  // the fused step of TrainStep() on indices the agent samples: reproduce them with its RNG state
  // is not possible from outside, so compare on fixed indices through the public pieces.
  const std::vector<int> idx = {1, 1, 2, 4, 8, 8, 13, 17};
  SeanGrad g;
  agent->network().ResetGrad(&g);
  agent->BatchLossAndGradient(idx, &g);
  const double norm = std::sqrt(g.SquaredNorm());
  ASSERT_GT(norm, lo.grad_clip_norm);
  g.Scale(lo.grad_clip_norm / norm);
  copy.ApplyGradient(g, lo.learning_rate);
  // fused: head/gain gradient + per-sample dv, W gradient not materialised
  std::vector<const SeanTrace*> traces;
  std::vector<double> dv;
  SeanGrad head;
  agent->network().ResetGrad(&head);
  head.Clear();
  std::vector<int> sorted = idx;
  for (std::size_t k = 0; k < sorted.size();) {
    std::size_t k2 = k;
    while (k2 < sorted.size() && sorted[k2] == sorted[k]) ++k2;
    const SeanTransition& t = agent->replay().at(sorted[k]);
    SeanEval e;
    agent->network().Evaluate(t.s->trace, &e);
    double dl = 0;
    SeanLoss(lo, e.q[t.action] - (agent->QZero() + lo.reward_scale * t.reward), &dl);
    std::array<double, 2> dq{0, 0};
    dq[t.action] = dl;
    dv.resize(dv.size() + no.hidden);
    agent->network().BackwardHead(e, dq, double(k2 - k) / idx.size(), &head, dv.data() + dv.size() - no.hidden);
    traces.push_back(&t.s->trace);
    k = k2;
  }
  const double fused_norm = agent->network().ApplyBatchUpdate(traces, dv, &head, lo.learning_rate, lo.grad_clip_norm);
  EXPECT_NEAR(fused_norm, norm, 1e-12 * norm);
  const SeanNetwork& a = agent->network();
  double max_diff = 0;
  for (int r = 0; r < a.num_rows(); ++r) {
    for (int j = 0; j < a.hidden(); ++j) max_diff = std::max(max_diff, std::abs(a.W(r, j) - copy.W(r, j)));
  }
  EXPECT_LT(max_diff, 1e-15);  // the same step up to rounding
  EXPECT_LT((a.head_w() - copy.head_w()).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((a.head_b() - copy.head_b()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(SeanAgent, TargetNetworkSyncsEveryKSteps) {
  const SeanNetworkOptions no = SmallNet(8);
  SeanLearnOptions lo;
  lo.discount = 0.5;
  lo.target_sync_steps = 3;
  lo.train_every_ticks = 1;
  auto agent = FilledAgent(no, lo, 6, 2);  // 6 training steps so far (two syncs)
  ASSERT_EQ(agent->training_steps(), 6);
  ASSERT_NE(agent->target(), nullptr);
  EXPECT_EQ((agent->target()->head_w() - agent->network().head_w()).norm(), 0.0);
  const Eigen::MatrixXd before = agent->target()->head_w();
  agent->TrainStep();
  agent->TrainStep();
  EXPECT_EQ((agent->target()->head_w() - before).norm(), 0.0);   // untouched between syncs
  EXPECT_GT((agent->network().head_w() - before).norm(), 0.0);  // online moved
  agent->TrainStep();                                             // step 9: sync
  EXPECT_EQ((agent->target()->head_w() - agent->network().head_w()).norm(), 0.0);
  for (int r = 0; r < agent->network().num_rows(); ++r) {
    for (int j = 0; j < no.hidden; ++j) ASSERT_EQ(agent->target()->W(r, j), agent->network().W(r, j));
  }
  lo.discount = 0.0;  // no bootstrap -> no target network
  EXPECT_EQ(SeanAgent(no, lo, 40, 30, 1).target(), nullptr);
}

struct ToyResult {
  double greedy_accuracy;
  double q_gap_high, q_gap_low;  // mean Q_ON - Q_OFF on high / low ticks (greedy evaluation)
};

/// Contextual toy problem with a known best policy: reward +1 for ON on high-rate ticks, -1 for ON
/// on low-rate ticks, 0 for OFF (best: ON iff the rate is high). Trains online for `train` ticks,
/// then measures the greedy policy on 400 further ticks without learning.
ToyResult RunToy(const SeanNetworkOptions& no, const SeanLearnOptions& lo, int width, int height, double high,
                 double low, int train, uint64_t seed) {
  SeanAgent agent(no, lo, width, height, seed);
  ToyStates toy(HashKeys(seed, 77), width, height, high, low);
  for (int k = 0; k < train; ++k) {
    bool h = false;
    const auto d = agent.Decide(toy.Next(agent, &h));
    agent.Reward(d.on ? (h ? 1.0 : -1.0) : 0.0, d.on);
  }
  ToyResult r{0, 0, 0};
  int n_high = 0, correct = 0;
  const int n_eval = 400;
  for (int k = 0; k < n_eval; ++k) {
    bool h = false;
    const auto s = toy.Next(agent, &h);
    const SeanAgentDecision d = agent.Greedy(*s);
    correct += (d.on == h);
    (h ? r.q_gap_high : r.q_gap_low) += d.q_on - d.q_off;
    n_high += h;
  }
  r.greedy_accuracy = double(correct) / n_eval;
  r.q_gap_high /= std::max(1, n_high);
  r.q_gap_low /= std::max(1, n_eval - n_high);
  return r;
}

TEST(SeanAgent, LearnsRateToyWithinFewHundredSteps) {
  // 346x260 sensor, 1000 vs 250 events per 10 ms tick, default options, 300 training steps
  // (epsilon still 0.5). Measured greedy accuracy on 400 held-out ticks: 1.000 for seeds 1, 2, 3.
  SeanNetworkOptions no;
  SeanLearnOptions lo;
  for (uint64_t seed : {1, 2, 3}) {
    const ToyResult r = RunToy(no, lo, 346, 260, 1000, 250, 300, seed);
    std::printf("toy seed %d: greedy accuracy %.3f, Q_ON - Q_OFF high %.2f low %.2f\n", int(seed), r.greedy_accuracy,
                r.q_gap_high, r.q_gap_low);
    EXPECT_GE(r.greedy_accuracy, 0.95) << "seed " << seed;
    EXPECT_GT(r.q_gap_high, 0.0);
    EXPECT_LT(r.q_gap_low, 0.0);
  }
}

TEST(SeanAgent, CounterfactualOffRewardTrainsQOffWithoutOffActions) {
  // Every action is a forced ON with reward 1; the counterfactual OFF reward is 3. With
  // off_counterfactual the agent learns Q_OFF > Q_ON although OFF was never executed; without it
  // Q_OFF's own head is never trained and ON (target q_zero + 4) keeps winning.
  SeanNetworkOptions no;
  SeanLearnOptions lo;
  lo.train_every_ticks = 1;
  for (bool cf : {false, true}) {
    lo.off_counterfactual = cf;
    SeanAgent agent(no, lo, 64, 48, 3);
    ToyStates toy(5, 64, 48, 80, 20);
    double q_off0 = 0.0;
    std::shared_ptr<const SeanState> s;
    for (int k = 0; k < 200; ++k) {
      s = toy.Next(agent);
      if (k == 0) q_off0 = agent.Greedy(*s).q_off;
      agent.Decide(s, /*force_on=*/true);
      agent.Reward(1.0, true, 3.0);
    }
    const SeanAgentDecision g = agent.Greedy(*s);
    if (cf) {
      EXPECT_GT(g.q_off, g.q_on + 1.0);
      EXPECT_FALSE(g.on);
    } else {
      EXPECT_TRUE(g.on) << "Q_ON " << g.q_on << " Q_OFF " << g.q_off << " (initially " << q_off0 << ")";
    }
  }
}

TEST(SeanAgent, LearnsHarderRateToy) {
  // 600 vs 400 events per tick (Poisson, 4 sigma apart): 600 steps. Measured greedy accuracy
  // 0.807, 0.853, 0.890 for seeds 1, 2, 3 (the network separates the rates but places the threshold
  // slowly); the bound says it learned, not that it is solved.
  SeanNetworkOptions no;
  SeanLearnOptions lo;
  for (uint64_t seed : {1, 2, 3}) {
    const ToyResult r = RunToy(no, lo, 346, 260, 600, 400, 600, seed);
    std::printf("harder toy seed %d: greedy accuracy %.3f, Q_ON - Q_OFF high %.2f low %.2f\n", int(seed),
                r.greedy_accuracy, r.q_gap_high, r.q_gap_low);
    EXPECT_GE(r.greedy_accuracy, 0.7) << "seed " << seed;
    EXPECT_GT(r.q_gap_high, r.q_gap_low);
  }
}

TEST(SeanAgent, SameSeedSameDecisions) {
  SeanNetworkOptions no;
  no.cell_px = 4;
  SeanLearnOptions lo;
  lo.discount = 0.3;
  auto run = [&](uint64_t seed) {
    SeanAgent agent(no, lo, 64, 48, seed);
    ToyStates toy(99, 64, 48, 150, 40);
    std::vector<double> trace;
    for (int k = 0; k < 60; ++k) {
      bool h = false;
      const auto d = agent.Decide(toy.Next(agent, &h));
      agent.Reward(d.on == h ? 1.0 : -1.0, d.on);
      trace.push_back(d.on);
      trace.push_back(d.q_on);
      trace.push_back(d.q_off);
      trace.push_back(d.explored);
      trace.push_back(agent.last_loss());
    }
    return trace;
  };
  const auto a = run(5), b = run(5), c = run(6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i])) {
      EXPECT_TRUE(std::isnan(b[i]));
    } else {
      EXPECT_EQ(a[i], b[i]) << i;  // bit-identical
    }
  }
  EXPECT_NE(a, c);
}

// A training step reuses the forward passes its decisions computed since the previous step (same
// states, same parameters). Everything must stay bit-identical to re-evaluating them: decisions,
// Q values, losses and the final parameters. Small replay (10) and training every 5th decision as
// the 640x480 defaults, so about half the batch is reused; counterfactual OFF targets on.
TEST(SeanAgent, ReusedDecisionForwardPassesAreBitIdentical) {
  SeanNetworkOptions no;
  no.cell_px = 8;
  no.idle_input_ticks = 10;
  SeanLearnOptions lo;
  lo.replay_capacity = 10;
  lo.train_every_ticks = 5;
  lo.off_counterfactual = true;
  auto run = [&](bool reuse, std::vector<double>* out, int64_t* reused) {
    SeanAgent agent(no, lo, 64, 48, 7);
    agent.set_reuse_decision_evals(reuse);
    ToyStates toy(3, 64, 48, 150, 40);
    for (int k = 0; k < 80; ++k) {
      bool h = false;
      const auto d = agent.Decide(toy.Next(agent, &h));
      agent.Reward(d.on == h ? 1.0 : -1.0, d.on, h ? -1.0 : 1.0);
      out->insert(out->end(), {double(d.on), d.q_on, d.q_off, agent.last_loss()});
    }
    const SeanNetwork& n = agent.network();
    for (int r = 0; r < n.num_rows(); ++r) {
      for (int j = 0; j < n.hidden(); ++j) out->push_back(n.W(r, j));
    }
    for (int j = 0; j < n.hidden(); ++j) out->insert(out->end(), {n.head_w()(0, j), n.head_w()(1, j)});
    *reused = agent.reused_evals();
  };
  std::vector<double> a, b;
  int64_t reused_a = 0, reused_b = 0;
  run(true, &a, &reused_a);
  run(false, &b, &reused_b);
  EXPECT_GT(reused_a, 50);
  EXPECT_EQ(reused_b, 0);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(b[i])) {
      EXPECT_TRUE(std::isnan(a[i])) << i;
    } else {
      ASSERT_EQ(a[i], b[i]) << i;  // bit-identical
    }
  }
}

}  // namespace
}  // namespace the_sean
