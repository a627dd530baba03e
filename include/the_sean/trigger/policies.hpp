#pragma once
/// \file
/// The trigger policies and their options: fixed rate (ESVO, ESVO2 w/o IMU), a non-learning
/// event-count baseline, and SEAN (the paper's spiking Q-network agents, trigger/sean.hpp).

#include <memory>
#include <string>

#include "the_sean/trigger/sean_options.hpp"
#include "the_sean/trigger/trigger_policy.hpp"
#include "the_sean/util/config.hpp"

namespace the_sean {

enum class PolicyKind { kFixed, kEventCount, kSean };
const EnumNames<PolicyKind>& PolicyKindNames();  // fixed|event_count|sean

/// Which decisions SEAN takes (ablation, paper Table III); the others follow the fixed rate.
enum class SeanScope { kBoth, kMap, kTrack, kNone };
const EnumNames<SeanScope>& SeanScopeNames();  // both|map|track|none

struct FixedRateOptions {
  static constexpr bool kIsOptions = true;
  int track_every_ticks = 1;  ///< track at every k-th tick (1 -> 100 Hz at 10 ms ticks)
  int map_every_ticks = 5;    ///< map at every k-th tick (5 -> 20 Hz)

  template <class V>
  void Visit(V& v) {
    v("track_every_ticks", track_every_ticks);
    v("map_every_ticks", map_every_ticks);
  }
  void Check(const std::string& path) const;
};

/// Non-learning adaptive baseline: trigger once enough events arrived since the last trigger.
struct EventCountOptions {
  static constexpr bool kIsOptions = true;
  int64_t track_events = 1000;   ///< left events since the last tracking [events]
  int64_t map_events = 5000;     ///< left events since the last mapping [events]
  int max_idle_ticks = 0;        ///< force a trigger after this many idle ticks (0 = never)

  template <class V>
  void Visit(V& v) {
    v("track_events", track_events);
    v("map_events", map_events);
    v("max_idle_ticks", max_idle_ticks);
  }
  void Check(const std::string& path) const;
};

struct TriggerOptions {
  static constexpr bool kIsOptions = true;
  PolicyKind policy = PolicyKind::kFixed;  ///< fixed|event_count|sean
  SeanScope sean_scope = SeanScope::kBoth; ///< with policy sean: both|map|track|none
  FixedRateOptions fixed;
  EventCountOptions event_count;
  SeanOptions sean;

  template <class V>
  void Visit(V& v) {
    v.Enum("policy", policy, PolicyKindNames());
    v.Enum("sean_scope", sean_scope, SeanScopeNames());
    v("fixed", fixed);
    v("event_count", event_count);
    v("sean", sean);
  }
  void Check(const std::string& path) const {}
};

/// Context a policy is built for.
struct PolicyContext {
  int sensor_width = 0;
  int sensor_height = 0;
  uint64_t seed = 0;
};

std::unique_ptr<TriggerPolicy> MakeTriggerPolicy(const TriggerOptions& options, const PolicyContext& context);

/// Fixed-rate policy (ESVO's 100 Hz tracking / 20 Hz mapping timers on 10 ms ticks). Ticks without
/// new events do not trigger.
class FixedRatePolicy : public TriggerPolicy {
 public:
  explicit FixedRatePolicy(const FixedRateOptions& options) : options_(options) {}
  std::string name() const override { return "fixed"; }
  TriggerDecision Decide(const TickInput& in) override;
  TickLearning Observe(const TickInput&, const TriggerDecision&, const TickOutcome&) override { return {}; }

 private:
  FixedRateOptions options_;
};

class EventCountPolicy : public TriggerPolicy {
 public:
  explicit EventCountPolicy(const EventCountOptions& options) : options_(options) {}
  std::string name() const override { return "event_count"; }
  TriggerDecision Decide(const TickInput& in) override;
  TickLearning Observe(const TickInput&, const TriggerDecision&, const TickOutcome&) override { return {}; }

 private:
  EventCountOptions options_;
  int64_t since_track_ = 0, since_map_ = 0;
  int idle_track_ = 0, idle_map_ = 0;
};

}  // namespace the_sean
