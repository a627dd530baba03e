#include "the_sean/trigger/sean_network.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define TSB_SEAN_AVX512 1
#endif

#include "the_sean/util/cpu_features.hpp"
#include "the_sean/util/error.hpp"
#include "the_sean/util/rng.hpp"

namespace the_sean {

namespace {
const SeanNetworkOptions& Checked(const SeanNetworkOptions& o) {
  CheckOptions(o, "sean.network");
  return o;
}

// Sparse row sums of the LI forward and of the batch gradient:
//   y_j (+)= sum_k kappa_k X[idx_k][j]   (X row-major, rows of m doubles)
// in the order of the Eigen loops they replace: groups of four rows
// y += (kappa_0 x_0 + kappa_1 x_1) + (kappa_2 x_2 + kappa_3 x_3), then one row at a time. Every
// element j is computed by the same multiplications and additions in the same order whatever the
// vector width, so the AVX-512 kernel (8 lanes, y kept in registers over all rows) is bit-identical
// to the SSE2 one; this file is compiled with -ffp-contract=off (no FMA contraction,
// src/trigger/CMakeLists.txt). Test: SeanNetwork.ForwardAndBatchUpdateEqualTheGroupedScalarSums.
void SparseRowSumEigen(double* y, const int32_t* idx, const double* kappa, std::size_t n, const double* x, int m,
                       int ld) {
  Eigen::Map<Eigen::VectorXd> v(y, m);
  auto row = [x, m, ld, idx](std::size_t k) {
    return Eigen::Map<const Eigen::VectorXd>(x + static_cast<std::size_t>(idx[k]) * ld, m);
  };
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    v.noalias() += (kappa[k] * row(k) + kappa[k + 1] * row(k + 1)) + (kappa[k + 2] * row(k + 2) + kappa[k + 3] * row(k + 3));
  }
  for (; k < n; ++k) v.noalias() += kappa[k] * row(k);
}

#ifdef TSB_SEAN_AVX512
// One column of the sum, scalar, in the same grouped order (acc + y_j's sum over xj[idx_k ld]):
// the tails of the AVX-512 kernels below when m is not a multiple of 8.
inline double ColumnSum(double acc, const int32_t* idx, const double* kappa, std::size_t n, const double* xj, int ld) {
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    acc = acc + ((kappa[k] * xj[static_cast<std::size_t>(idx[k]) * ld] +
                  kappa[k + 1] * xj[static_cast<std::size_t>(idx[k + 1]) * ld]) +
                 (kappa[k + 2] * xj[static_cast<std::size_t>(idx[k + 2]) * ld] +
                  kappa[k + 3] * xj[static_cast<std::size_t>(idx[k + 3]) * ld]));
  }
  for (; k < n; ++k) acc = acc + kappa[k] * xj[static_cast<std::size_t>(idx[k]) * ld];
  return acc;
}


// Columns [j0, j0 + 8 NB) of y over all rows. The loops over the NB registers are unrolled so that
// acc stays in registers (without, GCC -O2 kept it in memory: one decision at 374 x 128 took 3.9 us
// instead of 2.4 us, results/sean/f32_kernel/README.md).
template <int NB>
__attribute__((target("avx512f"))) void SparseRowSumBlock(double* y, const int32_t* idx, const double* kappa,
                                                          std::size_t n, const double* x, int ld, int j0) {
  __m512d acc[NB];
#pragma GCC unroll 8
  for (int b = 0; b < NB; ++b) acc[b] = _mm512_loadu_pd(y + j0 + 8 * b);
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    const double* r0 = x + static_cast<std::size_t>(idx[k]) * ld + j0;
    const double* r1 = x + static_cast<std::size_t>(idx[k + 1]) * ld + j0;
    const double* r2 = x + static_cast<std::size_t>(idx[k + 2]) * ld + j0;
    const double* r3 = x + static_cast<std::size_t>(idx[k + 3]) * ld + j0;
    const __m512d k0 = _mm512_set1_pd(kappa[k]), k1 = _mm512_set1_pd(kappa[k + 1]);
    const __m512d k2 = _mm512_set1_pd(kappa[k + 2]), k3 = _mm512_set1_pd(kappa[k + 3]);
#pragma GCC unroll 8
    for (int b = 0; b < NB; ++b) {
      const __m512d t01 = _mm512_add_pd(_mm512_mul_pd(k0, _mm512_loadu_pd(r0 + 8 * b)),
                                        _mm512_mul_pd(k1, _mm512_loadu_pd(r1 + 8 * b)));
      const __m512d t23 = _mm512_add_pd(_mm512_mul_pd(k2, _mm512_loadu_pd(r2 + 8 * b)),
                                        _mm512_mul_pd(k3, _mm512_loadu_pd(r3 + 8 * b)));
      acc[b] = _mm512_add_pd(acc[b], _mm512_add_pd(t01, t23));
    }
  }
  for (; k < n; ++k) {
    const double* r = x + static_cast<std::size_t>(idx[k]) * ld + j0;
    const __m512d kk = _mm512_set1_pd(kappa[k]);
#pragma GCC unroll 8
    for (int b = 0; b < NB; ++b) acc[b] = _mm512_add_pd(acc[b], _mm512_mul_pd(kk, _mm512_loadu_pd(r + 8 * b)));
  }
#pragma GCC unroll 8
  for (int b = 0; b < NB; ++b) _mm512_storeu_pd(y + j0 + 8 * b, acc[b]);
}

__attribute__((target("avx512f"))) void SparseRowSumAvx512(double* y, const int32_t* idx, const double* kappa,
                                                           std::size_t n, const double* x, int m, int ld) {
  int j = 0;
  for (; j + 64 <= m; j += 64) SparseRowSumBlock<8>(y, idx, kappa, n, x, ld, j);
  for (; j + 8 <= m; j += 8) SparseRowSumBlock<1>(y, idx, kappa, n, x, ld, j);
  for (; j < m; ++j) y[j] = ColumnSum(y[j], idx, kappa, n, x + j, ld);  // scalar tail, same order
}

