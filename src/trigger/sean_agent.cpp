#include "the_sean/trigger/sean_agent.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "the_sean/trigger/sean_cost.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/timer.hpp"

namespace the_sean {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

SeanWorkload WorkloadOf(const SeanState& s, const SeanTrace& trace) {
  SeanWorkload w;
  w.events = s.counts ? s.counts->n_events : 0;
  w.neuron_steps = trace.n_cell_steps;
  w.spikes = trace.n_spikes;
  w.kappa_rows = static_cast<int64_t>(trace.row.size());
  w.active_neurons = s.counts ? static_cast<int64_t>(s.counts->active()) : 0;
  return w;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Replay

SeanReplay::SeanReplay(int capacity) : capacity_(capacity) {
  TSB_ENSURE(capacity >= 1, ConfigError, "SEAN replay capacity {} must be >= 1", capacity);
  items_.reserve(static_cast<std::size_t>(capacity));
}

void SeanReplay::Push(SeanTransition t) {
  if (items_.size() < static_cast<std::size_t>(capacity_)) {
    items_.push_back(std::move(t));
  } else {
    items_[head_] = std::move(t);
    head_ = (head_ + 1) % items_.size();
  }
}

const SeanTransition& SeanReplay::at(std::size_t i) const { return items_[(head_ + i) % items_.size()]; }

void SeanReplay::Sample(int batch, Rng* rng, std::vector<int>* indices) const {
  TSB_ASSERT(!items_.empty() && batch >= 1);
  const int n = static_cast<int>(items_.size());
  indices->clear();
  if (n < batch) {
    for (int b = 0; b < batch; ++b) indices->push_back(static_cast<int>(rng->UniformInt(n)));
    return;
  }
  std::vector<int> pool(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) pool[i] = i;
  for (int b = 0; b < batch; ++b) {
    const int j = b + static_cast<int>(rng->UniformInt(static_cast<uint64_t>(n - b)));
    std::swap(pool[b], pool[j]);
    indices->push_back(pool[b]);
  }
}

int SeanDefaultReplayCapacity(int width, int height) {
  return static_cast<int64_t>(width) * height <= 346LL * 260LL ? 100 : 10;
}

double SeanEpsilon(const SeanLearnOptions& o, int64_t k) {
  double e = 0.0;
  if (o.epsilon_schedule == SeanEpsilonDecay::kLinear) {
    e = o.epsilon_start - o.epsilon_decay * static_cast<double>(k);
  } else {
    e = o.epsilon_start * std::pow(1.0 - o.epsilon_decay, static_cast<double>(k));
  }
  return std::max(o.epsilon_min, e);
}

double SeanLoss(const SeanLearnOptions& o, double td, double* d) {
  if (o.loss == SeanLoss::kMse) {
    *d = 2.0 * td;
    return td * td;
  }
  const double delta = o.huber_delta, a = std::abs(td);
  if (a <= delta) {
    *d = td;
    return 0.5 * td * td;
  }
  *d = td > 0 ? delta : -delta;
  return delta * (a - 0.5 * delta);
}

// ---------------------------------------------------------------------------------------------
// Agent

SeanAgent::SeanAgent(const SeanNetworkOptions& network, const SeanLearnOptions& learning, int width, int height,
                     uint64_t seed)
    : learn_(learning),
      online_(std::make_unique<SeanNetwork>(network, width, height, HashKeys(seed, 1))),
      replay_(learning.replay_capacity > 0 ? learning.replay_capacity : SeanDefaultReplayCapacity(width, height)),
      rng_(HashKeys(seed, 2)),
      last_loss_(kNaN) {
  CheckOptions(learn_, "sean.learning");
  if (learn_.discount > 0.0) {
    target_ = std::make_unique<SeanNetwork>(*online_);
    target_->CopyFrom(*online_);  // clears the online network's changed-row list
  }
  online_->ResetGrad(&grad_);
  decision_evals_.resize(static_cast<std::size_t>(std::min(std::max(learn_.train_every_ticks, 1), 64)));
}

const SeanEval* SeanAgent::DecisionEval(const SeanState* s) const {
  const uint64_t v = online_->version();
  for (const DecisionEvalSlot& slot : decision_evals_) {
    if (slot.state.get() == s && slot.version == v) return &slot.eval;
  }
  return nullptr;
}

double SeanAgent::QZero() const {
  if (learn_.q_zero >= 0.0) return learn_.q_zero;
  return online_->options().head == SeanHead::kPaper ? 0.5 * online_->hidden() : 0.0;
}

std::shared_ptr<const SeanState> SeanAgent::MakeState(std::shared_ptr<const SeanCounts> counts, double idle) const {
  return std::make_shared<const SeanState>(online_->MakeState(std::move(counts), idle));
}

SeanAgentDecision SeanAgent::Greedy(const SeanState& state) const {
  SeanEval e;
  SeanTrace tr;
  online_->Evaluate(state, &e, &tr);
  SeanAgentDecision d;
  d.q_off = e.q[0];
  d.q_on = e.q[1];
  d.on = e.on();
  d.epsilon = 0.0;
  return d;
}

SeanAgentDecision SeanAgent::Decide(std::shared_ptr<const SeanState> state, bool force_on) {
  TSB_ASSERT(state != nullptr && state->counts != nullptr);
  if (pending_s_ && pending_has_reward_) {
    replay_.Push(SeanTransition{pending_s_, state, pending_action_, pending_reward_, pending_reward_off_});
  }
  pending_s_.reset();
  pending_has_reward_ = false;
  last_loss_ = kNaN;
  last_train_ops_ = 0.0;
  last_train_ns_ = 0;
  if (replay_.size() >= static_cast<std::size_t>(learn_.learn_start) && decisions_ % learn_.train_every_ticks == 0) {
    const int64_t t0 = WallNs();
    last_loss_ = TrainStep();
    last_train_ns_ = WallNs() - t0;
  }

  online_->Evaluate(*state, &eval_, &trace_scratch_);
  if (reuse_evals_ && !online_->options().learn_input_gain && !decision_evals_.empty()) {
    // Training steps happen every train_every_ticks decisions, so the states of the decisions since
    // the last one are in the replay buffer with a forward pass under the current parameters.
    DecisionEvalSlot& slot = decision_evals_[decision_next_];
    decision_next_ = (decision_next_ + 1) % decision_evals_.size();
    slot.state = state;
    slot.version = online_->version();
    slot.eval = eval_;
  }
  const SeanTrace& tr = online_->options().learn_input_gain ? trace_scratch_ : state->trace;
  last_forward_ops_ = SeanForwardOps(online_->options(), WorkloadOf(*state, tr));

  SeanAgentDecision d;
  d.q_off = eval_.q[0];
  d.q_on = eval_.q[1];
  d.epsilon = epsilon();  // k = decisions (or training steps, or network steps) before this one
  ++decisions_;
  network_steps_ += state->counts->steps;
  const double u = rng_.Uniform();
  const bool coin = rng_.Uniform() < 0.5;
  if (force_on) {
    d.on = true;
    d.forced = true;
  } else if (u < d.epsilon) {
    d.on = coin;
    d.explored = true;
  } else {
    d.on = eval_.on();
  }
  pending_s_ = std::move(state);
  pending_action_ = d.on ? 1 : 0;
  return d;
}

void SeanAgent::Reward(double reward, bool executed_on, double reward_off) {
  if (!pending_s_) return;
  TSB_ENSURE(std::isfinite(reward), InternalError, "SEAN: non-finite reward {}", reward);
  pending_action_ = executed_on ? 1 : 0;
  pending_reward_ = reward;
  pending_reward_off_ = (learn_.off_counterfactual && executed_on && std::isfinite(reward_off)) ? reward_off : kNaN;
  pending_has_reward_ = true;
}

double SeanAgent::ForwardBatch(const std::vector<int>& indices, SeanGrad* grad, bool use_decision_evals) {
  std::vector<int>& sorted = sorted_;
  sorted.assign(indices.begin(), indices.end());
  std::sort(sorted.begin(), sorted.end());
  grad->Clear();
  const SeanNetworkOptions& no = online_->options();
  const bool gains = no.learn_input_gain;
  const int m = online_->hidden();
  const double inv_b = 1.0 / static_cast<double>(indices.size());
  const double offset = (1.0 - learn_.discount) * QZero();
  const double head_params = (no.head == SeanHead::kPaper) ? 2.0 * m : m + 1.0;
  batch_traces_.clear();
  batch_dv_.clear();
  std::size_t n_distinct = 0;
  for (std::size_t k = 0; k < sorted.size(); ++k) n_distinct += (k == 0 || sorted[k] != sorted[k - 1]);
  if (gains && batch_trace_store_.size() < n_distinct) batch_trace_store_.resize(n_distinct);
  // Online forward passes of the distinct samples (fixed gains): taken from the decisions where
  // possible, the others in one batched evaluation (same numbers as one Evaluate each).
  batch_eval_ptr_.assign(n_distinct, nullptr);
  if (!gains) {
    batch_eval_traces_.clear();
    batch_eval_slot_.clear();
    std::size_t d = 0;
    for (std::size_t k = 0; k < sorted.size(); ++k) {
      if (k > 0 && sorted[k] == sorted[k - 1]) continue;
      const SeanTransition& t = replay_.at(static_cast<std::size_t>(sorted[k]));
      if (const SeanEval* cached = use_decision_evals ? DecisionEval(t.s.get()) : nullptr) {
        batch_eval_ptr_[d] = cached;
        ++reused_evals_;
      } else {
        batch_eval_traces_.push_back(&t.s->trace);
        batch_eval_slot_.push_back(d);
      }
      ++d;
    }
    if (batch_evals_.size() < batch_eval_traces_.size()) batch_evals_.resize(batch_eval_traces_.size());
    online_->EvaluateBatch(batch_eval_traces_.data(), batch_eval_traces_.size(), batch_evals_.data());
    for (std::size_t i = 0; i < batch_eval_slot_.size(); ++i) batch_eval_ptr_[batch_eval_slot_[i]] = &batch_evals_[i];
  }
  double loss = 0.0, ops = 0.0;
  std::size_t distinct = 0;
  for (std::size_t k = 0; k < sorted.size(); ++distinct) {
    std::size_t k2 = k;
    while (k2 < sorted.size() && sorted[k2] == sorted[k]) ++k2;
    const double weight = static_cast<double>(k2 - k) * inv_b;  // multiplicity / B
    const SeanTransition& t = replay_.at(static_cast<std::size_t>(sorted[k]));
    double y = offset + learn_.reward_scale * t.reward;
    if (learn_.discount > 0.0) {
      target_->Evaluate(*t.s_next, &eval_tgt_, &trace_scratch_);
      y += learn_.discount * std::max(eval_tgt_.q[0], eval_tgt_.q[1]);
      ops += SeanLiHeadOps(no, WorkloadOf(*t.s_next, gains ? trace_scratch_ : t.s_next->trace)) + 1.0;
    }
    const SeanTrace* tr = &t.s->trace;
    const SeanEval* ev = &eval_;
    if (gains) {
      SeanTrace& store = batch_trace_store_[batch_traces_.size()];
      online_->Evaluate(*t.s, &eval_, &store, &tape_);
      tr = &store;
    } else {
      ev = batch_eval_ptr_[distinct];
    }
    double dl = 0.0;
    loss += weight * SeanLoss(learn_, ev->q[t.action] - y, &dl);
    std::array<double, 2> dq{0.0, 0.0};
    dq[t.action] = dl;
    if (t.action == 1 && std::isfinite(t.reward_off)) {
      // counterfactual OFF target with the same bootstrap term (exact for discount 0, where the
      // next state does not depend on the action)
      const double y_off = y - learn_.reward_scale * (t.reward - t.reward_off);
      double dl_off = 0.0;
      loss += weight * SeanLoss(learn_, ev->q[0] - y_off, &dl_off);
      dq[0] = dl_off;
    }
    batch_dv_.resize(batch_dv_.size() + static_cast<std::size_t>(m));
    double* dv = batch_dv_.data() + batch_dv_.size() - m;
    online_->BackwardHead(*ev, dq, weight, grad, dv);
    if (gains) online_->BackwardGains(*t.s->counts, tape_, dv, grad);
    batch_traces_.push_back(tr);
    // One back-propagation without its own update (the update is counted once per step).
    const SeanWorkload w = WorkloadOf(*t.s, *tr);
    ops += SeanBackpropOps(no, w) - 2.0 * (m * w.kappa_rows + head_params) - (gains ? 2.0 * w.active_neurons : 0.0);
    k = k2;
  }
  last_train_ops_ = ops;
  return loss;
}

double SeanAgent::BatchLossAndGradient(const std::vector<int>& indices, SeanGrad* grad) {
  const double loss = ForwardBatch(indices, grad);
  const int m = online_->hidden();
  for (std::size_t b = 0; b < batch_traces_.size(); ++b) {
    online_->BackwardW(*batch_traces_[b], batch_dv_.data() + b * static_cast<std::size_t>(m), grad);
  }
  return loss;
}

double SeanAgent::TrainStep() {
  std::vector<int> idx;
  replay_.Sample(learn_.batch_size, &rng_, &idx);
  const double loss = ForwardBatch(idx, &grad_, reuse_evals_);
  std::size_t union_rows = 0;
  online_->ApplyBatchUpdate(batch_traces_, batch_dv_, &grad_, learn_.learning_rate, learn_.grad_clip_norm,
                            &union_rows);
  // Update of the union of touched rows, all head parameters and gains; clipping norm.
  const double entries = static_cast<double>(union_rows) * online_->hidden() +
                         static_cast<double>(grad_.head_w.size() + grad_.head_b.size() + grad_.gain.size());
  last_train_ops_ += 2.0 * entries;
  if (learn_.grad_clip_norm > 0.0) last_train_ops_ += 2.0 * entries + 3.0;  // norm and scale
  ++train_steps_;
  if (target_ && train_steps_ % learn_.target_sync_steps == 0) target_->CopyFrom(*online_);
  return loss;
}

}  // namespace the_sean
