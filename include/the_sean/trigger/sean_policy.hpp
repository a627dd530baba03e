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
#include <vector>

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

  const SeanAgent* map_agent() const { return map_.agent.get(); }
  const SeanAgent* track_agent() const { return track_.agent.get(); }
  const SeanCostTotals& cost() const { return cost_; }
  /// Wall time [ns] of each training step of the last Decide (0-2 entries, one per agent that trained).
  const std::vector<int64_t>& last_train_ns() const { return last_train_ns_; }

 private:
  /// One agent with its bookkeeping between Decide and Observe.
  struct Slot {
    std::unique_ptr<SeanAgent> agent;  ///< null if sean_scope leaves this decision to FixedRate
    int max_idle_ticks = 0;            ///< safety rule: force ON after this many idle decisions (0 = off)
    int64_t idle = 0;                  ///< decisions since the last executed ON
    int64_t tick = -1;                 ///< tick of the decision awaiting Observe (-1 = none)
  };

  double IdleInput(int64_t idle_ticks) const;
  void Account(const SeanAgent& a);
  /// The agent's decision on the tick's shared counts; fills `info`, returns the action.
  bool DecideAgent(Slot* slot, const std::shared_ptr<SeanCounts>& counts, int64_t tick_index,
                   AgentDecisionInfo* info);
  /// The tick's LIF encoding (idle 0), shared by both agents: same input layer and options, and
  /// fixed gains (no learn_input_gain), so Encode gives both the same trace but for the idle row.
  bool share_encoding_ = false;
  bool encoded_ = false;
  SeanTrace encoded_trace_;
  /// Whether the slot's agent decided on this tick and awaits its reward.
  static bool Awaits(const Slot& slot, int64_t tick_index);
  /// Gives the agent the reward r (and the counterfactual OFF reward r_off) of the executed action.
  void Learn(Slot* slot, double r, bool executed, double r_off, AgentLearningInfo* info);

  SeanOptions options_;
  SeanScope scope_;
  FixedRatePolicy fixed_;
  std::unique_ptr<SeanInputLayout> counter_;  // turns the tick's events into counts
  Slot map_, track_;
  SeanMapReward map_reward_;
  SeanTrackReward track_reward_;
  SeanCostTotals cost_;
  std::vector<int64_t> last_train_ns_;
  int steps_ = 0;
  bool map_init_phase_ = false;  // the mapping decision awaiting Observe was an initialisation attempt
  bool was_initialized_ = false;
};

}  // namespace the_sean
