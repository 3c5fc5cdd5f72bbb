// The law kernel with 4 lanes (AVX2); compiled with -mavx2 -ffp-contract=off (engine/CMakeLists.txt), and
// called only where the CPU has AVX2 (engine/coulomb_kernel.cpp).
#include "engine/coulomb_kernel_lanes.hpp"
#include "core/simd/avx2.hpp"

namespace talus::engine::detail {

unsigned kept_coulomb_avx2(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip) {
  return lanes::kept_coulomb<simd::Avx2>(g, slots, count, slip);
}

unsigned kept_coulomb_run_avx2(const KeptCoulombArgs& g, std::size_t first, double* slip, double* resultant,
                               double stamp) {
  return lanes::kept_coulomb_run<simd::Avx2>(g, first, slip, resultant, stamp);
}

}  // namespace talus::engine::detail
