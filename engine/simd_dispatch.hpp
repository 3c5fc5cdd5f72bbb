#pragma once
/// The choice of a vector kernel's width, shared by the law kernel (engine/coulomb_kernel.hpp) and the
/// free-block kernel (engine/free_body_kernel.hpp). Included by units compiled without ISA flags only.

namespace talus::engine::detail {

/// For `lanes` 0 the widest of the two kernels this CPU runs (8 lanes with AVX-512 F and DQ, else 4 with AVX2),
/// for 4 or 8 that one if the CPU runs it; nullptr if none (and for any other `lanes`). `lanes_out` receives the
/// width chosen (0 for none).
template <class Kernel>
Kernel widest_kernel(int lanes, int& lanes_out, Kernel avx512, Kernel avx2) {
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  static const bool has_avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  lanes_out = 0;
  if (has_avx512 && (lanes == 0 || lanes == 8)) return lanes_out = 8, avx512;
  if (has_avx2 && (lanes == 0 || lanes == 4)) return lanes_out = 4, avx2;
  return nullptr;
}

}  // namespace talus::engine::detail
