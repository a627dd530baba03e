// SEAN trigger kernels (issue 7): one decision tick (count + 10 x 1 ms LIF/LI steps + head) and
// one training step (batch 32 from a full replay) of one agent, and one full SeanPolicy tick
// (both agents: decide, reward, train), at 346x260 with 1000 and 640x480 with 10000 left events
// per 10 ms tick. Events are uniform over the sensor (the most active cells for a given count,
// so an upper bound) or on moving edges (20 line segments, as a scene's contours produce).
// Args: width, height, events per tick, cell_px (0 = the resolution-dependent default),
// edges (0 uniform, 1 edges).

#include <benchmark/benchmark.h>

#include <cmath>

#include "sean_test_utils.hpp"
#include "the_sean/trigger/sean.hpp"

namespace the_sean {
namespace {

/// Events of one tick on `n_lines` random segments translating across the tick.
void AppendEdgeEvents(Rng* rng, int width, int height, int64_t t0, int64_t t1, int64_t n, int n_lines,
                      EventArray* ev) {
  struct Line {
    double x, y, dx, dy, vx, vy, len;
  };
  std::vector<Line> lines;
  for (int l = 0; l < n_lines; ++l) {
    const double a = rng->Uniform(0, 3.14159265), s = rng->Uniform(-1, 1) * 0.3 * width;
    lines.push_back({rng->Uniform(0, width), rng->Uniform(0, height), std::cos(a), std::sin(a), s * std::sin(a),
                     -s * std::cos(a), rng->Uniform(0.1, 0.4) * width});
  }
  std::vector<int64_t> ts(static_cast<std::size_t>(n));
  for (auto& t : ts) t = t0 + 1 + static_cast<int64_t>(rng->UniformInt(static_cast<uint64_t>(t1 - t0)));
  std::sort(ts.begin(), ts.end());
  for (int64_t t : ts) {
    const Line& l = lines[rng->UniformInt(lines.size())];
    const double tau = double(t - t0) / double(t1 - t0), u = rng->Uniform(-0.5, 0.5) * l.len;
    const int x = static_cast<int>(l.x + l.vx * tau + u * l.dx), y = static_cast<int>(l.y + l.vy * tau + u * l.dy);
    ev->push_back(static_cast<uint16_t>(((x % width) + width) % width), static_cast<uint16_t>(((y % height) + height) % height),
                  t, static_cast<uint8_t>(rng->UniformInt(2)));
  }
}

struct Ticks {
  std::vector<EventArray> events;
  std::vector<int64_t> t_end;
};

Ticks MakeTicks(int width, int height, int64_t n, bool edges, int count) {
  Ticks k;
  Rng rng(1234);
  int64_t t = 0;
  for (int i = 0; i < count; ++i) {
    EventArray ev;
    const int64_t m = testing::Poisson(&rng, double(n));
    if (edges) {
      AppendEdgeEvents(&rng, width, height, t, t + 10'000'000, m, 20, &ev);
    } else {
      testing::AppendUniformEvents(&rng, width, height, t, t + 10'000'000, m, &ev);
    }
    t += 10'000'000;
    k.events.push_back(std::move(ev));
    k.t_end.push_back(t);
  }
  return k;
}

SeanNetworkOptions NetOptions(const benchmark::State& st) {
  SeanNetworkOptions o;
  o.cell_px = static_cast<int>(st.range(3));
  return o;
}

void BM_SeanDecisionTick(benchmark::State& st) {
  const int w = static_cast<int>(st.range(0)), h = static_cast<int>(st.range(1));
  const Ticks ticks = MakeTicks(w, h, st.range(2), st.range(4) != 0, 32);
  SeanAgent agent(NetOptions(st), SeanLearnOptions{}, w, h, 1);
  std::size_t i = 0;
  double rows = 0, ops = 0;
  for (auto _ : st) {
    const std::size_t k = i++ % ticks.events.size();
    auto counts = std::make_shared<SeanCounts>(
        agent.network().Count(ticks.events[k], 0, ticks.events[k].size(), ticks.t_end[k], 10));
    const auto s = agent.MakeState(counts);
    const SeanAgentDecision d = agent.Greedy(*s);
    benchmark::DoNotOptimize(d);
    rows += double(s->trace.row.size());
    SeanWorkload wl{counts->n_events, s->trace.n_cell_steps, s->trace.n_spikes, int64_t(s->trace.row.size()),
                    int64_t(counts->active())};
    ops += SeanForwardOps(agent.network().options(), wl);
  }
  st.counters["N"] = agent.network().num_inputs();
  st.counters["kappa_rows"] = benchmark::Counter(rows, benchmark::Counter::kAvgIterations);
  st.counters["OPs"] = benchmark::Counter(ops, benchmark::Counter::kAvgIterations);
}

// Input counting alone (SeanInputLayout::Count): per-event cost of a decision's encoding.
void BM_SeanCount(benchmark::State& st) {
  const int w = static_cast<int>(st.range(0)), h = static_cast<int>(st.range(1));
  const Ticks ticks = MakeTicks(w, h, st.range(2), st.range(4) != 0, 32);
  const SeanInputLayout layout(NetOptions(st), w, h);
  std::size_t i = 0;
  int64_t events = 0;
  for (auto _ : st) {
    const std::size_t k = i++ % ticks.events.size();
    const SeanCounts c = layout.Count(ticks.events[k], 0, ticks.events[k].size(), ticks.t_end[k], 10);
    benchmark::DoNotOptimize(c.step.data());
    events += c.n_events;
  }
  st.counters["events/s"] = benchmark::Counter(double(events), benchmark::Counter::kIsRate);
}

void BM_SeanTrainStep(benchmark::State& st) {
  const int w = static_cast<int>(st.range(0)), h = static_cast<int>(st.range(1));
  const Ticks ticks = MakeTicks(w, h, st.range(2), st.range(4) != 0, 128);
  SeanAgent agent(NetOptions(st), SeanLearnOptions{}, w, h, 1);
  // fill the replay (capacity 100 / 10 by resolution) with real transitions
  for (std::size_t k = 0; k < ticks.events.size(); ++k) {
    auto counts = std::make_shared<SeanCounts>(
        agent.network().Count(ticks.events[k], 0, ticks.events[k].size(), ticks.t_end[k], 10));
    const auto d = agent.Decide(agent.MakeState(counts));
    agent.Reward(d.on ? 1.0 : 0.0, d.on);
  }
  double ops = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(agent.TrainStep());
    ops += agent.last_train_ops();
  }
  st.counters["N"] = agent.network().num_inputs();
  st.counters["replay"] = double(agent.replay().size());
  st.counters["OPs"] = benchmark::Counter(ops, benchmark::Counter::kAvgIterations);
}

void BM_SeanPolicyTick(benchmark::State& st) {
  const int w = static_cast<int>(st.range(0)), h = static_cast<int>(st.range(1));
  const Ticks ticks = MakeTicks(w, h, st.range(2), st.range(4) != 0, 64);
  SeanOptions so;
  so.network = NetOptions(st);
  if (st.range(5) > 0) so.learning.train_every_ticks = static_cast<int>(st.range(5));
  SeanPolicy policy(so, SeanScope::kBoth, FixedRateOptions{}, PolicyContext{w, h, 1});
  int64_t tick = 0;
  auto run_tick = [&]() {
    const std::size_t k = static_cast<std::size_t>(tick) % ticks.events.size();
    TickInput in;
    in.t_ns = ticks.t_end[k];  // the tick set repeats with its own timestamps
    in.tick_index = tick++;
    in.events = &ticks.events[k];
    in.end = ticks.events[k].size();
    in.events_in_tick = 2 * int64_t(in.end);
    in.n_active_window = 3 * int64_t(in.end);
    in.initialized = true;
    const TriggerDecision d = policy.Decide(in);
    TickOutcome o;
    o.mapped = d.map;
    o.n_bm = d.map ? 800 : 0;
    o.tracked = d.track;
    o.i_track = d.track ? 3.0 : 0.0;
    benchmark::DoNotOptimize(policy.Observe(in, d, o));
  };
  for (int k = 0; k < 128; ++k) run_tick();  // replay full, training on
  const SeanCostTotals c0 = policy.cost();
  for (auto _ : st) run_tick();
  const SeanCostTotals c1 = policy.cost();
  st.counters["OPs"] = benchmark::Counter(c1.forward_ops + c1.train_ops - c0.forward_ops - c0.train_ops,
                                          benchmark::Counter::kAvgIterations);
}

void Args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h", "events", "cell_px", "edges"});
  for (int edges : {0, 1}) {
    for (int cell : {0, 1, 4, 8, 16}) {
      b->Args({346, 260, 1000, cell, edges});
      b->Args({640, 480, 10000, cell, edges});
    }
  }
  b->Unit(benchmark::kMillisecond);
}