// The same sums for several outputs y_b over the same x (the forward passes of a training batch),
// 8 columns at a time for all outputs: the 8-column slice of W is reused from L1 by every sample
// instead of streaming whole rows from L2 once per sample. Same order per element as above.
// ManyLane: one output's rows; Group4 adds rows k..k+3 to 8 columns, Rest the rows from k on.
struct ManyLane {
  const int32_t* idx;
  const double* kappa;
  std::size_t n;
};

__attribute__((target("avx512f"))) inline __m512d Group4(__m512d acc, const ManyLane& l, std::size_t k,
                                                         const double* xj, int ld) {
  const __m512d t01 = _mm512_add_pd(
      _mm512_mul_pd(_mm512_set1_pd(l.kappa[k]), _mm512_loadu_pd(xj + static_cast<std::size_t>(l.idx[k]) * ld)),
      _mm512_mul_pd(_mm512_set1_pd(l.kappa[k + 1]), _mm512_loadu_pd(xj + static_cast<std::size_t>(l.idx[k + 1]) * ld)));
  const __m512d t23 = _mm512_add_pd(
      _mm512_mul_pd(_mm512_set1_pd(l.kappa[k + 2]), _mm512_loadu_pd(xj + static_cast<std::size_t>(l.idx[k + 2]) * ld)),
      _mm512_mul_pd(_mm512_set1_pd(l.kappa[k + 3]), _mm512_loadu_pd(xj + static_cast<std::size_t>(l.idx[k + 3]) * ld)));
  return _mm512_add_pd(acc, _mm512_add_pd(t01, t23));
}

__attribute__((target("avx512f"))) inline __m512d Rest(__m512d acc, const ManyLane& l, std::size_t k,
                                                       const double* xj, int ld) {
  for (std::size_t g = k; g + 4 <= l.n; g += 4) acc = Group4(acc, l, g, xj, ld);
  for (std::size_t r = l.n & ~std::size_t(3); r < l.n; ++r) {
    acc = _mm512_add_pd(acc, _mm512_mul_pd(_mm512_set1_pd(l.kappa[r]),
                                           _mm512_loadu_pd(xj + static_cast<std::size_t>(l.idx[r]) * ld)));
  }
  return acc;
}

__attribute__((target("avx512f"))) void SparseRowSumManyAvx512(double* const* ys, const SeanTrace* const* tr,
                                                               std::size_t nb, const double* x, int m, int ld) {
  int j0 = 0;
  for (; j0 + 8 <= m; j0 += 8) {
    const double* xj = x + j0;
    std::size_t b = 0;
    for (; b + 2 <= nb; b += 2) {  // two outputs at a time: independent add chains
      const ManyLane l0{tr[b]->row.data(), tr[b]->kappa.data(), tr[b]->row.size()};
      const ManyLane l1{tr[b + 1]->row.data(), tr[b + 1]->kappa.data(), tr[b + 1]->row.size()};
      __m512d a0 = _mm512_loadu_pd(ys[b] + j0), a1 = _mm512_loadu_pd(ys[b + 1] + j0);
      const std::size_t both = std::min(l0.n, l1.n) & ~std::size_t(3);
      std::size_t k = 0;
      for (; k < both; k += 4) {
        a0 = Group4(a0, l0, k, xj, ld);
        a1 = Group4(a1, l1, k, xj, ld);
      }
      _mm512_storeu_pd(ys[b] + j0, Rest(a0, l0, k, xj, ld));
      _mm512_storeu_pd(ys[b + 1] + j0, Rest(a1, l1, k, xj, ld));
    }
    for (; b < nb; ++b) {
      const ManyLane l{tr[b]->row.data(), tr[b]->kappa.data(), tr[b]->row.size()};
      _mm512_storeu_pd(ys[b] + j0, Rest(_mm512_loadu_pd(ys[b] + j0), l, 0, xj, ld));
    }
  }
  for (; j0 < m; ++j0) {  // scalar tail, same order
    for (std::size_t b = 0; b < nb; ++b) {
      ys[b][j0] = ColumnSum(ys[b][j0], tr[b]->row.data(), tr[b]->kappa.data(), tr[b]->row.size(), x + j0, ld);
    }
  }
}
#endif

// Neuron of each event of a window (the cell lookup of SeanInputLayout::Count, coordinates clamped
// to the sensor) and whether any event lies outside it; and whether every time of ts[0, n) lies in
// (lo, hi]. Integer work only: the AVX-512 versions give exactly the scalar results.
bool NeuronIdsScalar(const uint16_t* xs, const uint16_t* ys, const uint8_t* ps, std::size_t n, const int32_t* cell_of_x,
                     const int32_t* row_of_y, unsigned w1, unsigned h1, bool split, int32_t* out) {
  bool outside = false;
  for (std::size_t e = 0; e < n; ++e) {
    const unsigned x = xs[e], y = ys[e];
    outside |= (x > w1) | (y > h1);
    const int32_t cell = row_of_y[std::min(y, h1)] + cell_of_x[std::min(x, w1)];
    out[e] = split ? cell * 2 + (ps[e] ? 1 : 0) : cell;
  }
  return outside;
}

bool TimesInScalar(const int64_t* ts, std::size_t n, int64_t lo, int64_t hi) {
  bool in = true;
  for (std::size_t e = 0; e < n; ++e) in &= (ts[e] > lo) & (ts[e] <= hi);
  return in;
}

