#pragma once
/// \file
/// Options of the SEAN trigger agents (paper section IV, table "Parameter Settings").
///
/// Values the paper gives are the defaults (128 LI neurons, 1 ms steps, sigmoid surrogate, batch 32,
/// replay 100/10, lr 0.2, epsilon 0.8 decaying 0.001 per training step). Everything else is a
/// documented choice; see docs in sean_network.hpp, sean_agent.hpp and sean_reward.hpp for the
/// equations each key enters.

#include <string>

#include "the_sean/util/config.hpp"

namespace the_sean {

/// Q head. paper: Q^a = sum_j act(w^a_j V_j + b^a_j) (eqs. 10-11, one weight and bias per LI
/// neuron and action); dense: Q^a = sum_j W2_aj act(V_j) + b2_a (option, not the paper's).
enum class SeanHead { kPaper, kDense };
const EnumNames<SeanHead>& SeanHeadNames();  // paper|dense

/// The head activation sigma (the paper does not name it): logistic (default) or relu.
enum class SeanActivation { kLogistic, kRelu };
const EnumNames<SeanActivation>& SeanActivationNames();  // logistic|relu

enum class SeanLoss { kHuber, kMse };
const EnumNames<SeanLoss>& SeanLossNames();  // huber|mse

/// eps_k = max(min, start - decay k) (linear) or max(min, start (1 - decay)^k) (multiplicative).
enum class SeanEpsilonDecay { kLinear, kMultiplicative };
const EnumNames<SeanEpsilonDecay>& SeanEpsilonDecayNames();  // linear|multiplicative

/// What k counts in the epsilon schedule: decision (every decision of the agent before the current
/// one) or training_step (SGD steps so far). The paper trains at every 10 ms decision, so its
/// "0.001 over every training time-step" is both; with train_every_ticks > 1 (the cost knob) the
/// decision clock keeps the paper's exploration length in time (0.8 -> 0.01 in 790 decisions,
/// 7.9 s of events), the training_step clock would stretch it train_every_ticks times.
/// network_step: k = 1 ms network time steps (step_us) processed by this agent's decisions so far
/// (10 per 10 ms decision): the paper calls the network's 0.001 s step the "time-step" (LIF/LI
/// equations, table "Time Resolution"), so "0.001 over every training time-step" can be read per
/// network step; 0.8 -> 0.01 then takes 790 steps = 0.79 s of events instead of 7.9 s (an
/// interpretation, results/sean/README.md).
enum class SeanEpsilonClock { kDecision, kTrainingStep, kNetworkStep };
const EnumNames<SeanEpsilonClock>& SeanEpsilonClockNames();  // decision|training_step|network_step

/// How gamma^map / gamma^track discount the last valid result in the OFF rewards:
/// once (paper as written: gamma N(t_last)) or per_tick (gamma^k N(t_last), k = ticks since t_last).
enum class SeanIdleDecay { kOnce, kPerTick };
const EnumNames<SeanIdleDecay>& SeanIdleDecayNames();  // once|per_tick

struct SeanNetworkOptions {
  static constexpr bool kIsOptions = true;
  /// Side of the square input cell pooled into one LIF neuron [px]; 1 = one LIF neuron per pixel
  /// (the paper's "i-th pixel event trigger input"); 0 = by resolution: 8 up to 346x260 pixels,
  /// 16 above (the paper's replay split). Chosen by measurement (sean_network.hpp): per pixel
  /// learns the toy rate problem no better than chance in 1000 steps and costs ~10x more per
  /// training step.
  /// Default 16 at every resolution: with train_every_ticks 5 it keeps SEAN (both agents) at
  /// 0.17 / 0.26 / 0.53 ms CPU per tick at 240x180 / 346x260 / 640x480 on twin-like edge events
  /// (bench_trigger BM_SeanPolicyTick; cell 8: 0.58 / 1.09 / 2.23 ms), i.e. <= ~2 % of the
  /// pipeline (results/sean/README.md).
  int cell_px = 16;
  bool split_polarity = false;  ///< one LIF neuron per cell and polarity (default: polarity merged, as ESVO's TS)
  /// Input current per event: E^i_t = input_gain * (events of cell i in step t) [V/event]. 2.0 =
  /// tau (V_th - V_r): a single event fires a resting neuron (per-pixel semantics of the paper).
  double input_gain = 2.0;
  /// Trainable per-cell gains (initialised to input_gain). Not in the paper; it is the only
  /// option in which a gradient crosses a spike (sigmoid surrogate, SpikingJelly LIF BPTT).
  bool learn_input_gain = false;
  double tau = 2.0;             ///< LIF membrane time constant tau [steps] (SpikingJelly default)
  double tau_li = 2.0;          ///< LI time constant [steps]; the paper writes the same tau for both layers
  double v_threshold = 1.0;     ///< V_th [V]
  double v_reset = 0.0;         ///< V_r: rest and reset potential [V] (V_0 = V_r)
  int hidden = 128;             ///< M, number of LI neurons (paper: 128)
  int step_us = 1000;           ///< network time step [us] (paper: 0.001 s)
  SeanHead head = SeanHead::kPaper;                       ///< paper|dense
  SeanActivation activation = SeanActivation::kLogistic;  ///< sigma of the head: logistic|relu
  double surrogate_alpha = 4.0; ///< sigmoid surrogate sharpness (SpikingJelly surrogate.Sigmoid)
  /// Extra LI input kappa_idle = 1 - exp(-k / idle_input_ticks), k = ticks since this agent's
  /// last trigger, so the state sees the idle time (not in the paper's state). 0 = off.
  int idle_input_ticks = 0;

