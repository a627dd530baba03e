#include "the_sean/trigger/sean_network.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "sean_test_utils.hpp"
#include "the_sean/trigger/sean_cost.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {
namespace {

using testing::DenseCounts;
using testing::ReferenceLiVoltages;
using testing::ReferenceQ;

/// Counts of one neuron over T steps (dense list, zeros skipped).
std::shared_ptr<SeanCounts> OneNeuronCounts(const std::vector<double>& c, int32_t neuron = 0) {
  auto k = std::make_shared<SeanCounts>();
  k->steps = static_cast<int>(c.size());
  k->neuron.push_back(neuron);
  k->offset = {0};
  for (int t = 0; t < k->steps; ++t) {
    if (c[t] != 0.0) {
      k->step.push_back(static_cast<int16_t>(t));
      k->count.push_back(static_cast<float>(c[t]));
    }
  }
  k->offset.push_back(static_cast<int32_t>(k->step.size()));
  return k;
}

SeanNetworkOptions TinyOptions() {
  SeanNetworkOptions o;
  o.cell_px = 1;
  o.hidden = 4;
  return o;
}

TEST(SeanSurrogate, SpikingJellySigmoidAlpha4) {
  // research/sean.md 2.2: peak alpha/4 = 1 at 0; 0.786 at |x| = 0.25, 0.420 at 0.5, 0.071 at 1.
  EXPECT_NEAR(SigmoidSurrogateGrad(0.0, 4.0), 1.0, 1e-12);
  EXPECT_NEAR(SigmoidSurrogateGrad(0.25, 4.0), 0.786, 5e-4);
  EXPECT_NEAR(SigmoidSurrogateGrad(-0.25, 4.0), 0.786, 5e-4);
  EXPECT_NEAR(SigmoidSurrogateGrad(0.5, 4.0), 0.420, 5e-4);
  EXPECT_NEAR(SigmoidSurrogateGrad(1.0, 4.0), 0.071, 5e-4);
  EXPECT_NEAR(SigmoidSurrogateGrad(-1.0, 4.0), 0.071, 5e-4);
  // it is the derivative of logistic(alpha x)
  const double h = 1e-6;
  for (double x : {-0.7, -0.1, 0.3, 0.9}) {
    EXPECT_NEAR(SigmoidSurrogateGrad(x, 4.0), (Logistic(4.0 * (x + h)) - Logistic(4.0 * (x - h))) / (2 * h), 1e-8);
  }
}

/// H and S of a single LIF neuron with gain g over the given per-step event counts.
void RunLif(const SeanNetworkOptions& o, const std::vector<double>& c, std::vector<double>* h, std::vector<double>* s) {
  SeanNetwork net(o, 1, 1, 7);
  SeanTrace tr;
  SeanLifTape tape;
  net.Encode(*OneNeuronCounts(c), 0.0, &tr, &tape);
  ASSERT_EQ(tape.first.size(), 1u);
  h->assign(static_cast<std::size_t>(tape.first[0]), o.v_reset);  // before the first event V = H = V_r
  s->assign(static_cast<std::size_t>(tape.first[0]), 0.0);
  h->insert(h->end(), tape.h.begin(), tape.h.end());
  s->insert(s->end(), tape.s.begin(), tape.s.end());
}

TEST(SeanLif, SpikingJellyVectors) {
  // research/sean.md 2.1 (tau = 2, decay_input, V_0 = V_r = 0, V_th = 1), E = gain * 1 event.
  SeanNetworkOptions o = TinyOptions();
  std::vector<double> h, s;
  o.input_gain = 2.0;  // x = 2 -> H = 1 -> spike (Theta(0) = 1), V = 0
  RunLif(o, {1}, &h, &s);
  EXPECT_DOUBLE_EQ(h[0], 1.0);
  EXPECT_EQ(s[0], 1.0);
  o.input_gain = 1.5;  // x = 1.5, 1.5 -> H = 0.75 (no spike), then 1.125 -> spike
  RunLif(o, {1, 1}, &h, &s);
  EXPECT_DOUBLE_EQ(h[0], 0.75);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_DOUBLE_EQ(h[1], 1.125);
  EXPECT_EQ(s[1], 1.0);
  o.input_gain = 1.0;  // x = 1 held: V_t = 1 - 0.5^t, never spikes
  RunLif(o, std::vector<double>(20, 1.0), &h, &s);
  for (int t = 0; t < 20; ++t) {
    EXPECT_NEAR(h[t], 1.0 - std::pow(0.5, t + 1), 1e-15) << t;
    EXPECT_EQ(s[t], 0.0) << t;
  }
}

TEST(SeanLif, HandComputedNonZeroRest) {
  // Paper eqs. 5-8 by hand, tau = 4, V_r = -0.5, V_th = 0.5, gain 1, counts (2, 0, 1, 3):
  //  t0: H = -0.5 + (0 + 2)/4 = 0               -> S = 0, V = 0
  //  t1: H = 0 + (-(0 + 0.5) + 0)/4 = -0.125    -> S = 0
  //  t2: H = -0.125 + (-(0.375) + 1)/4 = 0.03125 -> S = 0
  //  t3: H = 0.03125 + (-(0.53125) + 3)/4 = 0.6484375 >= 0.5 -> S = 1, V = V_r
  //  t4: H = -0.5 + (0 + 0)/4 = -0.5
  SeanNetworkOptions o = TinyOptions();
  o.tau = 4.0;
  o.v_reset = -0.5;
  o.v_threshold = 0.5;
  o.input_gain = 1.0;
  std::vector<double> h, s;
  RunLif(o, {2, 0, 1, 3, 0}, &h, &s);
  const std::vector<double> h_ref = {0.0, -0.125, 0.03125, 0.6484375, -0.5};
  const std::vector<double> s_ref = {0, 0, 0, 1, 0};
  for (int t = 0; t < 5; ++t) {
    EXPECT_DOUBLE_EQ(h[t], h_ref[t]) << t;
    EXPECT_EQ(s[t], s_ref[t]) << t;
  }
}

TEST(SeanLi, SpikingJellyNonSpikingVector) {
  // NonSpikingLIFNode(tau = 2), x = (1, 1, 1) -> V = 0.5, 0.75, 0.875 (research/sean.md 2.3):
  // one input neuron spiking at every step (gain 2 fires from rest each step), W = 1.
  SeanNetworkOptions o = TinyOptions();
  o.input_gain = 2.0;
  SeanNetwork net(o, 1, 1, 3);
  for (int j = 0; j < net.hidden(); ++j) net.W(0, j) = 1.0;
  for (int T = 1; T <= 3; ++T) {
    SeanTrace tr;
    net.Encode(*OneNeuronCounts(std::vector<double>(T, 1.0)), 0.0, &tr);
    SeanEval e;
    net.Evaluate(tr, &e);
    const double expect[] = {0.5, 0.75, 0.875};
    EXPECT_DOUBLE_EQ(e.v[0], expect[T - 1]) << T;
    EXPECT_EQ(tr.n_spikes, T);
  }
}

TEST(SeanLi, HandComputedNonZeroRest) {
  // V_r = -0.5 for both layers; LIF tau 2, V_th 1, gain 3: spikes at t0 and t2 of counts (1, 0, 1).
  // LI tau 4, W = 2, eq. 9 by hand: V1 = -0.5 + (0 + 2)/4 = 0, V2 = 0 + (-(0.5))/4 = -0.125,
  // V3 = -0.125 + (-(0.375) + 2)/4 = 0.28125.
  SeanNetworkOptions o = TinyOptions();
  o.v_reset = -0.5;
  o.input_gain = 3.0;
  o.tau_li = 4.0;
  SeanNetwork net(o, 1, 1, 3);
  for (int j = 0; j < net.hidden(); ++j) net.W(0, j) = 2.0;
  SeanTrace tr;
  net.Encode(*OneNeuronCounts({1, 0, 1}), 0.0, &tr);
  EXPECT_EQ(tr.n_spikes, 2);
  ASSERT_EQ(tr.kappa.size(), 1u);
  EXPECT_DOUBLE_EQ(tr.kappa[0], 0.25 * (0.75 * 0.75 + 1.0));
  SeanEval e;
  net.Evaluate(tr, &e);
  for (int j = 0; j < net.hidden(); ++j) EXPECT_DOUBLE_EQ(e.v[j], 0.28125);
}

TEST(SeanHead, PaperHeadHandComputed) {
  // Q^a = sum_j logistic(w^a_j V_j + b^a_j): set V via one always-spiking input with W = V_j / kappa.
  SeanNetworkOptions o = TinyOptions();
  o.hidden = 2;
  o.input_gain = 2.0;
  SeanNetwork net(o, 1, 1, 3);
  SeanTrace tr;
  net.Encode(*OneNeuronCounts({1}), 0.0, &tr);  // kappa = 1/tau_li = 0.5
  net.W(0, 0) = 2.0;                            // V_0 = 1
  net.W(0, 1) = -1.0;                           // V_1 = -0.5
  net.head_w() << 0.5, 2.0,                     // OFF
      -1.0, 1.0;                                // ON
  net.head_b() << 0.0, 0.25, 1.0, -0.5;
  SeanEval e;
  net.Evaluate(tr, &e);
  const double q_off = Logistic(0.5 * 1.0 + 0.0) + Logistic(2.0 * -0.5 + 0.25);
  const double q_on = Logistic(-1.0 * 1.0 + 1.0) + Logistic(1.0 * -0.5 - 0.5);
  EXPECT_NEAR(e.q[0], q_off, 1e-15);
  EXPECT_NEAR(e.q[1], q_on, 1e-15);
  EXPECT_EQ(e.on(), q_on >= q_off);  // 0.5 + 0.269 = 0.769 vs 0.622 + 0.320 = 0.942 -> OFF
  EXPECT_FALSE(e.on());
}

TEST(SeanCount, StepBoundariesAndPooling) {
  SeanNetworkOptions o;
  o.cell_px = 4;
  o.split_polarity = true;
  SeanInputLayout layout(o, 10, 6);  // cells 3 x 2, 2 channels
  EXPECT_EQ(layout.num_neurons(), 12);
  EXPECT_EQ(layout.NeuronOf(0, 0, 0), 0);
  EXPECT_EQ(layout.NeuronOf(3, 3, 1), 1);
  EXPECT_EQ(layout.NeuronOf(4, 0, 0), 2);
  EXPECT_EQ(layout.NeuronOf(9, 5, 1), (1 * 3 + 2) * 2 + 1);
  const int64_t t_end = 100'000'000, step = 1'000'000;
  const int64_t t0 = t_end - 3 * step;
  EventArray ev;
  ev.push_back(0, 0, t0, 0);             // at the window start -> step 0
  ev.push_back(0, 0, t0 + 1, 0);         // step 0
  ev.push_back(1, 1, t0 + step, 0);      // end of step 0 (inclusive) -> step 0, same cell
  ev.push_back(5, 0, t0 + step + 1, 1);  // step 1, cell 1, channel 1 -> neuron 3
  ev.push_back(0, 0, t_end, 0);          // last step
  const SeanCounts c = layout.Count(ev, 0, ev.size(), t_end, 3);
  ASSERT_EQ(c.active(), 2u);
  EXPECT_EQ(c.neuron[0], 0);
  EXPECT_EQ(c.neuron[1], 3);
  ASSERT_EQ(c.offset, (std::vector<int32_t>{0, 2, 3}));
  EXPECT_EQ(c.step[0], 0);
  EXPECT_EQ(c.count[0], 3.0f);
  EXPECT_EQ(c.step[1], 2);
  EXPECT_EQ(c.count[1], 1.0f);
  EXPECT_EQ(c.step[2], 1);
  EXPECT_EQ(c.n_events, 5);
  // a second call sees a clean scratch
  const SeanCounts c2 = layout.Count(ev, 3, 4, t_end, 3);
  ASSERT_EQ(c2.active(), 1u);
  EXPECT_EQ(c2.count[0], 1.0f);
  EventArray bad;
  bad.push_back(9, 5, t_end, 0);
  bad.push_back(10, 0, t_end, 0);
  EXPECT_THROW(layout.Count(bad, 0, 2, t_end, 3), DataError);
  // the failed call left no counts or marks behind: its valid event alone counts once
  const SeanCounts c3 = layout.Count(bad, 0, 1, t_end, 3);
  ASSERT_EQ(c3.active(), 1u);
  EXPECT_EQ(c3.neuron[0], layout.NeuronOf(9, 5, 0));
  ASSERT_EQ(c3.count.size(), 1u);
  EXPECT_EQ(c3.count[0], 1.0f);
}

/// Count's incremental step tracking equals k = ceil((t - t0) / step) - 1 clamped to [0, T-1],
/// for time-ordered events (the fast path) and for shuffled ones (the fallback), with and without
/// polarity channels; 1003 events, so that the 16-event blocks of the vectorised neuron lookup and
/// its scalar tail both run; cells of 3 px (table lookups) and 4 px (shifts).
TEST(SeanCount, IncrementalStepsEqualTheFormula) {
  for (const int cell : {3, 4}) for (const bool split : {false, true}) {
    SeanNetworkOptions o;
    o.cell_px = cell;
    o.split_polarity = split;
    SeanInputLayout layout(o, 11, 7);
    const int64_t t_end = 70'000'000, step = 1'000'000, steps = 10;
    const int64_t t0 = t_end - steps * step;
    Rng rng(7);
    for (int order = 0; order < 2; ++order) {
      EventArray ev;
      std::vector<int64_t> ts;
      for (int k = 0; k < 1003; ++k) {
        // boundaries, before the window and after its end included
        int64_t t = t0 - 2 * step + static_cast<int64_t>(rng.UniformInt(static_cast<uint64_t>(13 * step)));
        if (k % 7 == 0) t = t0 + static_cast<int64_t>(rng.UniformInt(11)) * step;
        ts.push_back(t);
      }
      if (order == 0) std::sort(ts.begin(), ts.end());
      std::vector<double> want(static_cast<std::size_t>(layout.num_neurons() * steps), 0.0);
      for (int64_t t : ts) {
        const int x = static_cast<int>(rng.UniformInt(11)), y = static_cast<int>(rng.UniformInt(7));
        const int p = static_cast<int>(rng.UniformInt(2));
        ev.push_back(static_cast<uint16_t>(x), static_cast<uint16_t>(y), t, static_cast<uint8_t>(p));
        const int64_t d = t - t0;
        int64_t k = d <= 0 ? 0 : (d + step - 1) / step - 1;
        k = std::min<int64_t>(k, steps - 1);
        want[static_cast<std::size_t>(layout.NeuronOf(x, y, p) * steps + k)] += 1.0;
      }
      const SeanCounts c = layout.Count(ev, 0, ev.size(), t_end, static_cast<int>(steps));
      std::vector<double> got(want.size(), 0.0);
      for (std::size_t a = 0; a < c.active(); ++a) {
        for (int32_t e = c.offset[a]; e < c.offset[a + 1]; ++e) got[c.neuron[a] * steps + c.step[e]] += c.count[e];
      }
      EXPECT_EQ(got, want) << (order == 0 ? "ordered" : "shuffled") << (split ? ", split" : "") << ", cell " << cell;
      // neurons in order of their first event
      std::vector<int32_t> first;
      std::vector<bool> seen(static_cast<std::size_t>(layout.num_neurons()), false);
      for (std::size_t e = 0; e < ev.size(); ++e) {
        const int32_t n = layout.NeuronOf(ev.x[e], ev.y[e], ev.p[e]);
        if (!seen[static_cast<std::size_t>(n)]) first.push_back(n);
        seen[static_cast<std::size_t>(n)] = true;
      }
      EXPECT_EQ(c.neuron, first);
    }
  }
}

/// An event outside the sensor is found wherever it sits: inside a 16-event block of the
/// vectorised lookup or in its tail, by x or by y.
TEST(SeanCount, OutsideEventsAreFoundAnywhereInTheWindow) {
  SeanNetworkOptions o;
  o.cell_px = 4;
  SeanInputLayout layout(o, 10, 6);
  const int64_t t_end = 10'000'000;
  for (const std::size_t bad_at : {std::size_t{0}, std::size_t{5}, std::size_t{16}, std::size_t{37}, std::size_t{39}}) {
    for (const bool by_x : {true, false}) {
      EventArray ev;
      for (std::size_t e = 0; e < 40; ++e) {
        const bool bad = e == bad_at;
        ev.push_back(static_cast<uint16_t>(bad && by_x ? 10 : e % 10), static_cast<uint16_t>(bad && !by_x ? 6 : e % 6),
                     t_end - 1000 + static_cast<int64_t>(e), 0);
      }
      EXPECT_THROW(layout.Count(ev, 0, ev.size(), t_end, 10), DataError) << bad_at << (by_x ? " x" : " y");
      // the same window without that event counts all of the others
      if (bad_at + 1 < ev.size()) {
        const SeanCounts c = layout.Count(ev, bad_at + 1, ev.size(), t_end, 10);
        EXPECT_EQ(c.n_events, static_cast<int64_t>(ev.size() - bad_at - 1));
        double sum = 0.0;
        for (float x : c.count) sum += x;
        EXPECT_EQ(sum, static_cast<double>(ev.size() - bad_at - 1));
      }
    }
  }
}

/// Random stream through the sparse network vs the dense step-by-step reference.
void CheckAgainstReference(SeanNetworkOptions o, uint64_t seed) {
  SeanNetwork net(o, 20, 14, seed);
  Rng rng(seed);
  for (int rep = 0; rep < 5; ++rep) {
    EventArray ev;
    const int64_t t_end = 50'000'000;
    testing::AppendUniformEvents(&rng, 20, 14, t_end - 10'000'000, t_end, 40 + 60 * rep, &ev);
    auto counts = std::make_shared<SeanCounts>(net.Count(ev, 0, ev.size(), t_end, 10));
    const SeanState s = net.MakeState(counts);
    SeanEval e;
    net.Evaluate(s.trace, &e);
    std::vector<std::vector<double>> spikes;
    const Eigen::VectorXd v_ref = ReferenceLiVoltages(net, DenseCounts(net, *counts), 10, &spikes);
    int64_t n_spikes = 0;
    for (const auto& row : spikes) {
      for (double x : row) n_spikes += static_cast<int64_t>(x);
    }
    EXPECT_EQ(s.trace.n_spikes, n_spikes);
    EXPECT_LT((e.v - v_ref).cwiseAbs().maxCoeff(), 1e-12);
    const std::array<double, 2> q_ref = ReferenceQ(net, v_ref);
    EXPECT_NEAR(e.q[0], q_ref[0], 1e-10);
    EXPECT_NEAR(e.q[1], q_ref[1], 1e-10);
  }
}

TEST(SeanNetwork, SparseEqualsDenseReference) {
  SeanNetworkOptions o;
  o.hidden = 16;
  o.cell_px = 1;
  CheckAgainstReference(o, 1);
  o.cell_px = 3;
  o.input_gain = 0.7;  // several events needed to fire: exercises sub-threshold integration
  CheckAgainstReference(o, 2);
  o.split_polarity = true;
  o.tau = 5.0;
  o.tau_li = 8.0;
  o.v_reset = -0.2;
  o.head = SeanHead::kDense;
  CheckAgainstReference(o, 3);
  o.activation = SeanActivation::kRelu;
  o.head = SeanHead::kPaper;
  CheckAgainstReference(o, 4);
}

/// Central differences of L = c . Q w.r.t. parameters vs Backward.
void CheckGradients(SeanNetworkOptions o, uint64_t seed) {
  SeanNetwork net(o, 12, 10, seed);
  Rng rng(seed + 100);
  // larger weights so that V spans the nonlinear range of the head
  for (int i = 0; i < net.num_rows(); ++i) {
    for (int j = 0; j < net.hidden(); ++j) net.W(i, j) = rng.Uniform(-1.5, 1.5);
  }
  EventArray ev;
  const int64_t t_end = 20'000'000;
  testing::AppendUniformEvents(&rng, 12, 10, t_end - 10'000'000, t_end, 150, &ev);
  auto counts = std::make_shared<SeanCounts>(net.Count(ev, 0, ev.size(), t_end, 10));
  const SeanState s = net.MakeState(counts, 0.6);
  ASSERT_GT(s.trace.row.size(), 3u);
  const std::array<double, 2> c{0.7, -1.3};
  auto loss = [&]() {
    SeanEval e;
    net.Evaluate(s.trace, &e);
    return c[0] * e.q[0] + c[1] * e.q[1];
  };
  SeanEval e;
  net.Evaluate(s.trace, &e);
  SeanGrad g;
  net.ResetGrad(&g);
  net.Backward(s.trace, e, c, 1.0, &g);
  // head parameters
  const double h = 1e-6;
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < net.hidden(); ++j) {
      double& w = net.head_w()(a, j);
      const double w0 = w;
      w = w0 + h;
      const double lp = loss();
      w = w0 - h;
      const double lm = loss();
      w = w0;
      EXPECT_NEAR(g.head_w(a, j), (lp - lm) / (2 * h), 1e-6) << "w " << a << "," << j;
    }
    for (int j = 0; j < net.head_b().cols(); ++j) {
      double& b = net.head_b()(a, j);
      const double b0 = b;
      b = b0 + h;
      const double lp = loss();
      b = b0 - h;
      const double lm = loss();
      b = b0;
      EXPECT_NEAR(g.head_b(a, j), (lp - lm) / (2 * h), 1e-6) << "b " << a << "," << j;
    }
  }
  // W rows of the trace
  for (std::size_t k = 0; k < g.rows().size(); ++k) {
    const int32_t r = g.rows()[k];
    for (int j = 0; j < net.hidden(); j += 3) {
      double& w = net.W(r, j);
      const double w0 = w;
      const double wp = w0 + 1e-6, wm = w0 - 1e-6;
      w = wp;
      const double lp = loss();
      w = wm;
      const double lm = loss();
      w = w0;
      const double fd = (lp - lm) / (wp - wm);
      EXPECT_NEAR(g.RowData(k)[j], fd, 1e-6 * (1.0 + std::abs(fd))) << "W " << r << "," << j;
    }
  }
  // no gradient on rows without kappa
  EXPECT_EQ(g.rows().size(), s.trace.row.size());
}

