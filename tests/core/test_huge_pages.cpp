#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>

#include "core/huge_pages.hpp"

namespace talus {
namespace {

// A large array starts on a 2 MiB boundary (so that madvise can back it by whole huge pages), keeps its
// values through the reallocations of growth, and a small one is an ordinary allocation.
TEST(HugePageVector, LargeArraysStartOnAHugePageAndKeepTheirValuesThroughGrowth) {
  HugePageVector<double> v(kHugePageThreshold / sizeof(double) + 1);
  std::iota(v.begin(), v.end(), 0.0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageSize, 0u);
  const std::size_t n = v.size();
  for (std::size_t k = 0; k < n; ++k) v.push_back(static_cast<double>(n + k));  // at least one reallocation
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageSize, 0u);
  ASSERT_EQ(v.size(), 2 * n);
  for (std::size_t k = 0; k < v.size(); ++k) ASSERT_EQ(v[k], static_cast<double>(k)) << k;

  HugePageVector<int> small(100, 7);
  small.resize(200, 8);
  EXPECT_EQ(small[99], 7);
  EXPECT_EQ(small[199], 8);
  HugePageVector<int> copy = small;
  EXPECT_EQ(copy, small);
}

// Over-aligned elements (joints::ContactHistory is aligned to a cache line) keep their alignment below and
// above the threshold.
TEST(HugePageVector, OverAlignedElementsKeepTheirAlignment) {
  struct alignas(64) Line {
    double x[8];
  };
  HugePageVector<Line> small(3), large(kHugePageThreshold / sizeof(Line) + 5);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.data()) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(large.data()) % kHugePageSize, 0u);
}

}  // namespace
}  // namespace talus
