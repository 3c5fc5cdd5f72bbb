// The law kernel with 4 lanes (AVX2); compiled with -mavx2 -ffp-contract=off (engine/CMakeLists.txt), and
// called only where the CPU has AVX2 (engine/contact_kernel.cpp).
#include "core/simd/avx2.hpp"
#include "engine/contact_kernel_lanes.hpp"
#include "joints/linear_coulomb_lanes.hpp"

namespace talus::engine::detail {

using Coulomb = joints::LinearCoulombLanes<simd::Avx2>;

unsigned kept_coulomb_avx2(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, const std::size_t* slots,
                           int count, double* slip) {
  return kept_contact<simd::Avx2, Coulomb>(g, laws, slots, count, slip);
}

unsigned kept_coulomb_run_avx2(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, std::size_t first,
                               double* slip, double* resultant, double stamp) {
  return kept_contact_run<simd::Avx2, Coulomb>(g, laws, first, slip, resultant, stamp);
}

}  // namespace talus::engine::detail