TEST(SeanNetwork, GradientsMatchFiniteDifferences) {
  SeanNetworkOptions o;
  o.hidden = 8;
  o.cell_px = 2;
  o.idle_input_ticks = 10;  // the idle row is a weight row like the others
  CheckGradients(o, 11);
  o.head = SeanHead::kDense;
  CheckGradients(o, 12);
  o.v_reset = 0.3;
  o.v_threshold = 1.3;
  o.head = SeanHead::kPaper;
  CheckGradients(o, 13);
}

// Smooth single-neuron LIF (SpikingJelly spiking=False: S = logistic(alpha (H - V_th))), for
// which LifBackward's surrogate formula is the exact gradient.
double SmoothLifLoss(const SeanNetworkOptions& o, double g, const std::vector<double>& c, const std::vector<double>& a,
                     std::vector<double>* h, std::vector<double>* s) {
  double v = o.v_reset, l = 0.0;
  for (std::size_t t = 0; t < c.size(); ++t) {
    const double ht = v + (1.0 / o.tau) * (-(v - o.v_reset) + g * c[t]);
    const double st = Logistic(o.surrogate_alpha * (ht - o.v_threshold));
    v = ht * (1.0 - st) + o.v_reset * st;
    l += a[t] * st;
    if (h) h->push_back(ht);
    if (s) s->push_back(st);
  }
  return l;
}