#ifdef TSB_SEAN_AVX512
// shift >= 0: cell_px = 2^shift, and the cell is (y >> shift) cells_x + (x >> shift), the same value
// as the tables give, without the two gathers.
__attribute__((target("avx512f"))) bool NeuronIdsAvx512(const uint16_t* xs, const uint16_t* ys, const uint8_t* ps,
                                                        std::size_t n, const int32_t* cell_of_x,
                                                        const int32_t* row_of_y, unsigned w1, unsigned h1, bool split,
                                                        int shift, int cells_x, int32_t* out) {
  const __m512i vcx = _mm512_set1_epi32(cells_x);
  const __m128i vsh = _mm_cvtsi32_si128(shift < 0 ? 0 : shift);
  const __m512i vw1 = _mm512_set1_epi32(static_cast<int>(w1)), vh1 = _mm512_set1_epi32(static_cast<int>(h1));
  const __m512i one = _mm512_set1_epi32(1), zero = _mm512_setzero_si512();
  const __mmask16 all = 0xffff;  // zero-masked forms: GCC 12's unmasked ones warn (-Wmaybe-uninitialized, PR 105593)
  __mmask16 bad = 0;
  std::size_t e = 0;
  for (; e + 16 <= n; e += 16) {
    __m512i x = _mm512_maskz_cvtepu16_epi32(all, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(xs + e)));
    __m512i y = _mm512_maskz_cvtepu16_epi32(all, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(ys + e)));
    bad |= _mm512_cmpgt_epu32_mask(x, vw1) | _mm512_cmpgt_epu32_mask(y, vh1);
    x = _mm512_maskz_min_epu32(all, x, vw1);
    y = _mm512_maskz_min_epu32(all, y, vh1);
    __m512i cell =
        shift >= 0
            ? _mm512_add_epi32(_mm512_mullo_epi32(_mm512_maskz_srl_epi32(all, y, vsh), vcx),
                               _mm512_maskz_srl_epi32(all, x, vsh))
            : _mm512_add_epi32(_mm512_mask_i32gather_epi32(zero, all, y, row_of_y, 4),
                               _mm512_mask_i32gather_epi32(zero, all, x, cell_of_x, 4));
    if (split) {
      const __m512i p = _mm512_maskz_cvtepu8_epi32(all, _mm_loadu_si128(reinterpret_cast<const __m128i*>(ps + e)));
      const __m512i twice = _mm512_add_epi32(cell, cell);
      cell = _mm512_mask_add_epi32(twice, _mm512_test_epi32_mask(p, p), twice, one);
    }
    _mm512_storeu_si512(out + e, cell);
  }
  const bool tail = NeuronIdsScalar(xs + e, ys + e, ps + e, n - e, cell_of_x, row_of_y, w1, h1, split, out + e);
  return bad != 0 || tail;
}

__attribute__((target("avx512f"))) bool TimesInAvx512(const int64_t* ts, std::size_t n, int64_t lo, int64_t hi) {
  const __m512i vlo = _mm512_set1_epi64(lo), vhi = _mm512_set1_epi64(hi);
  __mmask8 ok = 0xff;
  std::size_t e = 0;
  for (; e + 8 <= n; e += 8) {
    const __m512i t = _mm512_loadu_si512(ts + e);
    ok &= _mm512_cmpgt_epi64_mask(t, vlo) & _mm512_cmple_epi64_mask(t, vhi);
  }
  return ok == 0xff && TimesInScalar(ts + e, n - e, lo, hi);
}
#endif

bool NeuronIds(const uint16_t* xs, const uint16_t* ys, const uint8_t* ps, std::size_t n, const int32_t* cell_of_x,
               const int32_t* row_of_y, unsigned w1, unsigned h1, bool split, int shift, int cells_x, int32_t* out) {
#ifdef TSB_SEAN_AVX512
  if (CpuHasAvx512f()) return NeuronIdsAvx512(xs, ys, ps, n, cell_of_x, row_of_y, w1, h1, split, shift, cells_x, out);
#else
  (void)shift;
  (void)cells_x;
#endif
  return NeuronIdsScalar(xs, ys, ps, n, cell_of_x, row_of_y, w1, h1, split, out);
}

bool TimesIn(const int64_t* ts, std::size_t n, int64_t lo, int64_t hi) {
#ifdef TSB_SEAN_AVX512
  if (CpuHasAvx512f()) return TimesInAvx512(ts, n, lo, hi);
#endif
  return TimesInScalar(ts, n, lo, hi);
}

void SparseRowSum(double* y, const int32_t* idx, const double* kappa, std::size_t n, const double* x, int m, int ld) {
#ifdef TSB_SEAN_AVX512
  if (CpuHasAvx512f()) {
    SparseRowSumAvx512(y, idx, kappa, n, x, m, ld);
    return;
  }
#endif
  SparseRowSumEigen(y, idx, kappa, n, x, m, ld);
}

void SparseRowSumMany(double* const* ys, const SeanTrace* const* tr, std::size_t nb, const double* x, int m, int ld) {
#ifdef TSB_SEAN_AVX512
  if (CpuHasAvx512f()) {
    SparseRowSumManyAvx512(ys, tr, nb, x, m, ld);
    return;
  }
#endif
  for (std::size_t b = 0; b < nb; ++b) {
    SparseRowSumEigen(ys[b], tr[b]->row.data(), tr[b]->kappa.data(), tr[b]->row.size(), x, m, ld);
  }
}
}  // namespace

int SeanCellPx(const SeanNetworkOptions& o, int width, int height) {
  if (o.cell_px > 0) return o.cell_px;
  return static_cast<int64_t>(width) * height <= 346LL * 260LL ? 8 : 16;
}

double Logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

double SigmoidSurrogateGrad(double x, double alpha) {
  const double s = Logistic(alpha * x);
  return alpha * s * (1.0 - s);
}

// ---------------------------------------------------------------------------------------------
// SeanGrad

