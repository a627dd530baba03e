#pragma once
/// \file
/// SEAN, the spiking Q-network of THE-SEAN (paper section IV-B), sparse and event driven.
///
/// One decision window = the T = tick / step (10) network steps of one decision tick. The network
/// is reset at the start of every window (V_0 = V_r, SpikingJelly's reset_net per sample), so the
/// state of a decision is exactly the events of its tick (paper eq. 1 with t_w = one tick).
///
/// Input LIF layer (eqs. 5-8), one neuron i per pooled cell (and polarity, optional):
///   E^i_t = g_i c^i_t                         c = events of cell i in step t, g = input_gain
///   H^i_t = V^i_{t-1} + (1/tau) (-(V^i_{t-1} - V_r) + E^i_t)
///   S^i_t = Theta(H^i_t - V_th),  Theta(x) = 1 for x >= 0
///   V^i_t = H^i_t (1 - S^i_t) + V_r S^i_t,   V^i_0 = V_r
/// A neuron without input only relaxes towards V_r and cannot fire (V_th > V_r, E >= 0 or V < V_r),
/// so only neurons with events are simulated (from their first event on: before it V = V_r exactly).
///
/// LI layer (eq. 9), M neurons, trainable N x M weights. The paper writes w^LIF_i with the input
/// index only; a weight shared by all LI neurons would make the M voltages identical, so the
/// natural reading, a full N x M matrix W (one row of M weights per input neuron), is used:
///   V^j_t = V^j_{t-1} + (1/tau_li) (-(V^j_{t-1} - V_r) + sum_i W_ij S^i_t),   V^j_0 = V_r.
/// The layer is linear, so the voltage at the end of the window has the closed form
///   V^j_T = V_r + sum_i W_ij kappa_i,  kappa_i = sum_t (1/tau_li) beta^(T-t) S^i_t,  beta = 1 - 1/tau_li
/// (research/sean.md 4.2): the forward costs nnz(kappa) x M MACs and the state stored in replay
/// (the sparse kappa) re-evaluates the network exactly. Tests check it against the stepwise eq. 9.
///
/// Head (eqs. 10-12): Q^a = sum_j sigma(w^a_j V^j_T + b^a_j), a = Theta(Q^ON - Q^OFF) (tie -> ON);
/// optional dense head Q^a = sum_j W2_aj sigma(V^j_T) + b2_a.
///
/// Gradients (exact): head and W by the chain rule, dL/dW_ij = dL/dV_j kappa_i (BPTT through the
/// LI layer collapses to this outer product). No trainable parameter sits in front of the LIF
/// layer in the paper's network, so no gradient crosses a spike and the sigmoid surrogate is not
/// evaluated. Only with learn_input_gain (per-cell gains g_i) does dL/dg_i flow back through the
/// spikes, using SpikingJelly's LIF backward with surrogate.Sigmoid(alpha) (LifBackward).
///
/// Input mapping (options cell_px, input_gain). E = input_gain x events of the cell in the step;
/// input_gain 2 = tau (V_th - V_r), so one event fires a resting neuron (the paper's per-pixel
/// semantics; a neuron fires at most once per step). Default cell_px by measurement (bench_trigger
/// CPU times on the shared 2-core machine, uniform events, one agent; toy = greedy accuracy for
/// seeds 1/2/3 on the rate problem of sean_agent_test, easy 1000 vs 250 events after 300 steps,
/// hard 600 vs 400 after 600 steps, 346x260):
///   cell_px  N 346x260/640x480  decision ms  train step ms   toy easy         toy hard
///   1        89960 / 307200     0.15 / 2.96  17.7 / 62.0     0.51 0.58 0.53   0.52 0.48 0.50
///   4         5655 /  19200     0.08 / 1.35   2.8 / 12.8     1.00 1.00 1.00   0.73 0.72 0.83
///   8         1452 /   4800     0.06 / 0.53   1.2 /  2.5     1.00 1.00 1.00   0.81 0.87 0.88
///   16         374 /   1200     0.04 / 0.25   0.5 /  0.6     1.00 1.00 1.00   0.89 0.92 0.91
/// Per pixel, each weight row is trained only when its pixel fires, and the network does not
/// learn the rate within 1000 steps; pooling learns it and costs 10-100x less. Default cell_px 16
/// at every resolution (cell_px 0 = the older rule, 8 up to 346x260 and 16 above): at the twins'
/// event rates cell 8 kept SEAN at 0.6-2.2 ms CPU per tick even when training every 5th tick, cell
/// 16 at 0.15-0.42 ms (results/sean/README.md). The toy is spatially uniform, so it cannot show
/// what finer cells buy on real scenes.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <cstdint>
#include <vector>

