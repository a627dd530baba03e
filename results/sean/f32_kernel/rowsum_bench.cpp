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

// Columns [j0, j0 + lanes NB) over all rows, four rows grouped: the code's double kernel.
template <int NB>
__attribute__((target("avx512f"))) void BlockD(double* y, const int32_t* idx, const double* kappa, std::size_t n,
                                               const double* x, int j0) {
  __m512d acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = _mm512_loadu_pd(y + j0 + 8 * b);
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    const double* r0 = x + static_cast<std::size_t>(idx[k]) * kLd + j0;
    const double* r1 = x + static_cast<std::size_t>(idx[k + 1]) * kLd + j0;
    const double* r2 = x + static_cast<std::size_t>(idx[k + 2]) * kLd + j0;
    const double* r3 = x + static_cast<std::size_t>(idx[k + 3]) * kLd + j0;
    const __m512d k0 = _mm512_set1_pd(kappa[k]), k1 = _mm512_set1_pd(kappa[k + 1]);
    const __m512d k2 = _mm512_set1_pd(kappa[k + 2]), k3 = _mm512_set1_pd(kappa[k + 3]);
    for (int b = 0; b < NB; ++b) {
      const __m512d t01 = _mm512_add_pd(_mm512_mul_pd(k0, _mm512_loadu_pd(r0 + 8 * b)), _mm512_mul_pd(k1, _mm512_loadu_pd(r1 + 8 * b)));
      const __m512d t23 = _mm512_add_pd(_mm512_mul_pd(k2, _mm512_loadu_pd(r2 + 8 * b)), _mm512_mul_pd(k3, _mm512_loadu_pd(r3 + 8 * b)));
      acc[b] = _mm512_add_pd(acc[b], _mm512_add_pd(t01, t23));
    }
  }
  for (int b = 0; b < NB; ++b) _mm512_storeu_pd(y + j0 + 8 * b, acc[b]);
}

template <int NB, bool kFma>
__attribute__((target("avx512f,fma"))) void BlockF(float* y, const int32_t* idx, const float* kappa, std::size_t n,
                                                   const float* x, int j0) {
  __m512 acc[NB];
  for (int b = 0; b < NB; ++b) acc[b] = _mm512_loadu_ps(y + j0 + 16 * b);
  std::size_t k = 0;
  for (; k + 4 <= n; k += 4) {
    const float* r0 = x + static_cast<std::size_t>(idx[k]) * kLd + j0;
    const float* r1 = x + static_cast<std::size_t>(idx[k + 1]) * kLd + j0;
    const float* r2 = x + static_cast<std::size_t>(idx[k + 2]) * kLd + j0;
    const float* r3 = x + static_cast<std::size_t>(idx[k + 3]) * kLd + j0;
    const __m512 k0 = _mm512_set1_ps(kappa[k]), k1 = _mm512_set1_ps(kappa[k + 1]);
    const __m512 k2 = _mm512_set1_ps(kappa[k + 2]), k3 = _mm512_set1_ps(kappa[k + 3]);
    for (int b = 0; b < NB; ++b) {
      if constexpr (kFma) {
        const __m512 t01 = _mm512_fmadd_ps(k1, _mm512_loadu_ps(r1 + 16 * b), _mm512_mul_ps(k0, _mm512_loadu_ps(r0 + 16 * b)));
        const __m512 t23 = _mm512_fmadd_ps(k3, _mm512_loadu_ps(r3 + 16 * b), _mm512_mul_ps(k2, _mm512_loadu_ps(r2 + 16 * b)));
        acc[b] = _mm512_add_ps(acc[b], _mm512_add_ps(t01, t23));
      } else {
        const __m512 t01 = _mm512_add_ps(_mm512_mul_ps(k0, _mm512_loadu_ps(r0 + 16 * b)), _mm512_mul_ps(k1, _mm512_loadu_ps(r1 + 16 * b)));
        const __m512 t23 = _mm512_add_ps(_mm512_mul_ps(k2, _mm512_loadu_ps(r2 + 16 * b)), _mm512_mul_ps(k3, _mm512_loadu_ps(r3 + 16 * b)));
        acc[b] = _mm512_add_ps(acc[b], _mm512_add_ps(t01, t23));
      }
    }
  }
  for (int b = 0; b < NB; ++b) _mm512_storeu_ps(y + j0 + 16 * b, acc[b]);
}

// One decision: all M columns of one output (double: 2 x 64 columns; float: one block of 128).
void BM_DecisionDouble(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  Data<double> d(rows, 1);
  for (auto _ : st) {
    for (int j = 0; j < kM; j += 64) BlockD<8>(d.y.data(), d.idx.data(), d.kappa.data(), rows, d.w.data(), j);
    benchmark::DoNotOptimize(d.y.data());
  }
}
template <bool kFma>
void BM_DecisionFloat(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  Data<float> d(rows, 1);
  for (auto _ : st) {
    BlockF<8, kFma>(d.y.data(), d.idx.data(), d.kappa.data(), rows, d.w.data(), 0);
    benchmark::DoNotOptimize(d.y.data());
  }
}
// A training batch: 32 samples, one 8 (double) / 16 (float) column slice of W for all samples at a time.
void BM_BatchDouble(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  constexpr int kB = 32;
  Data<double> d(rows, kB);
  for (auto _ : st) {
    for (int j = 0; j < kM; j += 8) {
      for (int s = 0; s < kB; ++s) {
        BlockD<1>(d.y.data() + s * kM, d.idx.data() + static_cast<std::size_t>(s) * rows,
                  d.kappa.data() + static_cast<std::size_t>(s) * rows, rows, d.w.data(), j);
      }
    }
    benchmark::DoNotOptimize(d.y.data());
  }
}
template <bool kFma>
void BM_BatchFloat(benchmark::State& st) {
  const int rows = static_cast<int>(st.range(0));
  constexpr int kB = 32;
  Data<float> d(rows, kB);
  for (auto _ : st) {
    for (int j = 0; j < kM; j += 16) {
      for (int s = 0; s < kB; ++s) {
        BlockF<1, kFma>(d.y.data() + s * kM, d.idx.data() + static_cast<std::size_t>(s) * rows,
                        d.kappa.data() + static_cast<std::size_t>(s) * rows, rows, d.w.data(), j);
      }
    }
    benchmark::DoNotOptimize(d.y.data());
  }
}

// Rows: 374 = MVSEC 346x260 in 16 px cells, 1200 = DSEC 640x480 in 16 px cells.
BENCHMARK(BM_DecisionDouble)->Arg(374)->Arg(1200);
BENCHMARK_TEMPLATE(BM_DecisionFloat, false)->Arg(374)->Arg(1200);
BENCHMARK_TEMPLATE(BM_DecisionFloat, true)->Arg(374)->Arg(1200);
BENCHMARK(BM_BatchDouble)->Arg(374);
BENCHMARK_TEMPLATE(BM_BatchFloat, false)->Arg(374);
BENCHMARK_TEMPLATE(BM_BatchFloat, true)->Arg(374);

}  // namespace

BENCHMARK_MAIN();
