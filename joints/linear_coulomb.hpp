#pragma once
/// Linear Coulomb slip joint with cohesion, tensile cut-off, peak-to-residual strength and dilation:
/// the Mohr-Coulomb joint of UDEC/3DEC (Cundall 1988; Itasca 3DEC manual, "Coulomb slip" joint model)
/// and eqs. 2-5 of the review paper:
///   sigma_n = k_n (u_n + u_shift),                       F_n = sigma_n A
///   tau     = tau_old - k_s du_s   (elastic predictor),  F_s = tau A
///   |tau|  <= c + sigma_n tan(phi)                        (Coulomb slip, radial return)
///   sigma_n < -T  ->  F_n = F_s = 0                        (tension cut-off)
/// Tensile or shear failure drops c, T, phi to their residual values for good (3DEC's Mohr-Coulomb
/// joint). While sliding, dilation adds normal displacement du_shift = tan(psi) d|u_s| until |u_s|
/// reaches the dilation limit (a shear reversal, d|u_s| < 0, contracts: UDEC/3DEC convention). The
/// normal-spring energy gained by dilation is taken out of the slip dissipation, so that work =
/// change of elastic energy + dissipation holds (dissipation stays >= 0 while tan(psi) <= tau/sigma_n).
///
/// History used: shear (traction [Pa]), shear_displacement, normal_shift, plastic_shear, dilation, state.
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/types.hpp"
#include "joints/contact_state.hpp"

namespace talus::joints {

class LinearCoulomb {
 public:
  struct Params {
    double normal_stiffness = 1e10;                  ///< k_n [Pa/m], > 0
    double shear_stiffness = 1e9;                    ///< k_s [Pa/m], > 0
    double friction_angle = deg2rad(30.0);           ///< peak phi [rad], [0, pi/2)
    double cohesion = 0.0;                           ///< peak c [Pa], >= 0
    double tensile_strength = 0.0;                   ///< peak T [Pa], >= 0
    double residual_friction_angle = deg2rad(30.0);  ///< phi_r [rad], [0, phi]
    double residual_cohesion = 0.0;                  ///< c_r [Pa], [0, c]
    double residual_tensile_strength = 0.0;          ///< T_r [Pa], [0, T]
    double dilation_angle = 0.0;                     ///< psi [rad], [0, pi/2)
    double dilation_limit = 0.0;                     ///< |u_s| at which dilation stops [m]; 0 = no limit
  };

  /// Validates `p`; throws InputError naming the offending parameter.
  explicit LinearCoulomb(const Params& p);

  /// One step for one sub-contact (allocation-free). Updates `h`. It is rotate() (when the plane moved)
  /// followed by respond().
  [[gnu::always_inline]] ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  /// Rotates the stored vectors this law keeps (shear, shear_displacement) with the contact plane. The
  /// engine calls it with one rotation for all the sub-contacts of a pair that share a normal.
  [[gnu::always_inline]] static void rotate(const PlaneRotation& rot, ContactHistory& h);
  /// The response to the step once the history is in the new plane: `du` the tangential shear increment
  /// [m] (in the plane), `overlap` u_n [m], `area` [m^2].
  [[gnu::always_inline]] ContactResult respond(const Vec3& du, double overlap, double area, ContactHistory& h) const;
  /// Tangent stiffnesses k_n A, k_s A [N/m].
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  /// Sets the history of a new contact so that at overlap k.overlap it carries normal stress
  /// `sigma_n` [Pa] (compression positive) and shear traction `tau` [Pa] (projected into the plane):
  /// in-situ stress initialisation.
  void set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau, ContactHistory& h) const;

  const Params& params() const { return p_; }
  double tan_friction() const { return tan_phi_; }             ///< tan(phi) [-]
  double tan_residual_friction() const { return tan_phi_r_; }  ///< tan(phi_r) [-]
  double tan_dilation() const { return tan_psi_; }             ///< tan(psi) [-]

 private:
  Params p_;
  double tan_phi_, tan_phi_r_, tan_psi_;
  bool has_peak_;  // residual parameters differ from the peak ones
};