void SeanGrad::Reset(int rows, int hidden, int head_cols) {
  hidden_ = hidden;
  slot_.assign(static_cast<std::size_t>(rows), -1);
  gain_slot_.assign(static_cast<std::size_t>(rows), -1);
  rows_.clear();
  w_.clear();
  gain_rows.clear();
  gain.clear();
  head_w = Eigen::MatrixXd::Zero(2, hidden);
  head_b = Eigen::MatrixXd::Zero(2, head_cols);
}

void SeanGrad::Clear() {
  for (int32_t r : rows_) slot_[r] = -1;
  for (int32_t r : gain_rows) gain_slot_[r] = -1;
  rows_.clear();
  w_.clear();
  gain_rows.clear();
  gain.clear();
  head_w.setZero();
  head_b.setZero();
}

double* SeanGrad::Row(int32_t r) {
  int32_t& s = slot_[r];
  if (s < 0) {
    s = static_cast<int32_t>(rows_.size());
    rows_.push_back(r);
    w_.resize(w_.size() + hidden_, 0.0);
  }
  return w_.data() + static_cast<std::size_t>(s) * hidden_;
}

double SeanGrad::SquaredNorm() const {
  double n = head_w.squaredNorm() + head_b.squaredNorm();
  for (double x : w_) n += x * x;
  for (double x : gain) n += x * x;
  return n;
}

void SeanGrad::Scale(double f) {
  head_w *= f;
  head_b *= f;
  for (double& x : w_) x *= f;
  for (double& x : gain) x *= f;
}

// ---------------------------------------------------------------------------------------------
// SeanNetwork

SeanInputLayout::SeanInputLayout(const SeanNetworkOptions& options, int width, int height)
    : width_(width), height_(height) {
  TSB_ENSURE(width > 0 && height > 0, ConfigError, "SEAN network: sensor size {}x{} must be positive", width,
             height);
  TSB_ENSURE(options.cell_px >= 0, ConfigError, "invalid option sean.network.cell_px = {}: must be >= 0",
             options.cell_px);
  cell_px_ = SeanCellPx(options, width, height);
  cell_shift_ = (cell_px_ & (cell_px_ - 1)) == 0 ? __builtin_ctz(static_cast<unsigned>(cell_px_)) : -1;
  cells_x_ = (width + cell_px_ - 1) / cell_px_;
  cells_y_ = (height + cell_px_ - 1) / cell_px_;
  channels_ = options.split_polarity ? 2 : 1;
  step_ns_ = static_cast<int64_t>(options.step_us) * 1000;
  slot_.assign(static_cast<std::size_t>(num_neurons()), -1);
  // Lookup tables instead of two integer divisions per event (Count is the hot loop).
  cell_of_x_.resize(static_cast<std::size_t>(width));
  for (int x = 0; x < width; ++x) cell_of_x_[x] = x / cell_px_;
  row_of_y_.resize(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) row_of_y_[y] = (y / cell_px_) * cells_x_;
}

int32_t SeanInputLayout::NeuronOf(int x, int y, int polarity) const {
  const int32_t cell = (y / cell_px_) * cells_x_ + x / cell_px_;
  return channels_ == 2 ? cell * 2 + (polarity ? 1 : 0) : cell;
}

SeanNetwork::SeanNetwork(const SeanNetworkOptions& options, int width, int height, uint64_t seed)
    : options_(Checked(options)), layout_(options, width, height) {
  options_.cell_px = SeanCellPx(options, width, height);
  n_inputs_ = layout_.num_neurons();
  n_rows_ = n_inputs_ + (options_.idle_input_ticks > 0 ? 1 : 0);
  m_ = options_.hidden;

  Rng rng(HashKeys(seed, 0x5ea17e7ULL));
  const double bound = 1.0 / std::sqrt(static_cast<double>(n_rows_));
  // Rows padded by 8 doubles: a stride of 1 KB (M = 128) would map the same columns of all rows to
  // a few L1 sets (the batched forward reads 8 columns of every row). Initialised in the same order.
  ld_ = m_ + 8;
  w_.assign(static_cast<std::size_t>(n_rows_) * ld_, 0.0);
  for (int r = 0; r < n_rows_; ++r) {
    for (int j = 0; j < m_; ++j) w_[static_cast<std::size_t>(r) * ld_ + j] = rng.Uniform(-bound, bound);
  }
  if (options_.head == SeanHead::kPaper) {
    head_w_.resize(2, m_);
    head_b_.resize(2, m_);
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < m_; ++j) head_w_(a, j) = rng.Uniform(-1.0, 1.0);
    }
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < m_; ++j) head_b_(a, j) = rng.Uniform(-1.0, 1.0);
    }
  } else {
    const double b2 = 1.0 / std::sqrt(static_cast<double>(m_));
    head_w_.resize(2, m_);
    head_b_.resize(2, 1);
    for (int a = 0; a < 2; ++a) {
      for (int j = 0; j < m_; ++j) head_w_(a, j) = rng.Uniform(-b2, b2);
    }
    for (int a = 0; a < 2; ++a) head_b_(a, 0) = rng.Uniform(-b2, b2);
  }
  if (options_.learn_input_gain) gains_.assign(static_cast<std::size_t>(n_inputs_), options_.input_gain);
  dirty_flag_.assign(static_cast<std::size_t>(n_rows_), 0);
  batch_slot_.assign(static_cast<std::size_t>(n_rows_), -1);
}

std::vector<double> SeanNetwork::KappaCoefficients(int steps) const {
  std::vector<double> c(static_cast<std::size_t>(steps));
  const double beta = 1.0 - 1.0 / options_.tau_li;
  double v = 1.0 / options_.tau_li;
  for (int t = steps - 1; t >= 0; --t) {
    c[t] = v;
    v *= beta;
  }
  return c;
}