#include "the_sean/events/event_types.hpp"
#include "the_sean/trigger/sean_options.hpp"

namespace the_sean {

/// cell_px of the options, with 0 resolved by resolution (8 up to 346x260 pixels, 16 above).
int SeanCellPx(const SeanNetworkOptions& options, int width, int height);

/// Logistic function 1 / (1 + exp(-x)).
double Logistic(double x);
/// SpikingJelly surrogate.Sigmoid backward: alpha sg(alpha x) (1 - sg(alpha x)), sg = logistic.
double SigmoidSurrogateGrad(double x, double alpha);

/// Sparse per-step event counts of one window, grouped by input neuron (in order of first event)
/// and, within a neuron, by increasing step.
struct SeanCounts {
  int steps = 0;                 ///< T
  std::vector<int32_t> neuron;   ///< active input neurons
  std::vector<int32_t> offset;   ///< entries of neuron k are [offset[k], offset[k+1])
  std::vector<int16_t> step;     ///< step of the entry, 0..T-1
  std::vector<float> count;      ///< events of the neuron in that step
  int64_t n_events = 0;          ///< events counted
  std::size_t active() const { return neuron.size(); }
};

/// The LIF output of one window as the sparse LI input trace kappa (plus the idle input).
struct SeanTrace {
  std::vector<int32_t> row;      ///< weight row (input neuron, or the idle row N)
  std::vector<double> kappa;     ///< kappa of the row
  int64_t n_spikes = 0;          ///< spikes emitted by the LIF layer in the window
  int64_t n_cell_steps = 0;      ///< LIF neuron updates simulated
};

/// Everything a decision depended on, for exact re-evaluation from replay.
struct SeanState {
  std::shared_ptr<const SeanCounts> counts;  ///< shared by the agents that decide on the same tick
  SeanTrace trace;               ///< kappa under the gains at encoding time
  double idle = 0.0;             ///< idle-input value kappa_idle (used iff idle_input_ticks > 0)
};

/// Forward values kept for the backward pass.
struct SeanEval {
  Eigen::VectorXd v;             ///< LI voltages V_T (M)
  Eigen::Matrix<double, 2, Eigen::Dynamic> act;  ///< paper: sigma(w V + b) per action; dense: row 0 = sigma(V)
  std::array<double, 2> q{0.0, 0.0};  ///< {Q_OFF, Q_ON}
  bool on() const { return q[1] >= q[0]; }  ///< a = Theta(Q_ON - Q_OFF)
};

/// Recorded LIF dynamics of the active neurons (for the gain gradient).
struct SeanLifTape {
  std::vector<int32_t> first;    ///< first simulated step per active neuron
  std::vector<int32_t> offset;   ///< H/S of neuron k are [offset[k], offset[k+1]) for steps first..T-1
  std::vector<double> h, s, e;   ///< H_t, S_t, c_t (events, not yet times the gain)
};

/// Gradient of a loss w.r.t. all parameters; W rows are sparse (only rows with kappa != 0).
class SeanGrad {
 public:
  void Reset(int rows, int hidden, int head_cols);
  void Clear();
  /// Row buffer for weight row r (created zero on first use).
  double* Row(int32_t r);
  const std::vector<int32_t>& rows() const { return rows_; }
  const double* RowData(std::size_t k) const { return w_.data() + k * hidden_; }
  double SquaredNorm() const;
  void Scale(double f);
  Eigen::MatrixXd head_w, head_b;  ///< same shapes as the network's head parameters
  std::vector<int32_t> gain_rows;  ///< gain gradient entries (neuron, value)
  std::vector<double> gain;

