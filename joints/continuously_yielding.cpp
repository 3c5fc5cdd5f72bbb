#include "joints/continuously_yielding.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

ContinuouslyYielding::ContinuouslyYielding(const Params& p) : p_(p) {
  const double half_pi = 0.5 * kPi;
  const auto positive = [](double x) { return x > 0.0 && std::isfinite(x); };
  check(positive(p.normal_coefficient), "cy_normal_coefficient", "a_n must be a finite number > 0 [Pa^(1-e_n)/m]");
  check(p.normal_exponent >= 0.0 && p.normal_exponent < 1.0, "cy_normal_exponent", "e_n must be in [0, 1)");
  check(positive(p.shear_coefficient), "cy_shear_coefficient", "a_s must be a finite number > 0 [Pa^(1-e_s)/m]");
  check(p.shear_exponent >= 0.0 && p.shear_exponent < 1.0, "cy_shear_exponent", "e_s must be in [0, 1)");
  check(positive(p.min_normal_stiffness), "normal_stiffness", "k_n0 must be a finite number > 0 [Pa/m]");
  check(positive(p.min_shear_stiffness), "shear_stiffness", "k_s0 must be a finite number > 0 [Pa/m]");
  check(p.friction_angle >= 0.0 && p.friction_angle < half_pi, "friction_angle",
        "friction angle must be in [0, 90) deg");
  check(p.initial_friction_angle >= 0.0 && p.initial_friction_angle < half_pi, "initial_friction_angle",
        "initial friction angle must be in [0, 90) deg");
  check(positive(p.roughness), "roughness", "roughness R must be a finite number > 0 [m]");
  const double a = p.normal_coefficient, e = p.normal_exponent, k0 = p.min_normal_stiffness;
  if (e == 0.0) sigma_star_ = a >= k0 ? 0.0 : std::numeric_limits<double>::infinity();
  else sigma_star_ = std::pow(k0 / a, 1.0 / e);  // a sigma*^e = k0
  u_star_ = sigma_star_ / k0;
}

double ContinuouslyYielding::normal_stress(double u) const {
  if (u <= 0.0) return 0.0;
  if (u <= u_star_) return p_.min_normal_stiffness * u;
  // sigma^(1-e) = sigma*^(1-e) + (1-e) a (u - u*)
  const double e = p_.normal_exponent;
  const double w = std::pow(sigma_star_, 1.0 - e) + (1.0 - e) * p_.normal_coefficient * (u - u_star_);
  return std::pow(w, 1.0 / (1.0 - e));
}

double ContinuouslyYielding::closure(double sigma_n) const {
  if (sigma_n <= 0.0) return 0.0;
  if (sigma_n <= sigma_star_) return sigma_n / p_.min_normal_stiffness;
  const double e = p_.normal_exponent;
  return u_star_ + (std::pow(sigma_n, 1.0 - e) - std::pow(sigma_star_, 1.0 - e)) / ((1.0 - e) * p_.normal_coefficient);
}

double ContinuouslyYielding::normal_energy(double u) const {
  if (u <= 0.0) return 0.0;
  const double k0 = p_.min_normal_stiffness;
  if (u <= u_star_) return 0.5 * k0 * u * u;
  // integral of sigma du over the power branch: sigma^(2-e) / ((2-e) a)
  const double e = p_.normal_exponent, a = p_.normal_coefficient;
  const double s = normal_stress(u);
  return 0.5 * k0 * u_star_ * u_star_ + (std::pow(s, 2.0 - e) - std::pow(sigma_star_, 2.0 - e)) / ((2.0 - e) * a);
}

double ContinuouslyYielding::normal_tangent(double sigma_n) const {
  return std::max(p_.normal_coefficient * std::pow(std::max(sigma_n, 0.0), p_.normal_exponent),
                  p_.min_normal_stiffness);
}

double ContinuouslyYielding::shear_tangent(double sigma_n) const {
  return std::max(p_.shear_coefficient * std::pow(std::max(sigma_n, 0.0), p_.shear_exponent), p_.min_shear_stiffness);
}

ContactResult ContinuouslyYielding::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  ContactResult out;
  rotate_history(h, k);
  if (!(h.state & kInitialised)) {
    h.friction_state = p_.initial_friction_angle;
    h.state |= kInitialised;
  }
  const Vec3 du = tangential_increment(k);
  h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
  const double A = k.area;
  const Vec3 tau_old = to_vec(h.shear);
  const double u = k.overlap + h.normal_shift;
  const double sigma = normal_stress(u);
  const double ks = shear_tangent(sigma);
  if (sigma <= 0.0) {
    out.slip_dissipation = 0.5 * A * tau_old.squaredNorm() / ks;
    h.shear = {0.0, 0.0, 0.0};
    h.reversal_factor = 0.0;
    out.events = kSeparated;
    return out;
  }
  const double tau_m = sigma * std::tan(h.friction_state);
  const double d = du.norm();
  Vec3 tau = tau_old;
  double du_p = 0.0;
  if (d > 0.0) {
    const Vec3 dir = du / d;
    const double q = tau_m > 0.0 ? -tau_old.dot(dir) / tau_m : 1.0;  // signed tau/tau_m along the loading
    if (to_vec(h.last_direction).dot(dir) < 0.0)                     // shear reversal
      h.reversal_factor = std::clamp(q, -1.0, kMaxReversalFactor);
    h.last_direction = to_array(dir);
    const double F = std::clamp((1.0 - q) / (1.0 - h.reversal_factor), 0.0, 1.0);
    tau = tau_old - F * ks * du;
    du_p = (1.0 - F) * d;
  }
  const double t = tau.norm();
  if (t >= tau_m) {  // at (or pushed beyond, after a drop of sigma_n or phi_m) the bound: slide on it
    // energy released when tau is pulled back onto a bound that dropped below it
    out.slip_dissipation += 0.5 * A * (t * t - tau_m * tau_m) / ks;
    if (t > 0.0) tau *= tau_m / t;
    out.events |= kSlipping;
  }
  if (du_p > 0.0) {
    // exact integral over the step of d phi_m = -(phi_m - phi) du_p / R
    h.friction_state = p_.friction_angle + (h.friction_state - p_.friction_angle) * std::exp(-du_p / p_.roughness);
    h.plastic_shear += du_p;
    out.slip_dissipation += A * 0.5 * (tau_old.norm() + tau.norm()) * du_p;
  }
  h.shear = to_array(tau);
  out.normal_force = sigma * A;
  out.shear_force = tau * A;
  out.elastic_energy = A * (normal_energy(u) + 0.5 * tau.squaredNorm() / ks);
  return out;
}

ContactStiffness ContinuouslyYielding::stiffness(const ContactKinematics& k, const ContactHistory& h) const {
  const double sigma = normal_stress(k.overlap + h.normal_shift);
  return {normal_tangent(sigma) * k.area, shear_tangent(sigma) * k.area};
}

void ContinuouslyYielding::set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau,
                                              ContactHistory& h) const {
  h.normal_shift = closure(sigma_n) - k.overlap;
  h.shear = to_array(tau - k.normal * k.normal.dot(tau));
}

}  // namespace talus::joints
