#pragma once
/// \file
/// Helpers of the SEAN tests: synthetic event streams and a dense, step-by-step reference of the
/// paper's network equations (eqs. 5-11), written independently of the sparse implementation.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/trigger/sean_network.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean::testing {

/// Poisson(mean) by inversion (mean < ~700) or a rounded normal approximation above.
inline int64_t Poisson(Rng* rng, double mean) {
  if (mean > 700.0) {
    const double x = std::round(mean + std::sqrt(mean) * rng->Normal());
    return x < 0 ? 0 : static_cast<int64_t>(x);
  }
  const double l = std::exp(-mean);
  int64_t k = 0;
  double p = 1.0;
  for (;;) {
    p *= rng->Uniform();
    if (p <= l) return k;
    ++k;
  }
}

/// Appends `n` events with uniform pixels, polarities and times in (t0, t1], time-sorted.
inline void AppendUniformEvents(Rng* rng, int width, int height, int64_t t0, int64_t t1, int64_t n, EventArray* ev) {
  std::vector<int64_t> ts(static_cast<std::size_t>(n));
  for (auto& t : ts) t = t0 + 1 + static_cast<int64_t>(rng->UniformInt(static_cast<uint64_t>(t1 - t0)));
  std::sort(ts.begin(), ts.end());
  for (int64_t t : ts) {
    ev->push_back(static_cast<uint16_t>(rng->UniformInt(width)), static_cast<uint16_t>(rng->UniformInt(height)), t,
                  static_cast<uint8_t>(rng->UniformInt(2)));
  }
}

/// Dense reference of one window: counts[i][t] for all N neurons, gains g[i]. Returns the LI
/// voltages after T steps, simulating eqs. 5-9 step by step for every neuron.
inline Eigen::VectorXd ReferenceLiVoltages(const SeanNetwork& net, const std::vector<std::vector<double>>& counts,
                                           int steps, std::vector<std::vector<double>>* spikes = nullptr) {
  const SeanNetworkOptions& o = net.options();
  const int n = net.num_inputs(), m = net.hidden();
  std::vector<double> v_lif(static_cast<std::size_t>(n), o.v_reset);
  Eigen::VectorXd v_li = Eigen::VectorXd::Constant(m, o.v_reset);
  if (spikes) spikes->assign(static_cast<std::size_t>(n), std::vector<double>(static_cast<std::size_t>(steps), 0.0));
  for (int t = 0; t < steps; ++t) {
    Eigen::VectorXd input = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < n; ++i) {
      const double e = net.Gain(i) * counts[i][t];
      const double h = v_lif[i] + (1.0 / o.tau) * (-(v_lif[i] - o.v_reset) + e);
      const double s = (h - o.v_threshold >= 0.0) ? 1.0 : 0.0;
      v_lif[i] = h * (1.0 - s) + o.v_reset * s;
      if (spikes) (*spikes)[i][t] = s;
      if (s != 0.0) {
        for (int j = 0; j < m; ++j) input[j] += net.W(i, j) * s;
      }
    }
    v_li = v_li + (1.0 / o.tau_li) * (-(v_li.array() - o.v_reset).matrix() + input);
  }
  return v_li;
}

/// Q values {OFF, ON} of the paper head / dense head from LI voltages.
inline std::array<double, 2> ReferenceQ(const SeanNetwork& net, const Eigen::VectorXd& v) {
  const SeanNetworkOptions& o = net.options();
  auto act = [&](double x) { return o.activation == SeanActivation::kLogistic ? 1.0 / (1.0 + std::exp(-x)) : std::max(0.0, x); };
  std::array<double, 2> q{0.0, 0.0};
  for (int a = 0; a < 2; ++a) {
    if (o.head == SeanHead::kPaper) {
      for (int j = 0; j < net.hidden(); ++j) q[a] += act(net.head_w()(a, j) * v[j] + net.head_b()(a, j));
    } else {
      q[a] = net.head_b()(a, 0);
      for (int j = 0; j < net.hidden(); ++j) q[a] += net.head_w()(a, j) * act(v[j]);
    }
  }
  return q;
}

/// Dense counts [N][T] of a sparse SeanCounts.
inline std::vector<std::vector<double>> DenseCounts(const SeanNetwork& net, const SeanCounts& c) {
  std::vector<std::vector<double>> d(static_cast<std::size_t>(net.num_inputs()),
                                     std::vector<double>(static_cast<std::size_t>(c.steps), 0.0));
  for (std::size_t k = 0; k < c.active(); ++k) {
    for (int32_t e = c.offset[k]; e < c.offset[k + 1]; ++e) d[c.neuron[k]][c.step[e]] += c.count[e];
  }
  return d;
}

}  // namespace the_sean::testing

namespace the_sean::testing {

/// Synthetic stream of 10 ms ticks of uniform Poisson events whose rate alternates between a
/// high and a low level in segments of 5..30 ticks.
class ToyRateStream {
 public:
  ToyRateStream(uint64_t seed, int width, int height, double high_per_tick, double low_per_tick)
      : rng_(seed), width_(width), height_(height), high_(high_per_tick), low_(low_per_tick) {}
  /// Events of the next tick in (t_end - 10 ms, t_end]; returns whether the rate is high.
  bool Next(EventArray* ev, int64_t* t_end) {
    if (left_ == 0) {
      high_now_ = !high_now_;
      left_ = 5 + static_cast<int>(rng_.UniformInt(26));
    }
    --left_;
    ev->clear();
    const int64_t n = Poisson(&rng_, high_now_ ? high_ : low_);
    AppendUniformEvents(&rng_, width_, height_, t_, t_ + 10'000'000, n, ev);
    t_ += 10'000'000;
    *t_end = t_;
    return high_now_;
  }

 private:
  Rng rng_;
  int width_, height_;
  double high_, low_;
  int64_t t_ = 0;
  int left_ = 0;
  bool high_now_ = false;
};

}  // namespace the_sean::testing
