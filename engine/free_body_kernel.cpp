#include "engine/free_body_kernel.hpp"

namespace talus::engine::detail {

FreeBodyKernel free_body_kernel(int lanes, int& lanes_out) {
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  static const bool has_avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  lanes_out = 0;
  if (has_avx512 && (lanes == 0 || lanes == 8)) return lanes_out = 8, step_free_bodies_avx512;
  if (has_avx2 && (lanes == 0 || lanes == 4)) return lanes_out = 4, step_free_bodies_avx2;
  return nullptr;
}

}  // namespace talus::engine::detail