 private:
  friend class SeanNetwork;
  int hidden_ = 0;
  std::vector<int32_t> slot_;      ///< row -> position in rows_, -1 if absent
  std::vector<int32_t> rows_;
  std::vector<double> w_;
  std::vector<int32_t> gain_slot_;
};

/// Pooling of sensor pixels into input neurons and the per-step counting of a window's events.
class SeanInputLayout {
 public:
  SeanInputLayout(const SeanNetworkOptions& options, int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  int num_neurons() const { return cells_x_ * cells_y_ * channels_; }
  /// Input neuron of an event: cell (x / cell_px, y / cell_px), polarity channel if split.
  int32_t NeuronOf(int x, int y, int polarity) const;
  /// Counts of events [begin, end) of `events` in the window (t_end - steps * step, t_end]: step
  /// k (0-based) is (t_end - (steps - k) step, t_end - (steps - k - 1) step]; events at or before
  /// the window start go to step 0, later ones to step T-1. Throws DataError for events outside
  /// the sensor. Not thread-safe (scratch).
  SeanCounts Count(const EventArray& events, std::size_t begin, std::size_t end, int64_t t_end_ns,
                   int steps) const;

 private:
  int width_, height_, cell_px_, cells_x_, cells_y_, channels_;
  int cell_shift_ = -1;  // log2(cell_px) for a power of two, else -1
  int64_t step_ns_;
  std::vector<int32_t> cell_of_x_, row_of_y_;  // x / cell_px, (y / cell_px) cells_x
  mutable std::vector<int32_t> slot_;   // >= 0: neuron seen in this window
  mutable std::vector<int32_t> dense_;  // counts per neuron, step (and lane), zero between calls
  mutable std::vector<int32_t> order_;  // active neurons in order of first event
  mutable std::vector<std::size_t> seg_;  // first event of each step (+ end)
  mutable std::vector<int32_t> nid_;      // neuron of each event of the window
  static constexpr int kCountLanes = 4;  // independent counters per (neuron, step) in the ordered path
};

class SeanNetwork {
 public:
  /// Network for a width x height sensor; parameters initialised from `seed` (W ~ U(-1/sqrt(N),
  /// 1/sqrt(N)) as torch.nn.Linear, paper head w, b ~ U(-1, 1) (fan-in 1), dense head U(+-1/sqrt(M))).
  SeanNetwork(const SeanNetworkOptions& options, int width, int height, uint64_t seed);

  /// The options, cell_px resolved (SeanCellPx).
  const SeanNetworkOptions& options() const { return options_; }
  const SeanInputLayout& layout() const { return layout_; }
  int num_inputs() const { return n_inputs_; }    ///< N, LIF neurons
  int num_rows() const { return n_rows_; }        ///< N (+1 with the idle input)
  int hidden() const { return m_; }               ///< M
  int idle_row() const { return options_.idle_input_ticks > 0 ? n_inputs_ : -1; }
  /// layout().Count(...).
  SeanCounts Count(const EventArray& events, std::size_t begin, std::size_t end, int64_t t_end_ns,
                   int steps) const {
    return layout_.Count(events, begin, end, t_end_ns, steps);
  }
  /// LIF layer over the counts with the current gains; kappa of the spiking neurons (+ idle row).
  void Encode(const SeanCounts& counts, double idle, SeanTrace* trace, SeanLifTape* tape = nullptr) const;
  /// State of a window from its counts: Encode with the current gains.
  SeanState MakeState(std::shared_ptr<const SeanCounts> counts, double idle = 0.0) const;
  /// The same state from `encoded`, the trace Encode gave for these counts with idle 0 under the
  /// same gains (the idle input only appends its row): lets agents with the same input layer and
  /// fixed gains share one Encode per tick. Requires !learn_input_gain.
  SeanState MakeState(std::shared_ptr<const SeanCounts> counts, double idle, const SeanTrace& encoded) const;

  /// LI closed form and head.
  void Evaluate(const SeanTrace& trace, SeanEval* eval) const;
  /// Evaluate(traces[b], &evals[b]) for b < n, bit-identical, faster for many traces (training batch).
  void EvaluateBatch(const SeanTrace* const* traces, std::size_t n, SeanEval* evals) const;
  /// Evaluate on a state, re-encoding it first if the gains are trainable (trace cached otherwise).
  void Evaluate(const SeanState& state, SeanEval* eval, SeanTrace* scratch_trace = nullptr,
                SeanLifTape* tape = nullptr) const;

  /// Adds weight * dQ/dtheta . dq (dq = {dL/dQ_OFF, dL/dQ_ON}) to `grad`. For trainable gains the
  /// caller passes the counts, trace and tape of this evaluation.
  void Backward(const SeanTrace& trace, const SeanEval& eval, const std::array<double, 2>& dq, double weight,
                SeanGrad* grad, const SeanCounts* counts = nullptr, const SeanLifTape* tape = nullptr) const;
  /// The three parts of Backward: head (writes dL/dV, times weight, into dv[M]), W rows, gains.
  void BackwardHead(const SeanEval& eval, const std::array<double, 2>& dq, double weight, SeanGrad* grad,
                    double* dv) const;
  void BackwardW(const SeanTrace& trace, const double* dv, SeanGrad* grad) const;
  void BackwardGains(const SeanCounts& counts, const SeanLifTape& tape, const double* dv, SeanGrad* grad) const;
  /// theta -= lr * grad. Rows touched are remembered for CopyFrom.
  void ApplyGradient(const SeanGrad& grad, double lr);
  /// The same SGD step for a batch, building the W gradient rows sum_b kappa_bi dv_b row by row
  /// from the samples (traces[b] and dv[b*M .. b*M+M) from BackwardHead) instead of scattering
  /// each sample into the rows; head and gain gradients in `grad` (its W rows are ignored). The
  /// step is clipped to the global L2 norm max_norm (0 = no clipping). Returns that norm.
  double ApplyBatchUpdate(const std::vector<const SeanTrace*>& traces, const std::vector<double>& dv, SeanGrad* grad,
                          double lr, double max_norm, std::size_t* union_rows = nullptr);
  /// Makes this network equal to `src` (a copy of the same shape), copying only the weight rows
  /// `src` changed since the previous CopyFrom (or all rows on the first call).
  void CopyFrom(SeanNetwork& src);
  /// Prepares `grad` for this network's shape.
  void ResetGrad(SeanGrad* grad) const;

