#include "engine/contact_kernel.hpp"

#include "core/simd/dispatch.hpp"

namespace talus::engine::detail {

KeptCoulombKernel kept_coulomb_kernel(int lanes, int& width) {
  return simd::pick<KeptCoulombKernel>(lanes, width, kept_coulomb_avx512, kept_coulomb_avx2);
}

}  // namespace talus::engine::detail
