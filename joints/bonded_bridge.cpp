#include "joints/bonded_bridge.hpp"

#include <algorithm>
#include <cmath>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

BondedBridge::BondedBridge(const Params& p, RockJointLaw joint) : p_(p), joint_(std::move(joint)) {
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  check(positive(p.normal_stiffness), "bridge_normal_stiffness",
        "bridge normal stiffness must be finite and > 0 [Pa/m]");
  check(positive(p.shear_stiffness), "bridge_shear_stiffness", "bridge shear stiffness must be finite and > 0 [Pa/m]");
  check(p.tensile_strength >= 0.0 && std::isfinite(p.tensile_strength), "bridge_tensile_strength",
        "bridge tensile strength must be finite and >= 0 [Pa]");
  check(p.cohesion >= 0.0 && std::isfinite(p.cohesion), "bridge_cohesion",
        "bridge cohesion must be finite and >= 0 [Pa]");
  check(p.friction_angle >= 0.0 && p.friction_angle < 0.5 * kPi, "bridge_friction_angle",
        "bridge friction angle must be in [0, 90) deg");
  tan_phi_ = std::tan(p.friction_angle);
}

ContactResult BondedBridge::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  if (h.state & kBrokenBridge) return joints::evaluate(joint_, k, h);
  rotate_history(h, k);
  const Vec3 du = tangential_increment(k);
  const double A = k.area, kn = p_.normal_stiffness, ks = p_.shear_stiffness;
  const Vec3 tau_old = to_vec(h.shear);
  const double sigma = kn * (k.overlap + h.normal_shift);
  const Vec3 trial = tau_old - ks * du;
  const double strength = std::max(0.0, p_.cohesion + sigma * tan_phi_);
  const bool tension = sigma < -p_.tensile_strength;
  const bool shear = !tension && trial.norm() > strength;
  if (!tension && !shear) {  // intact, elastic
    ContactResult out;
    h.shear = to_array(trial);
    h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
    out.normal_force = sigma * A;
    out.shear_force = trial * A;
    out.elastic_energy = 0.5 * A * (sigma * sigma / kn + trial.squaredNorm() / ks);
    return out;
  }
  // Broken this step. Elastic energy of the bridge at its strength limit:
  const double e_bridge = tension
      ? 0.5 * A * (p_.tensile_strength * p_.tensile_strength / kn + tau_old.squaredNorm() / ks)
      : 0.5 * A * (sigma * sigma / kn + strength * strength / ks);
  h.state |= kBrokenBridge;
  ContactKinematics k0 = k;  // the hand-over state: plane already rotated, no increment yet
  k0.normal_old = k.normal;
  k0.twist = 0.0;
  k0.shear_increment = Vec3::Zero();
  joints::set_initial_stress(joint_, k0, tension ? 0.0 : sigma, tension ? Vec3::Zero() : tau_old, h);
  const ContactResult r0 = joints::evaluate(joint_, k0, h);  // the joint caps the handed-over traction
  ContactKinematics k1 = k0;
  k1.shear_increment = du;
  ContactResult out = joints::evaluate(joint_, k1, h);
  out.slip_dissipation += std::max(0.0, e_bridge - r0.elastic_energy);
  out.events |= kBridgeBroken | (tension ? kTensileFailure : kShearFailure);
  return out;
}

ContactStiffness BondedBridge::stiffness(const ContactKinematics& k, const ContactHistory& h) const {
  if (h.state & kBrokenBridge) return joints::stiffness(joint_, k, h);
  return {p_.normal_stiffness * k.area, p_.shear_stiffness * k.area};
}

void BondedBridge::set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau,
                                      ContactHistory& h) const {
  if (h.state & kBrokenBridge) return joints::set_initial_stress(joint_, k, sigma_n, tau, h);
  h.normal_shift = sigma_n / p_.normal_stiffness - k.overlap;
  h.shear = to_array(tau - k.normal * k.normal.dot(tau));
}

}  // namespace talus::joints