  template <class V>
  void Visit(V& v) {
    v("cell_px", cell_px);
    v("split_polarity", split_polarity);
    v("input_gain", input_gain);
    v("learn_input_gain", learn_input_gain);
    v("tau", tau);
    v("tau_li", tau_li);
    v("v_threshold", v_threshold);
    v("v_reset", v_reset);
    v("hidden", hidden);
    v("step_us", step_us);
    v.Enum("head", head, SeanHeadNames());
    v.Enum("activation", activation, SeanActivationNames());
    v("surrogate_alpha", surrogate_alpha);
    v("idle_input_ticks", idle_input_ticks);
  }
  void Check(const std::string& path) const;
};

struct SeanLearnOptions {
  static constexpr bool kIsOptions = true;
  /// Replay capacity [transitions]; 0 = paper rule: 100 up to 346x260 pixels, 10 above.
  int replay_capacity = 0;
  int batch_size = 32;            ///< sampled with replacement while the buffer holds fewer transitions
  int learn_start = 1;            ///< train once the buffer holds this many transitions (1 = no warm-up)
  /// Train at every k-th decision (1 = every decision tick, the paper's online learning). The
  /// knob for the run-time budget: a training step costs ~20x a decision (bench_trigger).
  /// Default 5 by measurement (results/sean/README.md): training every tick costs 0.57 ms CPU per
  /// tick at 240x180 with cell_px 16 (3.4x the 0.17 ms of every 5th tick, ~5 % of the pipeline).
  /// Deviation: the paper trains at every decision. epsilon_clock keeps the exploration schedule
  /// per decision.
  int train_every_ticks = 5;
  double learning_rate = 0.2;     ///< plain SGD step (paper: 0.2)
  /// Clip the batch gradient to this global L2 norm (0 = off). A guard for lr 0.2 when LI voltages
  /// grow large; with the Huber loss it never engaged on the toy problem (results identical to 0).
  double grad_clip_norm = 10.0;
  SeanLoss loss = SeanLoss::kHuber;  ///< huber|mse on Q(s,a) - y
  double huber_delta = 1.0;       ///< Huber threshold [Q units]
  /// Discount of max_a' Q_target(s', a'). 0 by default: the state (the tick's events) does not
  /// depend on the action, so bootstrapping adds the same expected value to both actions and only
  /// noise to the targets (toy rate problem: discount 0.9 learns worse, e.g. 0.69-0.73 vs
  /// 0.81-0.88 greedy accuracy on its hard variant). Use > 0 with idle_input_ticks > 0 (then
  /// actions change the state).
  double discount = 0.0;
  int target_sync_steps = 10;     ///< copy the online network into the target every k training steps
  double epsilon_start = 0.8;     ///< paper: 0.8
  double epsilon_decay = 0.001;   ///< per training step (paper: 0.001)
  SeanEpsilonDecay epsilon_schedule = SeanEpsilonDecay::kLinear;  ///< linear|multiplicative
  double epsilon_min = 0.01;      ///< floor (keeps 1 % exploration so a mis-ranked action is retried)
  SeanEpsilonClock epsilon_clock = SeanEpsilonClock::kDecision;  ///< decision|training_step
  /// Rewards enter Q-learning as r' = (1 - discount) q_zero + reward_scale r. Policy-invariant
  /// affine map that puts targets where the paper head (a sum of M logistics, range (0, M)) can
  /// represent them and learns fastest: q_zero = M/2 is its output at zero weights. reward_scale
  /// by measurement on the toy rate problem (2, 4, 8 learn alike with Huber; MSE is less robust).
  double reward_scale = 4.0;
  double q_zero = -1.0;           ///< Q value of a zero reward [Q units]; < 0: M/2 (paper head), 0 (dense)
  /// Also regress Q_OFF on the counterfactual OFF reward of ticks whose ON was executed (the OFF
  /// rewards of R_init / R_map / R_track need no estimator run, so they are known then). Not in the
  /// paper (deviation, off by default): without it a greedy agent never sees OFF right after its own
  /// triggers, so Q_OFF there is extrapolated from long idles (measured: mapping bursts, results/sean/README.md).
  bool off_counterfactual = false;