TEST(SeanLif, SurrogateBackwardIsExactForSmoothSpikes) {
  SeanNetworkOptions o;
  o.tau = 3.0;
  o.v_reset = -0.1;
  const std::vector<double> c = {1, 0, 2, 1, 0, 0, 3, 1};
  const std::vector<double> a = {0.3, -0.2, 0.5, 1.0, 0.1, -0.4, 0.8, 0.2};
  for (double g : {0.4, 1.1, 2.0}) {
    std::vector<double> h, s;
    SmoothLifLoss(o, g, c, a, &h, &s);
    const double dg = LifBackward(h.data(), s.data(), c.data(), a.data(), static_cast<int>(c.size()), o);
    const double eps = 1e-6;
    const double fd = (SmoothLifLoss(o, g + eps, c, a, nullptr, nullptr) - SmoothLifLoss(o, g - eps, c, a, nullptr, nullptr)) /
                      (2 * eps);
    EXPECT_NEAR(dg, fd, 1e-7) << g;
  }
}

TEST(SeanNetwork, LearnedGainGradientFollowsSurrogateBptt) {
  // Hard spikes: the gain gradient is the surrogate gradient. Reference: dense unroll of every
  // active neuron over all T steps with dL/dS_t = (sum_j W_ij dL/dV_j) (1/tau_li) beta^(T-1-t).
  SeanNetworkOptions o;
  o.hidden = 6;
  o.cell_px = 2;
  o.input_gain = 0.8;
  o.learn_input_gain = true;
  SeanNetwork net(o, 12, 10, 5);
  Rng rng(9);
  for (double& g : net.gains()) g = rng.Uniform(0.5, 1.5);
  EventArray ev;
  testing::AppendUniformEvents(&rng, 12, 10, 0, 10'000'000, 120, &ev);
  auto counts = std::make_shared<SeanCounts>(net.Count(ev, 0, ev.size(), 10'000'000, 10));
  SeanState s = net.MakeState(counts);
  SeanTrace tr;
  SeanLifTape tape;
  SeanEval e;
  net.Evaluate(s, &e, &tr, &tape);
  const std::array<double, 2> dq{0.4, -0.9};
  SeanGrad g;
  net.ResetGrad(&g);
  net.Backward(tr, e, dq, 1.0, &g, counts.get(), &tape);
  ASSERT_EQ(g.gain_rows.size(), counts->active());
  // dL/dV from the head (paper head, logistic)
  Eigen::VectorXd dv = Eigen::VectorXd::Zero(net.hidden());
  for (int a = 0; a < 2; ++a) {
    for (int j = 0; j < net.hidden(); ++j) {
      const double act = e.act(a, j);
      dv[j] += dq[a] * act * (1 - act) * net.head_w()(a, j);
    }
  }
  const auto dense = DenseCounts(net, *counts);
  const std::vector<double> coef = net.KappaCoefficients(10);
  int nonzero = 0;
  for (std::size_t k = 0; k < g.gain_rows.size(); ++k) {
    const int32_t n = g.gain_rows[k];
    double gs = 0.0;
    for (int j = 0; j < net.hidden(); ++j) gs += net.W(n, j) * dv[j];
    // forward over all steps
    std::vector<double> h(10), sp(10);
    double v = o.v_reset;
    for (int t = 0; t < 10; ++t) {
      h[t] = v + (1.0 / o.tau) * (-(v - o.v_reset) + net.Gain(n) * dense[n][t]);
      sp[t] = h[t] >= o.v_threshold ? 1.0 : 0.0;
      v = h[t] * (1 - sp[t]) + o.v_reset * sp[t];
    }
    double dl_dv = 0.0, dg = 0.0;
    for (int t = 9; t >= 0; --t) {
      const double sg = SigmoidSurrogateGrad(h[t] - o.v_threshold, o.surrogate_alpha);
      const double dl_dh = gs * coef[t] * sg + dl_dv * ((1 - sp[t]) + (o.v_reset - h[t]) * sg);
      dg += dl_dh / o.tau * dense[n][t];
      dl_dv = dl_dh * (1 - 1 / o.tau);
    }
    EXPECT_NEAR(g.gain[k], dg, 1e-12 * (1 + std::abs(dg))) << n;
    if (dg != 0.0) ++nonzero;
  }
  EXPECT_GT(nonzero, 5);
}

