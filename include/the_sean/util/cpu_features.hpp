#pragma once
/// \file
/// Run-time CPU checks that select the wider kernels of mapping (AVX: depth refinement,
/// regularisation) and SEAN (AVX-512: sparse row sums). Each wide kernel computes the same
/// operations in the same order as its x86-64 baseline (SSE2) twin, so results do not depend on
/// the CPU. Evaluated once per process.

namespace the_sean {

inline bool CpuHasAvx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}

inline bool CpuHasAvx512f() {
  static const bool has = __builtin_cpu_supports("avx512f");
  return has;
}

}  // namespace the_sean
