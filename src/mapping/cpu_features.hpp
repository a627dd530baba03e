#pragma once
/// \file
/// Private helper of the mapping layer: the run-time CPU check that selects the AVX kernels of
/// depth refinement and regularisation (the SSE2 kernels are the x86-64 baseline; both give
/// bit-identical results).

namespace the_sean {
namespace mapping_detail {

/// True when the CPU executes AVX instructions (evaluated once per process).
inline bool CpuHasAvx() {
  static const bool has = __builtin_cpu_supports("avx");
  return has;
}

}  // namespace mapping_detail
}  // namespace the_sean