TEST(SeanNetwork, CopyFromCopiesChangedRows) {
  SeanNetworkOptions o;
  o.hidden = 8;
  o.cell_px = 1;
  SeanNetwork online(o, 6, 5, 1);
  SeanNetwork target(online);
  target.CopyFrom(online);
  SeanGrad g;
  online.ResetGrad(&g);
  for (int r : {3, 17}) {
    double* row = g.Row(r);
    for (int j = 0; j < 8; ++j) row[j] = 0.1 * (j + 1);
  }
  g.head_w.setConstant(0.5);
  online.ApplyGradient(g, 0.2);
  EXPECT_NE(online.W(3, 0), target.W(3, 0));
  target.CopyFrom(online);
  for (int r = 0; r < online.num_rows(); ++r) {
    for (int j = 0; j < 8; ++j) ASSERT_EQ(online.W(r, j), target.W(r, j));
  }
  EXPECT_EQ((online.head_w() - target.head_w()).norm(), 0.0);
}

TEST(SeanCost, CountsMatchTheirDefinition) {
  SeanNetworkOptions o;  // paper head, logistic, M = 128
  SeanWorkload w;
  w.events = 1000;
  w.neuron_steps = 900;
  w.spikes = 400;
  w.kappa_rows = 300;
  w.active_neurons = 350;
  // count 1000 + LIF 7*900 + 400 + LI 2*128*300 + head 2*128*(2+4+1) + 1
  EXPECT_DOUBLE_EQ(SeanForwardOps(o, w), 1000 + 6300 + 400 + 76800 + 1792 + 1);
  // BP: LI+head 78593 + loss 6 + head bwd 8*128 + W grad 2*128*300 + update 2*(128*300 + 256)
  EXPECT_DOUBLE_EQ(SeanBackpropOps(o, w), 76800 + 1793 + 6 + 1024 + 76800 + 2 * (38400 + 256));
  // The paper's 69M: per-pixel 346x260, M = 128, dense forward + gradient + update.
  EXPECT_NEAR(SeanDenseBackpropOps(346 * 260, 128) / 1e6, 69.09, 0.01);
}


