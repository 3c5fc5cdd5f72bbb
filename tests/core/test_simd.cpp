// The one SIMD setting (core/simd/dispatch.hpp): which kernel width each setting runs on CPUs with and without
// each instruction set, and the values it accepts. The CPUs are described, not detected, so every row runs here.
#include <gtest/gtest.h>

#include <string>

#include "core/simd/dispatch.hpp"

namespace talus::simd {
namespace {

constexpr Cpu kNone{false, false}, kAvx2{true, false}, kAvx512{true, true};

TEST(SimdSetting, WidestRunsTheWidestWidthTheCpuHas) {
  EXPECT_EQ(widest(kWidest, kAvx512), 8);
  EXPECT_EQ(widest(kWidest, kAvx2), 4);
  EXPECT_EQ(widest(kWidest, kNone), 0);
  // The 4-lane forms (the narrow phase's test, the law kernel's run form) run beside the 8-lane ones.
  EXPECT_TRUE(runs(kWidest, 4, kAvx512));
  EXPECT_TRUE(runs(kWidest, 8, kAvx512));
  EXPECT_FALSE(runs(kWidest, 8, kAvx2));
}

TEST(SimdSetting, ScalarRunsNoKernel) {
  for (const Cpu& cpu : {kNone, kAvx2, kAvx512}) {
    EXPECT_EQ(widest(kScalar, cpu), 0);
    EXPECT_FALSE(runs(kScalar, 4, cpu));
    EXPECT_FALSE(runs(kScalar, 8, cpu));
  }
}

TEST(SimdSetting, AWidthRunsOnlyItsOwnKernelsAndOnlyWhereTheCpuHasThem) {
  EXPECT_EQ(widest(8, kAvx512), 8);
  EXPECT_FALSE(runs(8, 4, kAvx512));  // 8 lanes only: no 4-lane form beside it
  EXPECT_EQ(widest(8, kAvx2), 0);     // a CPU without AVX-512: the scalar path, not the 4-lane kernel
  EXPECT_EQ(widest(4, kAvx512), 4);
  EXPECT_EQ(widest(4, kAvx2), 4);
  EXPECT_EQ(widest(4, kNone), 0);
}

TEST(SimdSetting, PickReturnsTheKernelOfThatWidth) {
  int eight = 8, four = 4;
  int width = -1;
  const int* k = pick<const int*>(kWidest, width, &eight, &four);
  const int expected = host_cpu().widest();
  EXPECT_EQ(width, expected);
  EXPECT_EQ(k, expected == 8 ? &eight : expected == 4 ? &four : nullptr);
  EXPECT_EQ(pick<const int*>(kScalar, width, &eight, &four), nullptr);
  EXPECT_EQ(width, 0);
}

TEST(SimdSetting, OnlyZeroOneFourAndEightAreValid) {
  for (int lanes : {0, 1, 4, 8}) {
    EXPECT_TRUE(valid_lanes(lanes));
    EXPECT_NO_THROW(check_lanes(lanes));
  }
  for (int lanes : {-1, 2, 3, 5, 16}) {
    EXPECT_FALSE(valid_lanes(lanes));
    try {
      check_lanes(lanes, "simd_lanes");
      FAIL() << lanes << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(
          std::string(e.what()),
          "simd_lanes must be 0 (the widest the CPU runs), 1 (the scalar path), 4 or 8, got " + std::to_string(lanes));
    }
  }
}

}  // namespace
}  // namespace talus::simd