// Inline: the engine's law loop calls it directly for the default law, so that the kinematics, the
// history and the result stay in registers (an out-of-line call spills every live vector register).
inline ContactResult LinearCoulomb::evaluate(const ContactKinematics& k, ContactHistory& h) const {
  if (k.normal_old != k.normal || k.twist != 0.0) rotate(PlaneRotation(k.normal_old, k.normal, k.twist), h);
  return respond(tangential_increment(k), k.overlap, k.area, h);
}

inline void LinearCoulomb::rotate(const PlaneRotation& rot, ContactHistory& h) {
  h.shear = rot(h.shear);
  h.shear_displacement = rot(h.shear_displacement);
}

inline ContactResult LinearCoulomb::respond(const Vec3& du, double overlap, double area, ContactHistory& h) const {
  ContactResult out;
  const Vec3 us_old = to_vec(h.shear_displacement);
  const Vec3 us_new = us_old + du;
  h.shear_displacement = to_array(us_new);
  const double A = area;
  const double kn = p_.normal_stiffness, ks = p_.shear_stiffness;
  const Vec3 tau_old = to_vec(h.shear);
  bool residual = (h.state & kResidual) != 0;

  double sigma = kn * (overlap + h.normal_shift);
  // Tension cut-off: beyond the tensile strength the joint opens; with a peak strength this is
  // tensile failure and the residual strength applies from now on.
  const double T = residual ? p_.residual_tensile_strength : p_.tensile_strength;
  if (sigma < -T) {
    out.slip_dissipation = 0.5 * A * (T * T / kn + tau_old.squaredNorm() / ks);  // energy at the limit, released
    if (!residual) {
      h.state |= kResidual;
      if (has_peak_) out.events |= kTensileFailure;
    }
    h.shear = {0.0, 0.0, 0.0};
    out.events |= kSeparated;
    return out;
  }

  const Vec3 trial = tau_old - ks * du;
  const double a = trial.norm();
  const double cap_peak =
      std::max(0.0, (residual ? p_.residual_cohesion : p_.cohesion) + sigma * (residual ? tan_phi_r_ : tan_phi_));
  Vec3 tau = trial;
  if (a > cap_peak) {
    out.events |= kSlipping;
    double cap = cap_peak;
    if (!residual) {
      // Shear failure: the strength drops from the peak to the residual envelope in this step.
      h.state |= kResidual;
      residual = true;
      if (has_peak_) out.events |= kShearFailure;
      const double cap_res = std::min(cap_peak, std::max(0.0, p_.residual_cohesion + sigma * tan_phi_r_));
      // Path: elastic to the peak, brittle drop to the residual, slip at the residual.
      out.slip_dissipation = A * return_dissipation(a, cap_res, cap_peak, du.norm(), ks);
      cap = cap_res;
    } else {
      out.slip_dissipation = A * return_dissipation(a, cap, cap, du.norm(), ks);
    }
    tau = (a > 0.0) ? Vec3(trial * (cap / a)) : Vec3::Zero();
    h.plastic_shear += (a - cap) / ks;
    if (tan_psi_ > 0.0) {
      const double lim = p_.dilation_limit > 0.0 ? p_.dilation_limit : std::numeric_limits<double>::infinity();
      const double d = tan_psi_ * (std::min(us_new.norm(), lim) - std::min(us_old.norm(), lim));
      h.normal_shift += d;
      h.dilation += d;
      // Dilation against a confined joint raises sigma_n. The energy that stores in the normal spring,
      // A (sigma d + kn d^2 / 2), is work of the shear force that is not dissipated.
      out.slip_dissipation -= A * (sigma * d + 0.5 * kn * d * d);
      sigma = kn * (overlap + h.normal_shift);
    }
  }
  h.shear = to_array(tau);
  out.normal_force = sigma * A;
  out.shear_force = tau * A;
  out.elastic_energy = 0.5 * A * (sigma * sigma / kn + tau.squaredNorm() / ks);
  return out;
}

}  // namespace talus::joints