SeanCounts SeanInputLayout::Count(const EventArray& events, std::size_t begin, std::size_t end, int64_t t_end_ns,
                                  int steps) const {
  TSB_ENSURE(steps >= 1 && steps <= 10000, ConfigError, "SEAN: {} network steps per decision window (allowed 1..10000)",
             steps);
  TSB_ENSURE(begin <= end && end <= events.size(), InternalError, "SEAN: event range [{}, {}) of {} events", begin, end,
             events.size());
  const int64_t step_ns = step_ns_;
  const int64_t t0 = t_end_ns - static_cast<int64_t>(steps) * step_ns;
  SeanCounts c;
  c.steps = steps;
  c.n_events = static_cast<int64_t>(end - begin);
  const int64_t* ts = events.t_ns.data();
  const uint16_t* xs = events.x.data();
  const uint16_t* ys = events.y.data();
  const uint8_t* ps = events.p.data();
  const int32_t* cell_of_x = cell_of_x_.data();
  const int32_t* row_of_y = row_of_y_.data();
  const int width = width_, height = height_;
  const bool split = channels_ == 2;

  // Step of an event: k = ceil((t - t0) / step) - 1 clamped to [0, T-1], i.e. step k covers
  // (t0 + k step, t0 + (k+1) step], step 0 extends to -inf and step T-1 to +inf.
  // For time-ordered input the events of step k are [seg[k], seg[k+1]), seg from a binary search
  // of the step ends. Pass 1 checks every event against its step's interval; an unordered window
  // (whose split is then meaningless) is recounted with the formula per event. Same k either way
  // (test SeanCount.IncrementalStepsEqualTheFormula).
  std::vector<std::size_t>& seg = seg_;
  seg.assign(static_cast<std::size_t>(steps) + 1, end);
  seg[0] = begin;
  for (int k = 0; k + 1 < steps; ++k) {
    const int64_t hi = t0 + static_cast<int64_t>(k + 1) * step_ns;
    std::size_t lo = seg[k], n = end - lo;  // first event with t > hi in [seg[k], end)
    while (n > 0) {
      const std::size_t half = n / 2;
      if (ts[lo + half] <= hi) {
        lo += half + 1;
        n -= half + 1;
      } else {
        n = half;
      }
    }
    seg[k + 1] = lo;
  }

  // Pass 1: active neurons in order of first event (slot_ marks them), integer counts per neuron
  // and step in a dense [neurons x T x lanes] table: consecutive events go to different lanes, so
  // increments of one counter by neighbouring events in the same cell (on the DSEC twins ~1 % of
  // consecutive events at 32 px cells; a sensor's readout bursts may give more) do not wait for each
  // other; pass 2 sums the lanes. Integer counts: exact below 2^24 per step. The neurons come from
  // NeuronIds (coordinates clamped, an outside-sensor flag) and each step's times from TimesIn, both
  // before the counting; acted on after the pass: out-of-sensor events throw, an unordered window is
  // recounted by the formula.
  const std::size_t cells = static_cast<std::size_t>(num_neurons()) * static_cast<std::size_t>(steps);
  const std::size_t lanes = cells <= (std::size_t{1} << 16) ? kCountLanes : 1;
  if (dense_.size() < cells * lanes) dense_.resize(cells * lanes, 0);  // all zero between calls
  int32_t* dense = dense_.data();
  int32_t* seen = slot_.data();
  if (order_.size() < static_cast<std::size_t>(num_neurons())) order_.resize(static_cast<std::size_t>(num_neurons()));
  int32_t* order = order_.data();
  std::size_t n_active = 0;
  const unsigned w1 = static_cast<unsigned>(width - 1), h1 = static_cast<unsigned>(height - 1);
  // Neuron of every event first (vectorised, clamped index), then the counting proper.
  if (nid_.size() < end - begin) nid_.resize(end - begin);
  int32_t* nid = nid_.data() - begin;  // nid[e] for e in [begin, end)
  const bool outside =
      NeuronIds(xs + begin, ys + begin, ps + begin, end - begin, cell_of_x, row_of_y, w1, h1, split, cell_shift_,
                cells_x_, nid + begin);
  auto neuron_of = [&](std::size_t e) -> int32_t {
    const int32_t n = nid[e];
    if (seen[n] < 0) {
      seen[n] = 0;
      order[n_active++] = n;
    }
    return n;
  };
  auto clear = [&]() {
    for (std::size_t a = 0; a < n_active; ++a) {
      std::fill_n(dense + static_cast<std::size_t>(order[a]) * steps * lanes, steps * lanes, 0);
      seen[order[a]] = -1;
    }
    n_active = 0;
  };
  bool ordered = true;
  for (int k = 0; k < steps; ++k) {
    const int64_t lo = k == 0 ? std::numeric_limits<int64_t>::min() : t0 + static_cast<int64_t>(k) * step_ns;
    const int64_t hi = k == steps - 1 ? std::numeric_limits<int64_t>::max() : t0 + static_cast<int64_t>(k + 1) * step_ns;
    std::size_t e = seg[k];
    const std::size_t e_end = seg[k + 1];
    ordered &= TimesIn(ts + e, e_end - e, lo, hi);
    if (lanes == kCountLanes) {
      for (; e + kCountLanes <= e_end; e += kCountLanes) {
        for (std::size_t l = 0; l < kCountLanes; ++l) {
          ++dense[(static_cast<std::size_t>(neuron_of(e + l)) * steps + k) * kCountLanes + l];
        }
      }
    }
    for (std::size_t l = 0; e < e_end; ++e, l += lanes == 1 ? 0 : 1) {  // < kCountLanes left
      ++dense[(static_cast<std::size_t>(neuron_of(e)) * steps + k) * lanes + l];
    }
  }
  if (!outside && !ordered) {
    clear();
    for (std::size_t e = begin; e < end; ++e) {
      const int64_t d = ts[e] - t0;
      int64_t k = d <= 0 ? 0 : (d + step_ns - 1) / step_ns - 1;
      if (k >= steps) k = steps - 1;
      ++dense[static_cast<std::size_t>(neuron_of(e)) * steps * lanes + static_cast<std::size_t>(k) * lanes];
    }
  }
  if (outside) {
    clear();
    for (std::size_t e = begin; e < end; ++e) {
      TSB_ENSURE(xs[e] < width && ys[e] < height, DataError, "SEAN: event {} at ({}, {}) outside the {}x{} sensor", e,
                 xs[e], ys[e], width, height);
    }
  }
  // Pass 2: sparse entries per neuron; clear the scratch.
  c.neuron.assign(order, order + n_active);
  c.offset.reserve(n_active + 1);
  c.offset.push_back(0);
  c.step.reserve(n_active * static_cast<std::size_t>(steps));
  c.count.reserve(n_active * static_cast<std::size_t>(steps));
  for (std::size_t a = 0; a < n_active; ++a) {
    int32_t* row = dense + static_cast<std::size_t>(order[a]) * steps * lanes;
    for (int t = 0; t < steps; ++t) {
      int32_t sum = 0;
      for (std::size_t l = 0; l < lanes; ++l) {
        sum += row[static_cast<std::size_t>(t) * lanes + l];
        row[static_cast<std::size_t>(t) * lanes + l] = 0;
      }
      if (sum != 0) {
        c.step.push_back(static_cast<int16_t>(t));
        c.count.push_back(static_cast<float>(sum));
      }
    }
    c.offset.push_back(static_cast<int32_t>(c.step.size()));
    seen[order[a]] = -1;
  }
  return c;
}

