#pragma once
/// \file
/// SeanPolicy: the THE-SEAN trigger policy, a mapping SEAN and a tracking SEAN on the decision
/// ticks (paper section IV). sean_scope (Table III ablation) selects which decisions the agents
/// take; the others follow FixedRatePolicy.
///
/// Per tick:
///   Decide   ticks without events trigger nothing and are not learning steps (as the fixed-rate
///            policy). Otherwise the left events of the tick, split into tick/step network steps,
///            form one state (counts shared by both agents). The mapping agent decides on every
///            such tick (its action is the initialisation attempt while the estimator is not
///            initialised); the tracking agent only while initialised (tracking needs a map).
///   Observe  the reward of each agent's *executed* action (outcome.mapped / outcome.tracked; the
///            stored action is what ran, which can differ from the decision) from sean_reward.hpp;
///            the transition completes at the agent's next decision.
/// Safety rule (off by default): max_idle_ticks_* forces ON after that many idle decisions.

#include <memory>
#include <string>

#include "the_sean/trigger/policies.hpp"
#include "the_sean/trigger/sean_agent.hpp"
#include "the_sean/trigger/sean_reward.hpp"

namespace the_sean {

/// Accumulated analytic OPs (sean_cost.hpp) of both agents.
struct SeanCostTotals {
  int64_t decisions = 0;       ///< agent decisions (forward passes)
  int64_t train_steps = 0;     ///< training steps
  double forward_ops = 0.0;    ///< sum over decisions
  double train_ops = 0.0;      ///< sum over training steps
};

class SeanPolicy : public TriggerPolicy {
 public:
  SeanPolicy(const SeanOptions& options, SeanScope scope, const FixedRateOptions& fixed,
             const PolicyContext& context);
  std::string name() const override { return "sean"; }
  TriggerDecision Decide(const TickInput& in) override;
  TickLearning Observe(const TickInput& in, const TriggerDecision& decision, const TickOutcome& outcome) override;

  const SeanAgent* map_agent() const { return map_.get(); }
  const SeanAgent* track_agent() const { return track_.get(); }
  const SeanCostTotals& cost() const { return cost_; }

 private:
  double IdleInput(int64_t idle_ticks) const;
  void Account(const SeanAgent& a);

  SeanOptions options_;
  SeanScope scope_;
  FixedRatePolicy fixed_;
  std::unique_ptr<SeanInputLayout> counter_;  // turns the tick's events into counts
  std::unique_ptr<SeanAgent> map_, track_;
  SeanMapReward map_reward_;
  SeanTrackReward track_reward_;
  SeanCostTotals cost_;
  int steps_ = 0;
  // decisions of the current tick awaiting Observe
  int64_t map_tick_ = -1, track_tick_ = -1;
  bool map_init_phase_ = false;
  bool was_initialized_ = false;
  int64_t idle_map_ = 0, idle_track_ = 0;
};

}  // namespace the_sean
