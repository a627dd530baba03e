// Measurement for results/sean/README.md section 12 (not part of the build): the LI forward's
// sparse row sum y += sum_k kappa_k W[idx_k] (one decision, all rows active) and its batched form
// (32 samples, 8-column slices reused from L1, as SeanNetwork::EvaluateBatch), with W and kappa in
// double (the code's kernel: 8 lanes, mul + add, four rows grouped) against float (16 lanes, same
// grouping) and float with FMA. Build and run:
//   g++ -O2 -ffp-contract=off -std=c++17 rowsum_bench.cpp -o /tmp/rowsum_bench -lbenchmark -lpthread
//   /tmp/rowsum_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <immintrin.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

namespace {

constexpr int kM = 128;       // LI neurons
constexpr int kLd = kM + 16;  // padded row stride (the code pads double rows to M + 8)

template <typename T>
struct Data {
  std::vector<T> w, kappa;
  std::vector<int32_t> idx;
  std::vector<T> y;
  Data(int rows, int samples) : w(static_cast<std::size_t>(rows) * kLd), kappa(static_cast<std::size_t>(rows) * samples),
                                idx(static_cast<std::size_t>(rows) * samples), y(static_cast<std::size_t>(kM) * samples) {
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (T& v : w) v = static_cast<T>(u(rng));
    for (T& v : kappa) v = static_cast<T>(u(rng) + 0.5);
    for (int s = 0; s < samples; ++s) {
      for (int r = 0; r < rows; ++r) idx[static_cast<std::size_t>(s) * rows + r] = r;
      std::shuffle(idx.begin() + static_cast<std::ptrdiff_t>(s) * rows, idx.begin() + static_cast<std::ptrdiff_t>(s + 1) * rows, rng);
    }
  }
};

// 512-bit registers of T: the few operations the kernel needs.
template <typename T>
struct Simd;
template <>
struct Simd<double> {
  using R = __m512d;
  static constexpr int kLanes = 8;
  __attribute__((target("avx512f"))) static R Load(const double* p) { return _mm512_loadu_pd(p); }
  __attribute__((target("avx512f"))) static R Set(double v) { return _mm512_set1_pd(v); }
  __attribute__((target("avx512f"))) static R Mul(R a, R b) { return _mm512_mul_pd(a, b); }
  __attribute__((target("avx512f"))) static R Add(R a, R b) { return _mm512_add_pd(a, b); }
  __attribute__((target("avx512f"))) static R Fma(R a, R b, R c) { return _mm512_fmadd_pd(a, b, c); }
  __attribute__((target("avx512f"))) static void Store(double* p, R v) { _mm512_storeu_pd(p, v); }
};
template <>
struct Simd<float> {
  using R = __m512;
  static constexpr int kLanes = 16;
  __attribute__((target("avx512f"))) static R Load(const float* p) { return _mm512_loadu_ps(p); }
  __attribute__((target("avx512f"))) static R Set(float v) { return _mm512_set1_ps(v); }
  __attribute__((target("avx512f"))) static R Mul(R a, R b) { return _mm512_mul_ps(a, b); }
  __attribute__((target("avx512f"))) static R Add(R a, R b) { return _mm512_add_ps(a, b); }
  __attribute__((target("avx512f"))) static R Fma(R a, R b, R c) { return _mm512_fmadd_ps(a, b, c); }
  __attribute__((target("avx512f"))) static void Store(float* p, R v) { _mm512_storeu_ps(p, v); }
};

// Columns [j0, j0 + lanes NB) of y over all rows, four rows grouped as in the product's kernel:
// acc += (k0 r0 + k1 r1) + (k2 r2 + k3 r3); with kFma the inner products are fused.
template <typename T, int NB, bool kFma>
__attribute__((target("avx512f"))) void Block(T* y, const int32_t* idx, const T* kappa, std::size_t n, const T* x,
                                              int j0) {
  using S = Simd<T>;
  constexpr int L = S::kLanes;
  typename S::R acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = S::Load(y + j0 + L * b);
  for (std::size_t k = 0; k + 4 <= n; k += 4) {
    const T* r[4];
    typename S::R kk[4];
#pragma GCC unroll 4
    for (int q = 0; q < 4; ++q) {
      r[q] = x + static_cast<std::size_t>(idx[k + q]) * kLd + j0;
      kk[q] = S::Set(kappa[k + q]);
    }
#pragma GCC unroll 8
    for (int b = 0; b < NB; ++b) {
      typename S::R t01, t23;
      if constexpr (kFma) {
        t01 = S::Fma(kk[1], S::Load(r[1] + L * b), S::Mul(kk[0], S::Load(r[0] + L * b)));
        t23 = S::Fma(kk[3], S::Load(r[3] + L * b), S::Mul(kk[2], S::Load(r[2] + L * b)));
      } else {
        t01 = S::Add(S::Mul(kk[0], S::Load(r[0] + L * b)), S::Mul(kk[1], S::Load(r[1] + L * b)));
        t23 = S::Add(S::Mul(kk[2], S::Load(r[2] + L * b)), S::Mul(kk[3], S::Load(r[3] + L * b)));
      }
      acc[b] = S::Add(acc[b], S::Add(t01, t23));
    }
  }
  for (int b = 0; b < NB; ++b) S::Store(y + j0 + L * b, acc[b]);
}

// One decision: all M columns of one output (double: 2 blocks of 64 columns, as the product; float: 1 of 128).
template <typename T, bool kFma>
void BM_Decision(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  Data<T> d(rows, 1);
  constexpr int kCols = 8 * Simd<T>::kLanes;
  for (auto _ : st) {
    for (int j = 0; j < kM; j += kCols) Block<T, 8, kFma>(d.y.data(), d.idx.data(), d.kappa.data(), rows, d.w.data(), j);
    benchmark::DoNotOptimize(d.y.data());
  }
}
// A training batch: 32 samples, one register-wide column slice of W for all samples at a time.
template <typename T, bool kFma>
void BM_Batch(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  constexpr int kB = 32;
  Data<T> d(rows, kB);
  for (auto _ : st) {
    for (int j = 0; j < kM; j += Simd<T>::kLanes) {
      for (int s = 0; s < kB; ++s) {
        Block<T, 1, kFma>(d.y.data() + s * kM, d.idx.data() + static_cast<std::size_t>(s) * rows,
                          d.kappa.data() + static_cast<std::size_t>(s) * rows, rows, d.w.data(), j);
      }
    }
    benchmark::DoNotOptimize(d.y.data());
  }
}

// Rows: 374 = MVSEC 346x260 in 16 px cells, 1200 = DSEC 640x480 in 16 px cells.
BENCHMARK_TEMPLATE(BM_Decision, double, false)->Arg(374)->Arg(1200);
BENCHMARK_TEMPLATE(BM_Decision, float, false)->Arg(374)->Arg(1200);
BENCHMARK_TEMPLATE(BM_Decision, float, true)->Arg(374)->Arg(1200);
BENCHMARK_TEMPLATE(BM_Batch, double, false)->Arg(374);
BENCHMARK_TEMPLATE(BM_Batch, float, false)->Arg(374);
BENCHMARK_TEMPLATE(BM_Batch, float, true)->Arg(374);

}  // namespace

BENCHMARK_MAIN();