void SeanNetwork::Encode(const SeanCounts& counts, double idle, SeanTrace* trace, SeanLifTape* tape) const {
  const int T = counts.steps;
  if (coef_steps_ != T) {
    coef_ = KappaCoefficients(T);
    coef_steps_ = T;
  }
  const double inv_tau = 1.0 / options_.tau;
  const double vr = options_.v_reset, vth = options_.v_threshold;
  trace->row.clear();
  trace->kappa.clear();
  trace->n_spikes = 0;
  trace->n_cell_steps = 0;
  if (tape) {
    tape->first.clear();
    tape->offset.assign(1, 0);
    tape->h.clear();
    tape->s.clear();
    tape->e.clear();
  }
  for (std::size_t k = 0; k < counts.active(); ++k) {
    const int32_t n = counts.neuron[k];
    const double g = Gain(n);
    const int32_t e0 = counts.offset[k], e1 = counts.offset[k + 1];
    const int first = counts.step[e0];
    // Without a tape, steps after the last input cannot fire (see the file comment).
    const int last = tape ? T - 1 : counts.step[e1 - 1];
    double v = vr;  // V before `first` is exactly V_r
    double kappa = 0.0;
    int32_t e = e0;
    if (tape) tape->first.push_back(first);
    for (int t = first; t <= last; ++t) {
      double c = 0.0;
      if (e < e1 && counts.step[e] == t) c = counts.count[e++];
      const double h = v + inv_tau * (-(v - vr) + g * c);  // eq. 8
      const double s = (h - vth >= 0.0) ? 1.0 : 0.0;        // eq. 6, Theta(0) = 1
      v = h * (1.0 - s) + vr * s;                           // eq. 7, hard reset
      if (s != 0.0) {
        kappa += coef_[t];
        ++trace->n_spikes;
      }
      if (tape) {
        tape->h.push_back(h);
        tape->s.push_back(s);
        tape->e.push_back(c);
      }
    }
    trace->n_cell_steps += last - first + 1;
    if (tape) tape->offset.push_back(static_cast<int32_t>(tape->h.size()));
    if (kappa != 0.0) {
      trace->row.push_back(n);
      trace->kappa.push_back(kappa);
    }
  }
  if (options_.idle_input_ticks > 0 && idle != 0.0) {
    trace->row.push_back(n_inputs_);
    trace->kappa.push_back(idle);
  }
}

SeanState SeanNetwork::MakeState(std::shared_ptr<const SeanCounts> counts, double idle) const {
  SeanState s;
  s.counts = std::move(counts);
  s.idle = idle;
  Encode(*s.counts, idle, &s.trace);
  return s;
}

SeanState SeanNetwork::MakeState(std::shared_ptr<const SeanCounts> counts, double idle, const SeanTrace& encoded) const {
  TSB_ASSERT(!options_.learn_input_gain);
  SeanState s;
  s.counts = std::move(counts);
  s.idle = idle;
  s.trace = encoded;
  if (options_.idle_input_ticks > 0 && idle != 0.0) {  // as Encode
    s.trace.row.push_back(n_inputs_);
    s.trace.kappa.push_back(idle);
  }
  return s;
}

double SeanNetwork::Act(double x) const {
  return options_.activation == SeanActivation::kLogistic ? Logistic(x) : (x > 0.0 ? x : 0.0);
}

double SeanNetwork::ActGrad(double x, double act) const {
  return options_.activation == SeanActivation::kLogistic ? act * (1.0 - act) : (x > 0.0 ? 1.0 : 0.0);
}

void SeanNetwork::Evaluate(const SeanTrace& trace, SeanEval* eval) const {
  Eigen::VectorXd& v = eval->v;
  v.setConstant(m_, options_.v_reset);
  // V_j = V_r + sum_i kappa_i W_ij, four rows at a time (same order online and in replay).
  SparseRowSum(v.data(), trace.row.data(), trace.kappa.data(), trace.row.size(), w_.data(), m_, ld_);
  Head(eval);
}