// The LI forward and the batch gradient rows are sums in a fixed order (groups of four rows,
// (k0 x0 + k1 x1) + (k2 x2 + k3 x3), then single rows); the vector kernels (AVX-512 if the CPU
// has it) must give exactly the scalar result of that order. hidden 139 = 2 x 64 + 8 + 3 lanes
// covers the wide blocks, the 8-lane block and the scalar tail.
double GroupedSum(double init, const std::vector<int32_t>& idx, const std::vector<double>& kappa,
                  const std::function<double(int32_t)>& x) {
  double acc = init;
  std::size_t k = 0;
  for (; k + 4 <= idx.size(); k += 4) {
    const double a = kappa[k] * x(idx[k]) + kappa[k + 1] * x(idx[k + 1]);
    const double b = kappa[k + 2] * x(idx[k + 2]) + kappa[k + 3] * x(idx[k + 3]);
    acc = acc + (a + b);
  }
  for (; k < idx.size(); ++k) acc = acc + kappa[k] * x(idx[k]);
  return acc;
}

TEST(SeanNetwork, ForwardAndBatchUpdateEqualTheGroupedScalarSums) {
  SeanNetworkOptions o;
  o.cell_px = 4;
  o.hidden = 139;
  o.v_reset = 0.25;
  SeanNetwork net(o, 64, 48, 11);  // 16 x 12 = 192 input neurons
  const int m = net.hidden();
  Rng rng(5);
  std::vector<SeanTrace> traces(3);
  for (std::size_t b = 0; b < traces.size(); ++b) {
    std::vector<int32_t> rows(static_cast<std::size_t>(net.num_rows()));
    for (int r = 0; r < net.num_rows(); ++r) rows[r] = r;
    const std::size_t n = 40 + 4 * b + b;  // 40, 45, 50 rows: with and without a remainder
    for (std::size_t k = 0; k < n; ++k) {
      std::swap(rows[k], rows[k + rng.UniformInt(rows.size() - k)]);
      traces[b].row.push_back(rows[k]);
      traces[b].kappa.push_back(rng.Uniform(0.0, 0.7));
    }
  }
  const SeanNetwork& cnet = net;
  for (const SeanTrace& t : traces) {
    SeanEval e;
    cnet.Evaluate(t, &e);
    for (int j = 0; j < m; ++j) {
      const double ref = GroupedSum(o.v_reset, t.row, t.kappa, [&](int32_t r) { return cnet.W(r, j); });
      ASSERT_EQ(e.v[j], ref) << "j " << j;  // bit-identical
    }
  }
  // The batched forward of a training step equals one Evaluate per trace.
  std::vector<const SeanTrace*> tptr;
  for (const SeanTrace& t : traces) tptr.push_back(&t);
  std::vector<SeanEval> batch(traces.size());
  cnet.EvaluateBatch(tptr.data(), tptr.size(), batch.data());
  for (std::size_t b = 0; b < traces.size(); ++b) {
    SeanEval e;
    cnet.Evaluate(traces[b], &e);
    for (int j = 0; j < m; ++j) ASSERT_EQ(batch[b].v[j], e.v[j]) << "sample " << b << " j " << j;
    EXPECT_EQ(batch[b].act, e.act);
    EXPECT_EQ(batch[b].q, e.q);
  }
  // Batch update: gradient row r = sum_b kappa_br dv_b in sample order, then W -= lr g (no clipping).
  std::vector<double> dv(traces.size() * static_cast<std::size_t>(m));
  for (double& x : dv) x = rng.Uniform(-1.0, 1.0);
  std::vector<const SeanTrace*> ptrs;
  for (const SeanTrace& t : traces) ptrs.push_back(&t);
  const SeanNetwork before = cnet;
  SeanGrad g;
  cnet.ResetGrad(&g);
  const double lr = 0.2;
  net.ApplyBatchUpdate(ptrs, dv, &g, lr, 0.0);
  for (int r = 0; r < cnet.num_rows(); ++r) {
    std::vector<int32_t> samples;
    std::vector<double> kappa;
    for (std::size_t b = 0; b < traces.size(); ++b) {
      for (std::size_t k = 0; k < traces[b].row.size(); ++k) {
        if (traces[b].row[k] == r) {
          samples.push_back(static_cast<int32_t>(b));
          kappa.push_back(traces[b].kappa[k]);
        }
      }
    }
    for (int j = 0; j < m; ++j) {
      const double grad = GroupedSum(0.0, samples, kappa, [&](int32_t b) { return dv[b * m + j]; });
      const double ref = samples.empty() ? before.W(r, j) : before.W(r, j) - lr * grad;
      ASSERT_EQ(cnet.W(r, j), ref) << "row " << r << " j " << j;
    }
  }
}