  /// Changes whenever the parameters may have changed (updates, CopyFrom, and every call of a
  /// non-const parameter accessor below). Equal versions = same parameters (SeanAgent reuses the
  /// forward passes of its decisions in the next training step on that basis).
  uint64_t version() const { return version_; }

  // Parameter access (tests, diagnostics).
  double& W(int row, int j) { ++version_; return w_[static_cast<std::size_t>(row) * ld_ + j]; }
  double W(int row, int j) const { return w_[static_cast<std::size_t>(row) * ld_ + j]; }
  Eigen::MatrixXd& head_w() { ++version_; return head_w_; }   ///< paper: 2 x M (w^OFF, w^ON); dense: W2 (2 x M)
  Eigen::MatrixXd& head_b() { ++version_; return head_b_; }   ///< paper: 2 x M (b^OFF, b^ON); dense: b2 (2 x 1)
  const Eigen::MatrixXd& head_w() const { return head_w_; }
  const Eigen::MatrixXd& head_b() const { return head_b_; }
  std::vector<double>& gains() { ++version_; return gains_; }  ///< per-neuron gains (empty unless learn_input_gain)
  double Gain(int32_t neuron) const { return gains_.empty() ? options_.input_gain : gains_[neuron]; }
  /// (1/tau_li) beta^(T-1-t) for t = 0..T-1.
  std::vector<double> KappaCoefficients(int steps) const;

 private:
  const double* RowPtr(int32_t row) const { return w_.data() + static_cast<std::size_t>(row) * ld_; }
  Eigen::Map<const Eigen::VectorXd> RowMap(int32_t row) const { return Eigen::Map<const Eigen::VectorXd>(RowPtr(row), m_); }
  double Act(double x) const;
  void Head(SeanEval* eval) const;  // head of Evaluate on eval->v
  double ActGrad(double x, double act) const;  // derivative at x given act = Act(x)

  SeanNetworkOptions options_;
  SeanInputLayout layout_;
  int n_inputs_, n_rows_, m_;
  int ld_ = 0;                    // row stride of w_ (m_ + 8, see the constructor)
  std::vector<double> w_;         // n_rows_ x m_, row-major (one row of M weights per input neuron), stride ld_
  Eigen::MatrixXd head_w_, head_b_;
  std::vector<double> gains_;
  // changed-row tracking for CopyFrom
  std::vector<uint8_t> dirty_flag_;
  std::vector<int32_t> dirty_rows_;
  bool all_dirty_ = true;
  uint64_t version_ = 0;
  // ApplyBatchUpdate scratch
  std::vector<int32_t> batch_slot_, batch_rows_, batch_count_, batch_offset_, batch_sample_;
  std::vector<double> batch_kappa_, batch_acc_;
  // scratch (Encode is not thread-safe)
  mutable std::vector<double> coef_;
  mutable int coef_steps_ = -1;
  mutable std::vector<double*> batch_v_;  // EvaluateBatch scratch
};

/// SpikingJelly LIF backward (decay_input, hard reset, detach_reset = false) of one neuron over
/// steps t = 0..n-1 of its tape: given H_t, S_t, the inputs c_t and dL/dS_t, returns dL/dg for
/// E_t = g c_t. With sigma' = surrogate'(H_t - V_th):
///   dL/dH_t = dL/dS_t sigma'_t + dL/dV_t ((1 - S_t) + (V_r - H_t) sigma'_t)
///   dL/dV_{t-1} = dL/dH_t (1 - 1/tau),  dL/dE_t = dL/dH_t / tau,  dL/dV_{n-1} = 0.
double LifBackward(const double* h, const double* s, const double* c, const double* dl_ds, int n,
                   const SeanNetworkOptions& options);

}  // namespace the_sean
