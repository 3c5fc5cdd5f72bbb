#include "joints/joint_law.hpp"

#include <type_traits>

#include "core/error.hpp"
#include "core/types.hpp"
#include "joints/detail/check.hpp"

namespace talus::joints {

LinearCoulomb::Params coulomb_params(const JointSettings& s) {
  LinearCoulomb::Params p;
  p.normal_stiffness = s.normal_stiffness;
  p.shear_stiffness = s.shear_stiffness;
  p.friction_angle = deg2rad(s.friction_angle);
  p.cohesion = s.cohesion;
  p.tensile_strength = s.tensile_strength;
  p.residual_friction_angle = deg2rad(s.residual_friction_angle.value_or(s.friction_angle));
  p.residual_cohesion = s.residual_cohesion;
  p.residual_tensile_strength = s.residual_tensile_strength;
  p.dilation_angle = deg2rad(s.dilation_angle);
  p.dilation_limit = s.dilation_limit;
  return p;
}

BartonBandis::Params barton_bandis_params(const JointSettings& s) {
  BartonBandis::Params p;
  p.initial_normal_stiffness = s.bb_initial_normal_stiffness;
  p.max_closure = s.bb_max_closure;
  p.shear_stiffness = s.shear_stiffness;
  p.jrc = s.jrc;
  p.jcs = s.jcs;
  p.residual_friction_angle = deg2rad(s.friction_angle);
  p.max_friction_angle = deg2rad(s.max_friction_angle);
  p.residual_jrc = s.residual_jrc.value_or(s.jrc);
  return p;
}

ContinuouslyYielding::Params continuously_yielding_params(const JointSettings& s) {
  ContinuouslyYielding::Params p;
  p.normal_coefficient = s.cy_normal_coefficient;
  p.normal_exponent = s.cy_normal_exponent;
  p.shear_coefficient = s.cy_shear_coefficient;
  p.shear_exponent = s.cy_shear_exponent;
  p.min_normal_stiffness = s.normal_stiffness;
  p.min_shear_stiffness = s.shear_stiffness;
  p.friction_angle = deg2rad(s.friction_angle);
  p.initial_friction_angle = deg2rad(s.initial_friction_angle);
  p.roughness = s.roughness;
  return p;
}

BandisCoulomb::Params bandis_coulomb_params(const JointSettings& s) {
  BandisCoulomb::Params p;
  p.initial_normal_stiffness = s.bb_initial_normal_stiffness;
  p.max_closure = s.bb_max_closure;
  p.shear_stiffness = s.shear_stiffness;
  p.friction_angle = deg2rad(s.friction_angle);
  p.dilation_angle = deg2rad(s.dilation_angle);
  p.dilation_limit = s.dilation_limit;
  return p;
}

BondedBridge::Params bridge_params(const JointSettings& s) {
  BondedBridge::Params p;
  p.normal_stiffness = s.bridge_normal_stiffness.value_or(s.normal_stiffness);
  p.shear_stiffness = s.bridge_shear_stiffness.value_or(s.shear_stiffness);
  p.tensile_strength = s.bridge_tensile_strength;
  p.cohesion = s.bridge_cohesion;
  p.friction_angle = deg2rad(s.bridge_friction_angle);
  return p;
}

RockJointLaw make_rock_joint_law(const JointSettings& s) {
  try {
    if (s.model == "coulomb") return LinearCoulomb(coulomb_params(s));
    if (s.model == "barton_bandis") return BartonBandis(barton_bandis_params(s));
    if (s.model == "continuously_yielding") return ContinuouslyYielding(continuously_yielding_params(s));
    if (s.model == "bandis_coulomb") return BandisCoulomb(bandis_coulomb_params(s));
    detail::fail("model",
                 "unknown joint model '" + s.model +
                     "' (expected \"coulomb\", \"barton_bandis\", \"continuously_yielding\" or "
                     "\"bandis_coulomb\")");
  } catch (const InputError&) {
    detail::rethrow_in_table("joint");
  }
}

JointLaw make_bridge_law(const JointSettings& s) {
  RockJointLaw joint = make_rock_joint_law(s);
  try {
    return BondedBridge(bridge_params(s), std::move(joint));
  } catch (const InputError&) {
    detail::rethrow_in_table("joint");
  }
}

JointLaw make_sphere_law(const JointSettings& s) {
  try {
    if (s.sphere_model == "linear") {
      LinearSpringDashpot::Params p;
      p.young_modulus = s.young_modulus;
      p.shear_stiffness_ratio = s.shear_stiffness_ratio;
      p.friction_angle = deg2rad(s.friction_angle);
      p.restitution = s.restitution;
      return LinearSpringDashpot(p);
    }
    if (s.sphere_model == "hertz_mindlin")
      return HertzMindlin(
          HertzMindlin::same_material(s.young_modulus, s.poisson_ratio, deg2rad(s.friction_angle), s.restitution));
    detail::fail("sphere_model",
                 "unknown sphere model '" + s.sphere_model + "' (expected \"linear\" or \"hertz_mindlin\")");
  } catch (const InputError&) {
    detail::rethrow_in_table("joint");
  }
}

bool set_initial_stress(const JointLaw& law, const ContactKinematics& k, double sigma_n, const Vec3& tau,
                        ContactHistory& h) {
  return std::visit(
      [&](const auto& l) {
        using L = std::decay_t<decltype(l)>;
        if constexpr (std::is_same_v<L, LinearSpringDashpot> || std::is_same_v<L, HertzMindlin>) {
          return false;
        } else {
          l.set_initial_stress(k, sigma_n, tau, h);
          return true;
        }
      },
      law);
}

JointOpening opening(const JointLaw& law, double overlap, const ContactHistory& h) {
  return std::visit(
      [&](const auto& l) {
        if constexpr (requires { l.opening(overlap, h); }) return l.opening(overlap, h);
        else return JointOpening{overlap + h.normal_shift, h.dilation};
      },
      law);
}

bool uses_area(const JointLaw& law) {
  return !std::holds_alternative<LinearSpringDashpot>(law) && !std::holds_alternative<HertzMindlin>(law);
}

}  // namespace talus::joints
