#pragma once
/// \file
/// One SEAN agent: the spiking Q-network with online Q-learning from experience replay
/// (paper section IV-B/IV-D, table "Parameter Settings").
///
/// Per decision tick: Decide(s_t) first completes the pending transition (s_{t-1}, a_{t-1},
/// r_{t-1}, s_t) (its reward was given by Reward() after the estimator ran), stores it, runs one
/// training step (every train_every_ticks-th decision), then picks a_t epsilon-greedily from the
/// online network. Training step:
///   batch of B indices, uniform with replacement while the buffer holds < B transitions, else
///   without replacement; duplicates are evaluated once and weighted by their multiplicity (exact);
///   r' = (1 - discount) q_zero + reward_scale r           (policy-invariant affine reward map)
///        with q_zero = M/2 for the paper head by default (its output at zero weights)
///   y  = r' + discount max_a' Q_target(s', a')            (y = r' with discount 0)
///   L  = (1/B) sum_b l(Q(s_b, a_b) - y_b),  l = Huber(delta) or squared error
///   theta <- theta - lr clip(grad L)                      (global L2 norm clip)
/// epsilon_k (k = decisions before this one, or training steps so far: learning.epsilon_clock)
/// follows SeanLearnOptions; the target network is copied
/// from the online one every target_sync_steps training steps (only rows that changed are copied).
/// Everything is deterministic given the seed (util/rng.hpp Rng).

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "the_sean/trigger/sean_network.hpp"
#include "the_sean/trigger/sean_options.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {

struct SeanTransition {
  std::shared_ptr<const SeanState> s, s_next;
  int action = 0;         ///< 1 = ON (trigger), 0 = OFF, as executed
  double reward = 0.0;    ///< r as given to Reward() (before the affine map)
  /// Counterfactual OFF reward of an executed ON (learning.off_counterfactual), NaN if none: the
  /// paper's OFF rewards (gamma N(t_last) - lambda_e N_e + R_idle, -alpha) need no estimator run, so
  /// they are known on ON ticks too; Q_OFF(s) is then also regressed on it.
  double reward_off = std::numeric_limits<double>::quiet_NaN();
};

/// Ring buffer of transitions (oldest overwritten).
class SeanReplay {
 public:
  explicit SeanReplay(int capacity);
  void Push(SeanTransition t);
  std::size_t size() const { return items_.size(); }
  int capacity() const { return capacity_; }
  /// i-th stored transition, 0 = oldest.
  const SeanTransition& at(std::size_t i) const;
  /// `batch` indices into [0, size()): i.i.d. uniform (with replacement) if size() < batch, else a
  /// uniform subset without replacement (partial Fisher-Yates). Requires size() > 0.
  void Sample(int batch, Rng* rng, std::vector<int>* indices) const;

 private:
  int capacity_;
  std::size_t head_ = 0;  // position of the oldest once full
  std::vector<SeanTransition> items_;
};

/// Paper rule for the replay capacity: 100 up to 346x260 pixels, 10 above (0 in options = this).
int SeanDefaultReplayCapacity(int width, int height);

/// Exploration rate after k training steps.
double SeanEpsilon(const SeanLearnOptions& o, int64_t training_steps);

/// Loss value and derivative of one TD error.
double SeanLoss(const SeanLearnOptions& o, double td, double* dloss_dtd);

struct SeanAgentDecision {
  bool on = false;
  double q_on = 0.0, q_off = 0.0;
  double epsilon = 0.0;
  bool explored = false;  ///< the random branch of epsilon-greedy chose the action
  bool forced = false;    ///< the caller forced ON (safety rule)
};

class SeanAgent {
 public:
  SeanAgent(const SeanNetworkOptions& network, const SeanLearnOptions& learning, int width, int height,
            uint64_t seed);

  /// See the file comment. `force_on` overrides the choice (recorded as not explored).
  SeanAgentDecision Decide(std::shared_ptr<const SeanState> state, bool force_on = false);
  /// Reward of the last decision; `executed_on` is the action the estimator actually executed.
  /// `reward_off`: the counterfactual OFF reward of an executed ON (used iff finite and
  /// learning.off_counterfactual).
  void Reward(double reward, bool executed_on, double reward_off = std::numeric_limits<double>::quiet_NaN());
  /// Greedy evaluation without side effects on learning (no pending transition, no RNG draw).
  SeanAgentDecision Greedy(const SeanState& state) const;

  /// One training step on the current buffer (Decide calls it); returns the batch loss.
  double TrainStep();
  /// Batch loss and its gradient for the given replay indices (no parameter change).
  double BatchLossAndGradient(const std::vector<int>& indices, SeanGrad* grad);

