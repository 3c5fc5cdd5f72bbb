// The law kernel with 8 lanes (AVX-512 F and DQ); compiled with -mavx512f -mavx512dq -ffp-contract=off
// (engine/CMakeLists.txt), and called only where the CPU has both (engine/coulomb_kernel.cpp).
#include "engine/coulomb_kernel_lanes.hpp"
#include "core/simd/avx512.hpp"

namespace talus::engine::detail {

unsigned kept_coulomb_avx512(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip) {
  return lanes::kept_coulomb<simd::Avx512>(g, slots, count, slip);
}

}  // namespace talus::engine::detail
