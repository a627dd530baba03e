#include "the_sean/trigger/policies.hpp"

#include "the_sean/trigger/sean_policy.hpp"

namespace the_sean {

const EnumNames<PolicyKind>& PolicyKindNames() {
  static const EnumNames<PolicyKind> names = {
      {PolicyKind::kFixed, "fixed"}, {PolicyKind::kEventCount, "event_count"}, {PolicyKind::kSean, "sean"}};
  return names;
}

const EnumNames<SeanScope>& SeanScopeNames() {
  static const EnumNames<SeanScope> names = {
      {SeanScope::kBoth, "both"}, {SeanScope::kMap, "map"}, {SeanScope::kTrack, "track"}, {SeanScope::kNone, "none"}};
  return names;
}

void FixedRateOptions::Check(const std::string& path) const {
  TSB_CHECK_GE(path, track_every_ticks, 1);
  TSB_CHECK_GE(path, map_every_ticks, 1);
}

void EventCountOptions::Check(const std::string& path) const {
  TSB_CHECK_GE(path, track_events, 1);
  TSB_CHECK_GE(path, map_events, 1);
  TSB_CHECK_GE(path, max_idle_ticks, 0);
}

TriggerDecision FixedRatePolicy::Decide(const TickInput& in) {
  TriggerDecision d;
  if (in.events_in_tick == 0) return d;
  d.track = (in.tick_index % options_.track_every_ticks) == options_.track_every_ticks - 1;
  d.map = (in.tick_index % options_.map_every_ticks) == options_.map_every_ticks - 1;
  return d;
}

TriggerDecision EventCountPolicy::Decide(const TickInput& in) {
  TriggerDecision d;
  const int64_t n = static_cast<int64_t>(in.end - in.begin);
  since_track_ += n;
  since_map_ += n;
  ++idle_track_;
  ++idle_map_;
  if (in.events_in_tick == 0) return d;
  const bool force_t = options_.max_idle_ticks > 0 && idle_track_ >= options_.max_idle_ticks;
  const bool force_m = options_.max_idle_ticks > 0 && idle_map_ >= options_.max_idle_ticks;
  if (since_track_ >= options_.track_events || force_t) {
    d.track = true;
    since_track_ = 0;
    idle_track_ = 0;
  }
  if (since_map_ >= options_.map_events || force_m || !in.initialized) {
    d.map = !in.initialized ? (since_map_ >= options_.map_events / 5 || force_m) : true;
    if (d.map) {
      since_map_ = 0;
      idle_map_ = 0;
    }
  }
  return d;
}

std::unique_ptr<TriggerPolicy> MakeTriggerPolicy(const TriggerOptions& options, const PolicyContext& context) {
  switch (options.policy) {
    case PolicyKind::kFixed:
      return std::make_unique<FixedRatePolicy>(options.fixed);
    case PolicyKind::kEventCount:
      return std::make_unique<EventCountPolicy>(options.event_count);
    case PolicyKind::kSean:
      return std::make_unique<SeanPolicy>(options.sean, options.sean_scope, options.fixed, context);
  }
  TSB_THROW(InternalError, "unknown trigger policy kind {}", static_cast<int>(options.policy));
}

}  // namespace the_sean