// SeanPolicy encodes a tick once for both agents (idle 0) and adds each agent's idle row: the
// state must equal the agent's own Encode with its idle value (0 = no idle row).
TEST(SeanNetwork, StateFromSharedEncodingEqualsOwnEncode) {
  SeanNetworkOptions o;
  o.cell_px = 4;
  o.idle_input_ticks = 10;
  SeanNetwork net(o, 48, 40, 3);
  Rng rng(8);
  EventArray ev;
  const int64_t t_end = 20'000'000;
  testing::AppendUniformEvents(&rng, 48, 40, t_end - 10'000'000, t_end, 900, &ev);
  auto counts = std::make_shared<SeanCounts>(net.Count(ev, 0, ev.size(), t_end, 10));
  SeanTrace shared;
  net.Encode(*counts, 0.0, &shared);
  ASSERT_GT(shared.row.size(), 10u);
  for (double idle : {0.0, 0.3, 0.95}) {
    const SeanState own = net.MakeState(counts, idle);
    const SeanState from = net.MakeState(counts, idle, shared);
    EXPECT_EQ(own.trace.row, from.trace.row) << idle;
    EXPECT_EQ(own.trace.kappa, from.trace.kappa) << idle;  // bit-identical
    EXPECT_EQ(own.trace.n_spikes, from.trace.n_spikes);
    EXPECT_EQ(own.trace.n_cell_steps, from.trace.n_cell_steps);
    EXPECT_EQ(from.idle, idle);
    EXPECT_EQ(from.trace.row.size(), shared.row.size() + (idle != 0.0 ? 1u : 0u));
  }
}

}  // namespace
}  // namespace the_sean
