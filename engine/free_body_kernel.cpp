#include "engine/free_body_kernel.hpp"

#include "core/simd/dispatch.hpp"

namespace talus::engine::detail {

FreeBodyKernel free_body_kernel(int lanes, int& lanes_out) {
  return simd::pick<FreeBodyKernel>(lanes, lanes_out, step_free_bodies_avx512, step_free_bodies_avx2);
}

}  // namespace talus::engine::detail
