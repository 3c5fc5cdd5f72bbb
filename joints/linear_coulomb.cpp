#include "joints/linear_coulomb.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

LinearCoulomb::LinearCoulomb(const Params& p) : p_(p) {
  const double half_pi = 0.5 * kPi;
  check(p.normal_stiffness > 0.0 && std::isfinite(p.normal_stiffness), "normal_stiffness",
        "normal stiffness must be a finite number > 0 [Pa/m]");
  check(p.shear_stiffness > 0.0 && std::isfinite(p.shear_stiffness), "shear_stiffness",
        "shear stiffness must be a finite number > 0 [Pa/m]");
  check(p.friction_angle >= 0.0 && p.friction_angle < half_pi, "friction_angle",
        "friction angle must be in [0, 90) deg");
  check(p.cohesion >= 0.0 && std::isfinite(p.cohesion), "cohesion", "cohesion must be finite and >= 0 [Pa]");
  check(p.tensile_strength >= 0.0 && std::isfinite(p.tensile_strength), "tensile_strength",
        "tensile strength must be finite and >= 0 [Pa]");
  check(p.residual_friction_angle >= 0.0 && p.residual_friction_angle <= p.friction_angle, "residual_friction_angle",
        "residual friction angle must be in [0, friction_angle]");
  check(p.residual_cohesion >= 0.0 && p.residual_cohesion <= p.cohesion, "residual_cohesion",
        "residual cohesion must be in [0, cohesion]");
  check(p.residual_tensile_strength >= 0.0 && p.residual_tensile_strength <= p.tensile_strength,
        "residual_tensile_strength", "residual tensile strength must be in [0, tensile_strength]");
  check(p.dilation_angle >= 0.0 && p.dilation_angle < half_pi, "dilation_angle",
        "dilation angle must be in [0, 90) deg");
  check(p.dilation_limit >= 0.0 && std::isfinite(p.dilation_limit), "dilation_limit",
        "dilation limit must be finite and >= 0 [m] (0 = no limit)");
  tan_phi_ = std::tan(p.friction_angle);
  tan_phi_r_ = std::tan(p.residual_friction_angle);
  tan_psi_ = std::tan(p.dilation_angle);
  has_peak_ = p.cohesion != p.residual_cohesion || p.tensile_strength != p.residual_tensile_strength ||
      p.friction_angle != p.residual_friction_angle;
}

ContactStiffness LinearCoulomb::stiffness(const ContactKinematics& k, const ContactHistory&) const {
  return {p_.normal_stiffness * k.area, p_.shear_stiffness * k.area};
}

void LinearCoulomb::set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau,
                                       ContactHistory& h) const {
  h.normal_shift = sigma_n / p_.normal_stiffness - k.overlap;
  h.shear = to_array(tau - k.normal * k.normal.dot(tau));
}

}  // namespace talus::joints
