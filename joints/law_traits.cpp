#include "joints/law_traits.hpp"

#include <cstring>
#include <variant>

namespace talus::joints {

LawTraits traits(const JointLaw& law) {
  LawTraits t;
  t.uses_area = uses_area(law);
  if (const auto* c = std::get_if<LinearCoulomb>(&law)) {
    t.carries_tension = c->params().tensile_strength != 0.0 || c->params().residual_tensile_strength != 0.0;
    t.vector_kernel = true;
  } else {
    t.carries_tension = !std::holds_alternative<BartonBandis>(law) &&
        !std::holds_alternative<ContinuouslyYielding>(law) && !std::holds_alternative<BandisCoulomb>(law);
  }
  return t;
}

LinearCoulombTable::LinearCoulombTable(const std::vector<JointLaw>& laws) {
  const std::size_t n = laws.size();
  for (auto* v : {&kn_, &ks_, &tan_phi_, &tan_phi_residual_, &cohesion_, &cohesion_residual_, &tensile_,
                  &tensile_residual_, &dilates_})
    v->assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto* law = std::get_if<LinearCoulomb>(&laws[i]);
    if (!law) continue;
    const LinearCoulomb::Params& p = law->params();
    kn_[i] = p.normal_stiffness;
    ks_[i] = p.shear_stiffness;
    tan_phi_[i] = law->tan_friction();
    tan_phi_residual_[i] = law->tan_residual_friction();
    cohesion_[i] = p.cohesion;
    cohesion_residual_[i] = p.residual_cohesion;
    tensile_[i] = p.tensile_strength;
    tensile_residual_[i] = p.residual_tensile_strength;
    if (law->tan_dilation() > 0.0) {
      const std::uint64_t ones = ~std::uint64_t{0};
      std::memcpy(&dilates_[i], &ones, sizeof ones);
    }
  }
}

LinearCoulombLaws LinearCoulombTable::view() const {
  return {kn_.data(),       ks_.data(),
          tan_phi_.data(),  tan_phi_residual_.data(),
          cohesion_.data(), cohesion_residual_.data(),
          tensile_.data(),  tensile_residual_.data(),
          dilates_.data()};
}

}  // namespace talus::joints