  template <class V>
  void Visit(V& v) {
    v("replay_capacity", replay_capacity);
    v("batch_size", batch_size);
    v("learn_start", learn_start);
    v("train_every_ticks", train_every_ticks);
    v("learning_rate", learning_rate);
    v("grad_clip_norm", grad_clip_norm);
    v.Enum("loss", loss, SeanLossNames());
    v("huber_delta", huber_delta);
    v("discount", discount);
    v("target_sync_steps", target_sync_steps);
    v("epsilon_start", epsilon_start);
    v("epsilon_decay", epsilon_decay);
    v.Enum("epsilon_schedule", epsilon_schedule, SeanEpsilonDecayNames());
    v("epsilon_min", epsilon_min);
    v.Enum("epsilon_clock", epsilon_clock, SeanEpsilonClockNames());
    v("reward_scale", reward_scale);
    v("q_zero", q_zero);
    v("off_counterfactual", off_counterfactual);
  }
  void Check(const std::string& path) const;
};

/// Reward constants the paper leaves open (eqs. R_init, R_map, R_track). With normalize = true the
/// counts are divided by their running means (N_e, N_SGM, N_BM, I_track each by its own), so all
/// constants below are dimensionless and scene/resolution independent; with normalize = false they
/// are in raw units (points, events, I_track units) and reward_scale must absorb the scale.
struct SeanRewardOptions {
  static constexpr bool kIsOptions = true;
  bool normalize = true;       ///< scale-free rewards (deviation: the paper uses raw counts)
  double norm_rate = 0.01;     ///< EMA rate of the running means (bias-corrected) [1/observation]
  /// EMA rate of N_e's running mean [1/observation]; 0 = the arithmetic mean of all ticks so far.
  /// With 0.01 (1 s) N_e / mean forgets changes of the event rate slower than ~1 s, i.e. most of
  /// the camera-speed signal (results/sean/tune4); 0 keeps it and stays scale-free.
  double ne_norm_rate = 0.01;
  double alpha = 1.0;          ///< R_init penalty for not attempting initialisation
  /// lambda_e: weight of N_e. 0.5 makes the N_e swing between ON and OFF (2 lambda_e N_e) equal to
  /// one normalized N_BM / I_track unit at average activity.
  double lambda_e = 0.5;
  double gamma_map = 0.9;      ///< idle decay of N_BM(t_last) (10 % information loss per idle decision)
  double gamma_track = 0.9;    ///< idle decay of I_track(t_last)
  /// R^map_idle. ON - OFF = n_BM(t) - gamma n_BM(t_last) + 2 lambda_e n_e - R_idle, so 1.1 makes the
  /// mapping agent indifferent at average conditions (n = 1): it maps when activity or BM yield is
  /// above average. Raise it to map less.
  double r_idle_map = 1.1;
  /// R^track_idle. 0.6: indifferent at half the average activity, i.e. tracking idles only in
  /// quiet ticks (tracking is the accuracy-critical, cheaper process; ESVO runs it 5x as often).
  double r_idle_track = 0.6;
  SeanIdleDecay idle_decay = SeanIdleDecay::kOnce;  ///< once|per_tick
  double lost_penalty = 0.0;   ///< added to R_track (negated) when tracking is lost (0 = paper)

  template <class V>
  void Visit(V& v) {
    v("normalize", normalize);
    v("norm_rate", norm_rate);
    v("ne_norm_rate", ne_norm_rate);
    v("alpha", alpha);
    v("lambda_e", lambda_e);
    v("gamma_map", gamma_map);
    v("gamma_track", gamma_track);
    v("r_idle_map", r_idle_map);
    v("r_idle_track", r_idle_track);
    v.Enum("idle_decay", idle_decay, SeanIdleDecayNames());
    v("lost_penalty", lost_penalty);
  }
  void Check(const std::string& path) const;
};

struct SeanOptions {
  static constexpr bool kIsOptions = true;
  SeanNetworkOptions network;  ///< both agents (mapping, tracking) use the same architecture
  SeanLearnOptions learning;
  SeanRewardOptions reward;
  /// Safety rule (not in the paper, off by default): force a trigger after this many consecutive
  /// idle decision ticks. 0 = off. The forced action is stored in replay as executed.
  int max_idle_ticks_map = 0;
  int max_idle_ticks_track = 0;

  template <class V>
  void Visit(V& v) {
    v("network", network);
    v("learning", learning);
    v("reward", reward);
    v("max_idle_ticks_map", max_idle_ticks_map);
    v("max_idle_ticks_track", max_idle_ticks_track);
  }
  void Check(const std::string& path) const;
};

}  // namespace the_sean
