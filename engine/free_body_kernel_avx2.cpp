// The free-body kernel with 4 lanes (AVX2); compiled with -mavx2 -ffp-contract=off (engine/CMakeLists.txt), and
// called only where the CPU has AVX2 (engine/free_body_kernel.cpp).
#include "engine/free_body_kernel_lanes.hpp"
#include "core/simd/avx2.hpp"

namespace talus::engine::detail {

unsigned step_free_bodies_avx2(const FreeBodyArgs& g, int first, double* energy) {
  return lanes::step_free_bodies<simd::Avx2>(g, first, energy);
}

}  // namespace talus::engine::detail