void SeanNetwork::EvaluateBatch(const SeanTrace* const* traces, std::size_t n, SeanEval* evals) const {
  batch_v_.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    evals[b].v.setConstant(m_, options_.v_reset);
    batch_v_[b] = evals[b].v.data();
  }
  SparseRowSumMany(batch_v_.data(), traces, n, w_.data(), m_, ld_);
  for (std::size_t b = 0; b < n; ++b) Head(&evals[b]);
}

void SeanNetwork::Head(SeanEval* eval) const {
  const double* vp = eval->v.data();
  eval->act.resize(2, m_);
  if (options_.head == SeanHead::kPaper) {
    for (int a = 0; a < 2; ++a) {
      double q = 0.0;
      for (int j = 0; j < m_; ++j) {
        const double s = Act(head_w_(a, j) * vp[j] + head_b_(a, j));
        eval->act(a, j) = s;
        q += s;
      }
      eval->q[a] = q;
    }
  } else {
    for (int j = 0; j < m_; ++j) {
      eval->act(0, j) = Act(vp[j]);
      eval->act(1, j) = 0.0;
    }
    for (int a = 0; a < 2; ++a) {
      double q = head_b_(a, 0);
      for (int j = 0; j < m_; ++j) q += head_w_(a, j) * eval->act(0, j);
      eval->q[a] = q;
    }
  }
}

void SeanNetwork::Evaluate(const SeanState& state, SeanEval* eval, SeanTrace* scratch_trace,
                           SeanLifTape* tape) const {
  if (options_.learn_input_gain || tape) {
    TSB_ASSERT(scratch_trace != nullptr);
    Encode(*state.counts, state.idle, scratch_trace, tape);
    Evaluate(*scratch_trace, eval);
  } else {
    Evaluate(state.trace, eval);
  }
}

void SeanNetwork::ResetGrad(SeanGrad* grad) const { grad->Reset(n_rows_, m_, static_cast<int>(head_b_.cols())); }

void SeanNetwork::BackwardHead(const SeanEval& eval, const std::array<double, 2>& dq, double weight, SeanGrad* grad,
                               double* dv) const {
  std::fill(dv, dv + m_, 0.0);
  const Eigen::VectorXd& v = eval.v;
  if (options_.head == SeanHead::kPaper) {
    for (int a = 0; a < 2; ++a) {
      if (dq[a] == 0.0) continue;
      const double d = weight * dq[a];
      for (int j = 0; j < m_; ++j) {
        const double u = head_w_(a, j) * v[j] + head_b_(a, j);
        const double du = d * ActGrad(u, eval.act(a, j));
        grad->head_w(a, j) += du * v[j];
        grad->head_b(a, j) += du;
        dv[j] += du * head_w_(a, j);
      }
    }
  } else {
    for (int a = 0; a < 2; ++a) {
      if (dq[a] == 0.0) continue;
      const double d = weight * dq[a];
      for (int j = 0; j < m_; ++j) {
        grad->head_w(a, j) += d * eval.act(0, j);
        dv[j] += d * head_w_(a, j);
      }
      grad->head_b(a, 0) += d;
    }
    for (int j = 0; j < m_; ++j) dv[j] *= ActGrad(v[j], eval.act(0, j));
  }
}

void SeanNetwork::BackwardW(const SeanTrace& trace, const double* dv, SeanGrad* grad) const {
  // dL/dW_ij = dL/dV_j kappa_i (closed-form BPTT through the LI layer).
  const Eigen::Map<const Eigen::VectorXd> d(dv, m_);
  for (std::size_t k = 0; k < trace.row.size(); ++k) {
    Eigen::Map<Eigen::VectorXd>(grad->Row(trace.row[k]), m_).noalias() += trace.kappa[k] * d;
  }
}

void SeanNetwork::BackwardGains(const SeanCounts& counts, const SeanLifTape& tape, const double* dv,
                                SeanGrad* grad) const {
  // dL/dS_t = (sum_j W_ij dL/dV_j) (1/tau_li) beta^(T-1-t), then the LIF backward.
  TSB_ASSERT(options_.learn_input_gain && tape.first.size() == counts.active());
  const std::vector<double> coef = KappaCoefficients(counts.steps);
  std::vector<double> dl_ds;
  for (std::size_t k = 0; k < counts.active(); ++k) {
    const int32_t n = counts.neuron[k];
    const double gsum = RowMap(n).dot(Eigen::Map<const Eigen::VectorXd>(dv, m_));
    const int first = tape.first[k];
    const int len = tape.offset[k + 1] - tape.offset[k];
    dl_ds.resize(static_cast<std::size_t>(len));
    for (int t = 0; t < len; ++t) dl_ds[t] = gsum * coef[first + t];
    const int32_t o = tape.offset[k];
    const double dg = LifBackward(tape.h.data() + o, tape.s.data() + o, tape.e.data() + o, dl_ds.data(), len, options_);
    int32_t& s = grad->gain_slot_[n];
    if (s < 0) {
      s = static_cast<int32_t>(grad->gain_rows.size());
      grad->gain_rows.push_back(n);
      grad->gain.push_back(0.0);
    }
    grad->gain[s] += dg;
  }
}

void SeanNetwork::Backward(const SeanTrace& trace, const SeanEval& eval, const std::array<double, 2>& dq,
                           double weight, SeanGrad* grad, const SeanCounts* counts, const SeanLifTape* tape) const {
  std::vector<double> dv(static_cast<std::size_t>(m_));
  BackwardHead(eval, dq, weight, grad, dv.data());
  BackwardW(trace, dv.data(), grad);
  if (options_.learn_input_gain) {
    TSB_ASSERT(counts != nullptr && tape != nullptr);
    BackwardGains(*counts, *tape, dv.data(), grad);
  }
}

