#pragma once
/// \file
/// Lane vocabulary of the simulator's vector kernels (render, texture lookups, flow bounds, tile
/// culling): GCC/Clang vector types, lane masks and element-wise helpers. Every helper performs the
/// same IEEE operation per lane as the scalar code, so results do not depend on the lane count.

#include <cstdint>
#include <cstring>

namespace the_sean {

/// Four-lane vectors (GCC/Clang vector extensions; SSE2 on x86-64, element-wise IEEE operations, so
/// a lane computes exactly what the scalar code computes).
using v4f = float __attribute__((vector_size(16)));
using v4i = int32_t __attribute__((vector_size(16)));
/// Eight-lane vectors, used only inside functions compiled with target("avx2") (no FMA: the same
/// element-wise IEEE operations as the four-lane code).
using v8f = float __attribute__((vector_size(32)));
using v8i = int32_t __attribute__((vector_size(32)));
/// Lane types of the render kernel by lane count.
template <int N>
struct Lanes;
template <>
struct Lanes<4> {
  using F = v4f;
  using I = v4i;
};
template <>
struct Lanes<8> {
  using F = v8f;
  using I = v8i;
};

/// Sign bits of the lanes of a comparison mask (lane j true = bit j): movmskps (vmovmskps for eight lanes).
template <class I>
__attribute__((always_inline)) inline int LaneBits(I m) {
  if constexpr (sizeof(I) == 16) {
    return __builtin_ia32_movmskps(reinterpret_cast<v4f>(m));
  } else {
    // One vmovmskps of the 256-bit register (eight-lane code runs inside target("avx2") functions
    // only; inline assembly because the builtin would need the avx target on this template too).
    int bits;
    __asm__("vmovmskps %1, %0" : "=r"(bits) : "x"(m));
    return bits;
  }
}
/// Some / every lane of a comparison mask (-1 or 0 per lane) true.
template <class I>
__attribute__((always_inline)) inline bool AnyLane(I m) {
  return LaneBits(m) != 0;
}
template <class I>
__attribute__((always_inline)) inline bool AllLanes(I m) {
  return LaneBits(m) == (1 << (sizeof(I) / 4)) - 1;
}

/// Lane indices {0, 1, ..., N-1}.
template <class I>
__attribute__((always_inline)) inline I Iota() {
  I v;
  for (int j = 0; j < static_cast<int>(sizeof(I) / 4); ++j) v[j] = j;
  return v;
}
/// N floats from p (unaligned).
template <class F>
__attribute__((always_inline)) inline F LoadN(const float* p) {
  F v;
  std::memcpy(&v, p, sizeof(F));
  return v;
}
/// IEEE sqrt per lane: sqrtps on each 128-bit half (VEX-encoded inside AVX2 code).
template <class F>
__attribute__((always_inline)) inline F SqrtN(F x) {
  if constexpr (sizeof(F) == 16) {
    return __builtin_ia32_sqrtps(x);
  } else {
    const v4f lo = __builtin_ia32_sqrtps(__builtin_shufflevector(x, x, 0, 1, 2, 3));
    const v4f hi = __builtin_ia32_sqrtps(__builtin_shufflevector(x, x, 4, 5, 6, 7));
    return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  }
}

}  // namespace the_sean
