#include "engine/coulomb_kernel.hpp"

#include <cstddef>
#include <cstring>
#include <variant>

#include "core/simd/dispatch.hpp"
#include "joints/contact_state.hpp"

namespace talus::engine::detail {

// The kernels read a history record as doubles (engine/coulomb_kernel_args.hpp).
using joints::ContactHistory;
static_assert(sizeof(ContactHistory) == kHistoryDoubles * sizeof(double));
static_assert(offsetof(ContactHistory, shear) == kHistoryShear * sizeof(double));
static_assert(offsetof(ContactHistory, shear_displacement) == kHistoryShearDisplacement * sizeof(double));
static_assert(offsetof(ContactHistory, normal_shift) == kHistoryNormalShift * sizeof(double));
static_assert(offsetof(ContactHistory, state) == kHistoryState * sizeof(double) && sizeof(ContactHistory::state) == 4);
static_assert(offsetof(ContactHistory, padding) == kHistoryState * sizeof(double) + 4);  // zero: the 64-bit compare
static_assert(offsetof(ContactHistory, plastic_shear) == kHistoryPlasticShear * sizeof(double));
static_assert(joints::kResidual == kStateResidual && joints::kSlipping == kEventSlipping &&
              joints::kSeparated == kEventSeparated);

CoulombTable::CoulombTable(const std::vector<joints::JointLaw>& laws) {
  const std::size_t n = laws.size();
  for (auto* v : {&kn, &ks, &tan_phi, &tan_phi_residual, &cohesion, &cohesion_residual, &tensile, &tensile_residual})
    v->assign(n, 0.0);
  dilates.assign(n, 0.0);
  is_coulomb.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto* law = std::get_if<joints::LinearCoulomb>(&laws[i]);
    if (!law) continue;
    const joints::LinearCoulomb::Params& p = law->params();
    is_coulomb[i] = 1;
    kn[i] = p.normal_stiffness;
    ks[i] = p.shear_stiffness;
    tan_phi[i] = law->tan_friction();
    tan_phi_residual[i] = law->tan_residual_friction();
    cohesion[i] = p.cohesion;
    cohesion_residual[i] = p.residual_cohesion;
    tensile[i] = p.tensile_strength;
    tensile_residual[i] = p.residual_tensile_strength;
    if (law->tan_dilation() > 0.0) {
      const std::uint64_t ones = ~std::uint64_t{0};
      std::memcpy(&dilates[i], &ones, sizeof ones);
    }
  }
}

CoulombLaws view(const CoulombTable& t) {
  return {t.kn.data(),       t.ks.data(),
          t.tan_phi.data(),  t.tan_phi_residual.data(),
          t.cohesion.data(), t.cohesion_residual.data(),
          t.tensile.data(),  t.tensile_residual.data(),
          t.dilates.data()};
}

KeptCoulombKernel kept_coulomb_kernel(int lanes, int& lanes_out) {
  return simd::pick<KeptCoulombKernel>(lanes, lanes_out, kept_coulomb_avx512, kept_coulomb_avx2);
}

}  // namespace talus::engine::detail