  SeanNetwork& network() { return *online_; }
  const SeanNetwork& network() const { return *online_; }
  const SeanNetwork* target() const { return target_.get(); }
  const SeanReplay& replay() const { return replay_; }
  const SeanLearnOptions& learning() const { return learn_; }
  int64_t training_steps() const { return train_steps_; }
  /// Q value of a zero reward (q_zero, or M/2 for the paper head and 0 for the dense head if < 0).
  double QZero() const;
  /// Exploration rate of the next decision: k = decisions so far or training steps so far
  /// (learning.epsilon_clock).
  double epsilon() const {
    switch (learn_.epsilon_clock) {
      case SeanEpsilonClock::kDecision: return SeanEpsilon(learn_, decisions_);
      case SeanEpsilonClock::kTrainingStep: return SeanEpsilon(learn_, train_steps_);
      case SeanEpsilonClock::kNetworkStep: break;
    }
    return SeanEpsilon(learn_, network_steps_);
  }
  /// Network time steps (SeanCounts::steps) of the decisions so far.
  int64_t network_steps() const { return network_steps_; }
  int64_t decisions() const { return decisions_; }
  /// Loss of the training step run by the last Decide (NaN if it did not train).
  double last_loss() const { return last_loss_; }
  /// Analytic OPs (sean_cost.hpp) of the last Decide's forward pass and training step.
  double last_forward_ops() const { return last_forward_ops_; }
  double last_train_ops() const { return last_train_ops_; }
  /// Wall time of the training step of the last Decide [ns] (0 if none; never affects results).
  int64_t last_train_ns() const { return last_train_ns_; }
  /// Reuse, in a training step, the forward pass a decision computed on the same state under the
  /// same parameters (no input-gain learning): bit-identical to re-evaluating, on by default; off
  /// only for the test that checks exactly that.
  void set_reuse_decision_evals(bool on) { reuse_evals_ = on; }
  /// Forward passes of training steps taken from decisions so far (diagnostics).
  int64_t reused_evals() const { return reused_evals_; }
  /// Shared counts -> this agent's state (Encode with its gains).
  std::shared_ptr<const SeanState> MakeState(std::shared_ptr<const SeanCounts> counts, double idle = 0.0) const;
  /// The same from a shared encoding (SeanNetwork::MakeState with `encoded`).
  std::shared_ptr<const SeanState> MakeState(std::shared_ptr<const SeanCounts> counts, double idle,
                                             const SeanTrace& encoded) const {
    return std::make_shared<const SeanState>(online_->MakeState(std::move(counts), idle, encoded));
  }

 private:
  // Forward + head backward of the distinct samples of a batch: loss, head/gain gradient in
  // `grad`, batch_traces_ / batch_dv_ for the W part.
  double ForwardBatch(const std::vector<int>& indices, SeanGrad* grad, bool use_decision_evals = false);
  /// Forward pass of `s` computed by a decision under the current parameters, or null.
  const SeanEval* DecisionEval(const SeanState* s) const;

  /// A decision's forward pass, valid while the network's version() equals `version`.
  struct DecisionEvalSlot {
    std::shared_ptr<const SeanState> state;  // kept alive so that its address is not reused
    uint64_t version = 0;
    SeanEval eval;
  };

  SeanLearnOptions learn_;
  std::unique_ptr<SeanNetwork> online_, target_;
  SeanReplay replay_;
  Rng rng_;
  int64_t train_steps_ = 0;
  int64_t decisions_ = 0;
  int64_t network_steps_ = 0;
  double last_loss_;
  double last_forward_ops_ = 0.0, last_train_ops_ = 0.0;
  int64_t last_train_ns_ = 0;
  // pending transition
  std::shared_ptr<const SeanState> pending_s_;
  int pending_action_ = 0;
  double pending_reward_ = 0.0;
  double pending_reward_off_ = std::numeric_limits<double>::quiet_NaN();
  bool pending_has_reward_ = false;
  // scratch
  SeanGrad grad_;
  SeanEval eval_, eval_tgt_;
  SeanTrace trace_scratch_;
  SeanLifTape tape_;
  std::vector<const SeanTrace*> batch_traces_;
  std::vector<SeanTrace> batch_trace_store_;  // re-encoded traces (learn_input_gain)
  std::vector<double> batch_dv_;
  bool reuse_evals_ = true;
  int64_t reused_evals_ = 0;
  std::vector<DecisionEvalSlot> decision_evals_;  // ring of the last decisions' forward passes
  std::size_t decision_next_ = 0;
  std::vector<int> sorted_;  // ForwardBatch scratch
  std::vector<const SeanEval*> batch_eval_ptr_;
  std::vector<const SeanTrace*> batch_eval_traces_;
  std::vector<std::size_t> batch_eval_slot_;
  std::vector<SeanEval> batch_evals_;
};

}  // namespace the_sean
