#pragma once
/// \file
/// std::allocator replacement for the simulator's large per-pixel and texture tables: blocks of
/// 1 MB or more are 2 MB aligned and advised for transparent huge pages (Linux madvise), which
/// removes most TLB misses of the renderer's scattered texel and pixel-state accesses. Values are
/// unaffected; where huge pages are unavailable the advice is ignored.

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace the_sean {

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  static constexpr std::size_t kHuge = std::size_t{2} << 20;

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    void* p = nullptr;
    if (bytes >= (std::size_t{1} << 20)) {
      const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
      p = std::aligned_alloc(kHuge, rounded);
      if (p != nullptr) ::madvise(p, rounded, MADV_HUGEPAGE);
    } else {
      p = std::aligned_alloc(64, bytes > 0 ? (bytes + 63) / 64 * 64 : 64);  // cache-line aligned
    }
    if (p == nullptr) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }
};

template <typename T, typename U>
bool operator==(const HugePageAllocator<T>&, const HugePageAllocator<U>&) {
  return true;
}
template <typename T, typename U>
bool operator!=(const HugePageAllocator<T>&, const HugePageAllocator<U>&) {
  return false;
}

}  // namespace the_sean
