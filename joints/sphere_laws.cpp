#include "joints/sphere_laws.hpp"

#include <algorithm>
#include <cmath>

#include "joints/detail/check.hpp"

namespace talus::joints {

using detail::check;

namespace {

void check_common(double friction_angle, double restitution) {
  check(friction_angle >= 0.0 && friction_angle < 0.5 * kPi, "friction_angle", "friction angle must be in [0, 90) deg");
  check(restitution > 0.0 && restitution <= 1.0, "restitution", "coefficient of restitution must be in (0, 1]");
}

// Tangential spring with radial return to the Coulomb limit `cap` [N]; returns the friction work.
double tangential_spring(Vec3& f, const Vec3& du, double ks, double cap, ContactResult& out) {
  const Vec3 trial = f - ks * du;
  const double a = trial.norm();
  if (a > cap) {
    out.events |= kSlipping;
    f = a > 0.0 ? Vec3(trial * (cap / a)) : Vec3::Zero();
    return return_dissipation(a, cap, cap, du.norm(), ks);
  }
  f = trial;
  return 0.0;
}

// Contact has come apart: no force, the stored tangential spring energy is released.
ContactResult separated(ContactHistory& h, double ks) {
  ContactResult out;
  const Vec3 f = to_vec(h.shear);
  out.slip_dissipation = ks > 0.0 ? 0.5 * f.squaredNorm() / ks : 0.0;
  h.shear = {0.0, 0.0, 0.0};
  out.events = kSeparated;
  return out;
}

}  // namespace

LinearSpringDashpot::LinearSpringDashpot(const Params& p) : p_(p) {
  check(p.young_modulus > 0.0 && std::isfinite(p.young_modulus), "young_modulus",
        "Young's modulus must be finite and > 0 [Pa]");
  check(p.shear_stiffness_ratio > 0.0 && std::isfinite(p.shear_stiffness_ratio), "shear_stiffness_ratio",
        "shear to normal stiffness ratio must be finite and > 0");
  check_common(p.friction_angle, p.restitution);
  tan_phi_ = std::tan(p.friction_angle);
  const double l = std::log(p.restitution);
  zeta_ = -l / std::sqrt(kPi * kPi + l * l);
}

ContactResult LinearSpringDashpot::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  rotate_history(h, k);
  const Vec3 du = tangential_increment(k);
  h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
  const double kn = 2.0 * p_.young_modulus * k.effective_radius, ks = p_.shear_stiffness_ratio * kn;
  const double delta = k.overlap;
  if (delta <= 0.0) return separated(h, ks);
  ContactResult out;
  const double cn = 2.0 * zeta_ * std::sqrt(std::max(k.effective_mass, 0.0) * kn);
  const double f_damp = cn * k.closing_velocity;
  out.normal_force = kn * delta + f_damp;
  out.damping_dissipation = f_damp * k.closing_velocity * k.dt;
  Vec3 f = to_vec(h.shear);
  out.slip_dissipation = tangential_spring(f, du, ks, tan_phi_ * std::max(out.normal_force, 0.0), out);
  h.shear = to_array(f);
  out.shear_force = f;
  out.elastic_energy = 0.5 * kn * delta * delta + 0.5 * f.squaredNorm() / ks;
  return out;
}

ContactStiffness LinearSpringDashpot::stiffness(const ContactKinematics& k, const ContactHistory&) const {
  const double kn = 2.0 * p_.young_modulus * k.effective_radius;
  return {kn, p_.shear_stiffness_ratio * kn};
}

HertzMindlin::Params HertzMindlin::same_material(double young_modulus, double poisson_ratio, double friction_angle,
                                                 double restitution) {
  check(young_modulus > 0.0 && std::isfinite(young_modulus), "young_modulus",
        "Young's modulus must be finite and > 0 [Pa]");
  check(poisson_ratio > -1.0 && poisson_ratio < 0.5, "poisson_ratio", "Poisson's ratio must be in (-1, 0.5)");
  Params p;
  p.effective_modulus = young_modulus / (2.0 * (1.0 - poisson_ratio * poisson_ratio));
  p.effective_shear_modulus = young_modulus / (4.0 * (2.0 - poisson_ratio) * (1.0 + poisson_ratio));
  p.friction_angle = friction_angle;
  p.restitution = restitution;
  return p;
}

HertzMindlin::HertzMindlin(const Params& p) : p_(p) {
  check(p.effective_modulus > 0.0 && std::isfinite(p.effective_modulus), "young_modulus",
        "effective modulus E* must be finite and > 0 [Pa]");
  check(p.effective_shear_modulus > 0.0 && std::isfinite(p.effective_shear_modulus), "poisson_ratio",
        "effective shear modulus G* must be finite and > 0 [Pa]");
  check_common(p.friction_angle, p.restitution);
  tan_phi_ = std::tan(p.friction_angle);
  const double l = std::log(p.restitution);
  beta_ = l / std::sqrt(l * l + kPi * kPi);
}

double HertzMindlin::normal_force(double delta, double radius) const {
  if (delta <= 0.0) return 0.0;
  return 4.0 / 3.0 * p_.effective_modulus * std::sqrt(radius) * std::pow(delta, 1.5);
}

ContactResult HertzMindlin::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  rotate_history(h, k);
  const Vec3 du = tangential_increment(k);
  h.shear_displacement = to_array(to_vec(h.shear_displacement) + du);
  const double delta = k.overlap, R = k.effective_radius;
  const double a = std::sqrt(std::max(R * delta, 0.0));  // contact radius of Hertz theory
  const double sn = 2.0 * p_.effective_modulus * a, st = 8.0 * p_.effective_shear_modulus * a;
  if (delta <= 0.0) return separated(h, st);
  ContactResult out;
  const double m = std::max(k.effective_mass, 0.0);
  const double c = -2.0 * std::sqrt(5.0 / 6.0) * beta_;              // >= 0
  const double f_el = 4.0 / 3.0 * p_.effective_modulus * a * delta;  // = 4/3 E* sqrt(R) delta^1.5
  const double f_nd = c * std::sqrt(sn * m) * k.closing_velocity;
  out.normal_force = f_el + f_nd;
  out.damping_dissipation = f_nd * k.closing_velocity * k.dt;
  const double cap = tan_phi_ * std::max(out.normal_force, 0.0);
  Vec3 f = to_vec(h.shear);
  out.slip_dissipation = tangential_spring(f, du, st, cap, out);
  h.shear = to_array(f);
  Vec3 total = f;
  if (!(out.events & kSlipping) && k.dt > 0.0 && c > 0.0) {
    const Vec3 f_td = -c * std::sqrt(st * m) * (du / k.dt);
    total = f + f_td;
    const double tn = total.norm();
    if (tn > cap) total *= cap / tn;
    out.damping_dissipation += std::max(0.0, -(total - f).dot(du));
  }
  out.shear_force = total;
  out.elastic_energy = 0.4 * f_el * delta + 0.5 * f.squaredNorm() / st;  // 8/15 E* sqrt(R) delta^2.5 = 2/5 F delta
  return out;
}

ContactStiffness HertzMindlin::stiffness(const ContactKinematics& k, const ContactHistory&) const {
  const double a = std::sqrt(std::max(k.effective_radius * k.overlap, 0.0));
  return {2.0 * p_.effective_modulus * a, 8.0 * p_.effective_shear_modulus * a};
}

}  // namespace talus::joints