void SeanNetwork::ApplyGradient(const SeanGrad& grad, double lr) {
  for (std::size_t k = 0; k < grad.rows().size(); ++k) {
    const int32_t r = grad.rows()[k];
    Eigen::Map<Eigen::VectorXd> w(w_.data() + static_cast<std::size_t>(r) * ld_, m_);
    w -= lr * Eigen::Map<const Eigen::VectorXd>(grad.RowData(k), m_);
    if (!dirty_flag_[r]) {
      dirty_flag_[r] = 1;
      dirty_rows_.push_back(r);
    }
  }
  head_w_ -= lr * grad.head_w;
  head_b_ -= lr * grad.head_b;
  for (std::size_t k = 0; k < grad.gain_rows.size(); ++k) gains_[grad.gain_rows[k]] -= lr * grad.gain[k];
  ++version_;
}

double SeanNetwork::ApplyBatchUpdate(const std::vector<const SeanTrace*>& traces, const std::vector<double>& dv,
                                     SeanGrad* grad, double lr, double max_norm, std::size_t* union_rows) {
  const std::size_t nb = traces.size();
  TSB_ASSERT(dv.size() == nb * static_cast<std::size_t>(m_));
  // Rows of the union of the traces, entries (sample, kappa) in sample order (CSR).
  batch_rows_.clear();
  for (std::size_t b = 0; b < nb; ++b) {
    for (int32_t r : traces[b]->row) {
      int32_t& s = batch_slot_[r];
      if (s < 0) {
        s = static_cast<int32_t>(batch_rows_.size());
        batch_rows_.push_back(r);
        batch_count_.push_back(0);
      }
      ++batch_count_[s];
    }
  }
  const std::size_t nr = batch_rows_.size();
  if (union_rows) *union_rows = nr;
  batch_offset_.assign(nr + 1, 0);
  for (std::size_t k = 0; k < nr; ++k) batch_offset_[k + 1] = batch_offset_[k] + batch_count_[k];
  batch_sample_.resize(static_cast<std::size_t>(batch_offset_[nr]));
  batch_kappa_.resize(batch_sample_.size());
  for (std::size_t k = 0; k < nr; ++k) batch_count_[k] = batch_offset_[k];  // fill cursor
  for (std::size_t b = 0; b < nb; ++b) {
    const SeanTrace& t = *traces[b];
    for (std::size_t e = 0; e < t.row.size(); ++e) {
      const int32_t pos = batch_count_[batch_slot_[t.row[e]]]++;
      batch_sample_[pos] = static_cast<int32_t>(b);
      batch_kappa_[pos] = t.kappa[e];
    }
  }
  // Gradient rows g_i = sum_b kappa_bi dv_b (row-contiguous buffer), their squared norm, the step.
  batch_acc_.resize(nr * static_cast<std::size_t>(m_));
  double norm2 = grad->head_w.squaredNorm() + grad->head_b.squaredNorm();
  for (double g : grad->gain) norm2 += g * g;
  for (std::size_t k = 0; k < nr; ++k) {
    Eigen::Map<Eigen::VectorXd> acc(batch_acc_.data() + k * m_, m_);
    acc.setZero();
    const int32_t e0 = batch_offset_[k];
    SparseRowSum(acc.data(), batch_sample_.data() + e0, batch_kappa_.data() + e0,
                 static_cast<std::size_t>(batch_offset_[k + 1] - e0), dv.data(), m_, m_);
    norm2 += acc.squaredNorm();
  }
  const double norm = std::sqrt(norm2);
  const double step = lr * ((max_norm > 0.0 && norm > max_norm) ? max_norm / norm : 1.0);
  for (std::size_t k = 0; k < nr; ++k) {
    const int32_t r = batch_rows_[k];
    Eigen::Map<Eigen::VectorXd>(w_.data() + static_cast<std::size_t>(r) * ld_, m_) -=
        step * Eigen::Map<const Eigen::VectorXd>(batch_acc_.data() + k * m_, m_);
    if (!dirty_flag_[r]) {
      dirty_flag_[r] = 1;
      dirty_rows_.push_back(r);
    }
    batch_slot_[r] = -1;
  }
  batch_count_.clear();
  head_w_ -= step * grad->head_w;
  head_b_ -= step * grad->head_b;
  for (std::size_t k = 0; k < grad->gain_rows.size(); ++k) gains_[grad->gain_rows[k]] -= step * grad->gain[k];
  ++version_;
  return norm;
}

void SeanNetwork::CopyFrom(SeanNetwork& src) {
  TSB_ASSERT(src.w_.size() == w_.size() && src.m_ == m_ && src.ld_ == ld_);
  if (src.all_dirty_) {
    w_ = src.w_;
  } else {
    for (int32_t r : src.dirty_rows_) {
      std::copy_n(src.w_.data() + static_cast<std::size_t>(r) * ld_, m_, w_.data() + static_cast<std::size_t>(r) * ld_);
    }
  }
  for (int32_t r : src.dirty_rows_) src.dirty_flag_[r] = 0;
  src.dirty_rows_.clear();
  src.all_dirty_ = false;
  head_w_ = src.head_w_;
  head_b_ = src.head_b_;
  gains_ = src.gains_;
  ++version_;
}

double LifBackward(const double* h, const double* s, const double* c, const double* dl_ds, int n,
                   const SeanNetworkOptions& o) {
  const double inv_tau = 1.0 / o.tau, keep = 1.0 - 1.0 / o.tau;
  double dl_dv = 0.0;  // dL/dV_t from step t+1; V of the last step is not used
  double dg = 0.0;
  for (int t = n - 1; t >= 0; --t) {
    const double sg = SigmoidSurrogateGrad(h[t] - o.v_threshold, o.surrogate_alpha);
    const double dv_dh = (1.0 - s[t]) + (o.v_reset - h[t]) * sg;
    const double dl_dh = dl_ds[t] * sg + dl_dv * dv_dh;
    dg += dl_dh * inv_tau * c[t];
    dl_dv = dl_dh * keep;
  }
  return dg;
}

}  // namespace the_sean
