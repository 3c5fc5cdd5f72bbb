#include "joints/bandis_coulomb.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

BandisCoulomb::BandisCoulomb(const Params& p) : p_(p), closure_(p.initial_normal_stiffness, p.max_closure) {
  check(p.initial_normal_stiffness > 0.0 && std::isfinite(p.initial_normal_stiffness), "bb_initial_normal_stiffness",
        "initial normal stiffness K_ni must be a finite number > 0 [Pa/m]");
  check(p.max_closure > 0.0 && std::isfinite(p.max_closure), "bb_max_closure",
        "maximum closure V_m must be a finite number > 0 [m]");
  check(p.shear_stiffness > 0.0 && std::isfinite(p.shear_stiffness), "shear_stiffness",
        "shear stiffness must be a finite number > 0 [Pa/m]");
  check(p.friction_angle >= 0.0 && p.friction_angle < 0.5 * kPi, "friction_angle",
        "friction angle must be in [0, 90) deg");
  // A dilation angle above the friction angle would make the slip dissipation negative at constant normal stress.
  check(p.dilation_angle >= 0.0 && p.dilation_angle <= p.friction_angle, "dilation_angle",
        "dilation angle must be in [0, friction_angle]");
  check(p.dilation_limit >= 0.0 && std::isfinite(p.dilation_limit), "dilation_limit",
        "dilation limit must be finite and >= 0 [m] (0 = no limit)");
  tan_phi_ = std::tan(p.friction_angle);
  tan_psi_ = std::tan(p.dilation_angle);
}

ContactResult BandisCoulomb::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  ContactResult out;
  rotate_history(h, k);
  const Vec3 du = tangential_increment(k);
  h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
  const double A = k.area, ks = p_.shear_stiffness;
  const Vec3 tau_old = to_vec(h.shear);
  double dv = k.overlap + h.normal_shift;
  if (dv <= 0.0) {  // open: no tensile strength; the stored shear is released
    out.slip_dissipation = 0.5 * A * tau_old.squaredNorm() / ks;
    h.shear = {0.0, 0.0, 0.0};
    out.events = kSeparated;
    return out;
  }
  double sigma = closure_.stress(dv);
  const Vec3 trial = tau_old - ks * du;
  const double a = trial.norm(), cap = sigma * tan_phi_;
  Vec3 tau = trial;
  if (a > cap) {
    out.events |= kSlipping;
    out.slip_dissipation = A * return_dissipation(a, cap, cap, du.norm(), ks);
    tau = a > 0.0 ? Vec3(trial * (cap / a)) : Vec3::Zero();
    const double plastic = (a - cap) / ks;
    if (tan_psi_ > 0.0) {
      const double lim = p_.dilation_limit > 0.0 ? p_.dilation_limit : std::numeric_limits<double>::infinity();
      const double d = tan_psi_ * (std::min(h.plastic_shear + plastic, lim) - std::min(h.plastic_shear, lim));
      // The normal spring gains E(dv + d) - E(dv) per area: work of the shear force, not dissipated.
      out.slip_dissipation -= A * (closure_.energy(dv + d) - closure_.energy(dv));
      h.normal_shift += d;
      h.dilation += d;
      dv += d;
      sigma = closure_.stress(dv);
    }
    h.plastic_shear += plastic;
  }
  h.shear = to_array(tau);
  out.normal_force = sigma * A;
  out.shear_force = tau * A;
  out.elastic_energy = A * (closure_.energy(dv) + 0.5 * tau.squaredNorm() / ks);
  return out;
}

ContactStiffness BandisCoulomb::stiffness(const ContactKinematics& k, const ContactHistory& h) const {
  return {closure_.tangent(k.overlap + h.normal_shift) * k.area, p_.shear_stiffness * k.area};
}

void BandisCoulomb::set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau,
                                       ContactHistory& h) const {
  h.normal_shift = closure_.closure(sigma_n) - k.overlap;
  h.shear = to_array(tau - k.normal * k.normal.dot(tau));
}

}  // namespace talus::joints
