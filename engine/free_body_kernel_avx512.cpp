// The free-body kernel with 8 lanes (AVX-512 F and DQ); compiled with -mavx512f -mavx512dq -ffp-contract=off
// (engine/CMakeLists.txt), and called only where the CPU has both (engine/free_body_kernel.cpp).
#include "engine/free_body_kernel_lanes.hpp"
#include "core/simd/avx512.hpp"

namespace talus::engine::detail {

unsigned step_free_bodies_avx512(const FreeBodyArgs& g, int first, double* energy) {
  return lanes::step_free_bodies<simd::Avx512>(g, first, energy);
}

}  // namespace talus::engine::detail
