#pragma once
/// A std::vector allocator for the large arrays that a step streams through (the per-sub-contact arrays of
/// engine/contacts.hpp): an allocation of kHugePageThreshold bytes or more is aligned to 2 MiB and advised
/// as transparent huge pages before its first touch (Linux madvise(MADV_HUGEPAGE)), so that the law pass
/// walks a few hundred pages instead of tens of thousands of 4 KiB pages and their TLB misses
/// (docs/engine.md, "Sub-contact storage"). Where the kernel's THP setting is "never", or elsewhere than
/// Linux, it is a plain aligned allocation. Smaller allocations go to std::allocator.
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace talus {

inline constexpr std::size_t kHugePageSize = std::size_t{2} << 20;       ///< [bytes]
inline constexpr std::size_t kHugePageThreshold = std::size_t{1} << 20;  ///< [bytes]

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static_assert(alignof(T) <= kHugePageSize);

  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > std::size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageThreshold) return std::allocator<T>{}.allocate(n);
    const std::size_t rounded = (bytes + kHugePageSize - 1) / kHugePageSize * kHugePageSize;
    void* p = std::aligned_alloc(kHugePageSize, rounded);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the pages stay 4 KiB
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageThreshold) std::allocator<T>{}.deallocate(p, n);
    else std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

/// The array type of the per-sub-contact state.
template <class T>
using HugePageVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace talus
