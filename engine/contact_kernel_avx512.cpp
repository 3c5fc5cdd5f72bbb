// The law kernel with 8 lanes (AVX-512 F and DQ); compiled with -mavx512f -mavx512dq -ffp-contract=off
// (engine/CMakeLists.txt), and called only where the CPU has both (engine/contact_kernel.cpp).
#include "core/simd/avx512.hpp"
#include "engine/contact_kernel_lanes.hpp"
#include "joints/linear_coulomb_lanes.hpp"

namespace talus::engine::detail {

unsigned kept_coulomb_avx512(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, const std::size_t* slots,
                             int count, double* slip) {
  return kept_contact<simd::Avx512, joints::LinearCoulombLanes<simd::Avx512>>(g, laws, slots, count, slip);
}

}  // namespace talus::engine::detail