// Policy ticks: the sizes with the defaults (train 0 = learning.train_every_ticks
// default), then the twins' left-event rates per 10 ms tick (rpg_desk ~6000, mvsec ~5000,
// dsec ~20000, edges) against cell_px and train_every_ticks, to choose the defaults
// (results/sean/README.md).
void PolicyArgs(benchmark::internal::Benchmark* b) {
  b->ArgNames({"w", "h", "events", "cell_px", "edges", "train"});
  for (int edges : {0, 1}) {
    b->Args({346, 260, 1000, 0, edges, 0});
    b->Args({640, 480, 10000, 0, edges, 0});
  }
  for (int cell : {8, 16, 24, 32}) {
    for (int train : {1, 5, 10}) {
      b->Args({240, 180, 6000, cell, 1, train});
      b->Args({346, 260, 5000, cell, 1, train});
      b->Args({640, 480, 20000, cell, 1, train});
    }
  }
  b->Unit(benchmark::kMillisecond);
}

BENCHMARK(BM_SeanDecisionTick)->Apply(Args);
BENCHMARK(BM_SeanTrainStep)->Apply(Args);
BENCHMARK(BM_SeanCount)->ArgNames({"w", "h", "events", "cell_px", "edges"})
    ->Args({346, 260, 5000, 32, 1})->Args({640, 480, 64000, 32, 1})->Args({640, 480, 64000, 16, 1})
    ->Args({640, 480, 64000, 32, 0})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SeanPolicyTick)->Apply(PolicyArgs);

}  // namespace
}  // namespace the_sean
