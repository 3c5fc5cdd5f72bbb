#include "joints/barton_bandis.hpp"

#include <algorithm>
#include <cmath>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

BartonBandis::BartonBandis(const Params& p) : p_(p), closure_(p.initial_normal_stiffness, p.max_closure) {
  const double half_pi = 0.5 * kPi;
  check(p.initial_normal_stiffness > 0.0 && std::isfinite(p.initial_normal_stiffness), "bb_initial_normal_stiffness",
        "initial normal stiffness K_ni must be a finite number > 0 [Pa/m]");
  check(p.max_closure > 0.0 && std::isfinite(p.max_closure), "bb_max_closure",
        "maximum closure V_m must be a finite number > 0 [m]");
  check(p.shear_stiffness > 0.0 && std::isfinite(p.shear_stiffness), "shear_stiffness",
        "shear stiffness must be a finite number > 0 [Pa/m]");
  check(p.jrc >= 0.0 && p.jrc <= 20.0, "jrc", "JRC must be in [0, 20]");
  check(p.jcs > 0.0 && std::isfinite(p.jcs), "jcs", "JCS must be a finite number > 0 [Pa]");
  check(p.residual_friction_angle >= 0.0 && p.residual_friction_angle < half_pi, "friction_angle",
        "residual friction angle phi_r must be in [0, 90) deg");
  check(p.max_friction_angle >= p.residual_friction_angle && p.max_friction_angle < half_pi, "max_friction_angle",
        "maximum friction angle must be in [phi_r, 90) deg");
  check(p.residual_jrc >= 0.0 && p.residual_jrc <= p.jrc, "residual_jrc", "residual JRC must be in [0, jrc]");
}

double BartonBandis::normal_stress(double dv) const { return closure_.stress(dv); }

double BartonBandis::normal_tangent(double dv) const { return closure_.tangent(dv); }

double BartonBandis::closure(double sigma_n) const { return closure_.closure(sigma_n); }

double BartonBandis::normal_energy(double dv) const { return closure_.energy(dv); }

double BartonBandis::shear_strength(double sigma_n, double jrc) const {
  if (sigma_n <= 0.0) return 0.0;
  const double roughness = deg2rad(jrc * std::max(0.0, std::log10(p_.jcs / sigma_n)));  // JRC log10(JCS/sigma) [deg]
  const double angle = std::min(p_.residual_friction_angle + roughness, p_.max_friction_angle);
  return sigma_n * std::tan(angle);
}

ContactResult BartonBandis::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  ContactResult out;
  rotate_history(h, k);
  const Vec3 du = tangential_increment(k);
  h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
  const double A = k.area, ks = p_.shear_stiffness;
  const Vec3 tau_old = to_vec(h.shear);
  const double dv = k.overlap + h.normal_shift;
  if (dv <= 0.0) {  // open: no tensile strength
    out.slip_dissipation = 0.5 * A * tau_old.squaredNorm() / ks;
    h.shear = {0.0, 0.0, 0.0};
    out.events = kSeparated;
    return out;
  }
  const double sigma = normal_stress(dv);
  const bool past_peak = (h.state & kPeakReached) != 0;
  const double cap_now = shear_strength(sigma, past_peak ? p_.residual_jrc : p_.jrc);
  const Vec3 trial = tau_old - ks * du;
  const double a = trial.norm();
  Vec3 tau = trial;
  if (a > cap_now) {
    out.events |= kSlipping;
    double cap = cap_now;
    if (!past_peak) {
      h.state |= kPeakReached | kResidual;
      const double cap_res = shear_strength(sigma, p_.residual_jrc);
      if (p_.residual_jrc < p_.jrc) out.events |= kShearFailure;
      // Elastic to the peak, drop to the residual, slip at the residual (as LinearCoulomb).
      out.slip_dissipation = A * return_dissipation(a, cap_res, cap_now, du.norm(), ks);
      cap = cap_res;
    } else {
      out.slip_dissipation = A * return_dissipation(a, cap, cap, du.norm(), ks);
    }
    tau = a > 0.0 ? Vec3(trial * (cap / a)) : Vec3::Zero();
    h.plastic_shear += (a - cap) / ks;
  }
  h.shear = to_array(tau);
  out.normal_force = sigma * A;
  out.shear_force = tau * A;
  out.elastic_energy = A * (normal_energy(dv) + 0.5 * tau.squaredNorm() / ks);
  return out;
}

ContactStiffness BartonBandis::stiffness(const ContactKinematics& k, const ContactHistory& h) const {
  return {normal_tangent(k.overlap + h.normal_shift) * k.area, p_.shear_stiffness * k.area};
}

void BartonBandis::set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau,
                                      ContactHistory& h) const {
  h.normal_shift = closure(sigma_n) - k.overlap;
  h.shear = to_array(tau - k.normal * k.normal.dot(tau));
}

double barton_peak_shear_displacement(double length, double jrc) {
  detail::check(length > 0.0 && std::isfinite(length), "length", "joint length must be a finite number > 0 [m]");
  detail::check(jrc >= 0.0 && jrc <= 20.0, "jrc", "JRC must be in [0, 20]");
  return length / 500.0 * std::pow(jrc / length, 0.33);
}

}  // namespace talus::joints
