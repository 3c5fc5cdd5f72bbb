#pragma once
/// Barton-Bandis joint: hyperbolic normal closure (Bandis, Lumsden & Barton 1983) and the JRC-JCS
/// peak shear strength (Barton & Choubey 1977), with a constant elastic shear stiffness.
///   sigma_n = K_ni dv / (1 - dv / V_m)              dv = u_n + u_shift > 0 (closure), else open
///   tau_p   = sigma_n tan(phi_r + JRC log10(JCS / sigma_n)),  the angle capped at phi_max (default
///             70 deg, Barton & Choubey's upper limit) and the log term at >= 0 (sigma_n >= JCS)
///   tau     = tau_old - k_s du_s, radially returned to tau_p
/// The hyperbola has an asymptote at dv = V_m. Above dv = kClosureFraction * V_m the curve is
/// continued by its tangent (joints/hyperbolic_closure.hpp), so that a finite force and stiffness exist for any
/// overlap (an explicit code must never evaluate an infinite stress).
/// Peak to residual: once tau_p is first reached, JRC drops to residual_jrc (default: JRC, i.e.
/// perfectly plastic at the peak).
///
/// History used: shear (traction [Pa]), shear_displacement, normal_shift, plastic_shear, state.
#include "core/types.hpp"
#include "joints/contact_state.hpp"
#include "joints/hyperbolic_closure.hpp"

namespace talus::joints {

class BartonBandis {
 public:
  /// Closure fraction dv/V_m beyond which the hyperbola is continued linearly [-].
  static constexpr double kClosureFraction = HyperbolicClosure::kClosureFraction;

  struct Params {
    double initial_normal_stiffness = 1e10;          ///< K_ni [Pa/m], > 0
    double max_closure = 1e-3;                       ///< V_m [m], > 0
    double shear_stiffness = 1e9;                    ///< k_s [Pa/m], > 0
    double jrc = 10.0;                               ///< joint roughness coefficient [-], [0, 20]
    double jcs = 100e6;                              ///< joint wall compressive strength [Pa], > 0
    double residual_friction_angle = deg2rad(30.0);  ///< phi_r [rad], [0, pi/2)
    double max_friction_angle = deg2rad(70.0);       ///< phi_max [rad], [phi_r, pi/2)
    double residual_jrc = 10.0;                      ///< JRC after the peak [-], [0, jrc]
  };

  explicit BartonBandis(const Params& p);

  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  void set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau, ContactHistory& h) const;

  /// Normal stress at closure dv [Pa] (0 for dv <= 0).
  double normal_stress(double dv) const;
  /// Tangent normal stiffness d sigma_n / d dv at closure dv [Pa/m].
  double normal_tangent(double dv) const;
  /// Closure at normal stress sigma_n >= 0 [m] (inverse of normal_stress).
  double closure(double sigma_n) const;
  /// Elastic normal energy per unit area stored at closure dv [J/m^2]: integral of sigma_n d(dv).
  double normal_energy(double dv) const;
  /// Peak shear strength at normal stress sigma_n with roughness `jrc` [Pa].
  double shear_strength(double sigma_n, double jrc) const;
  const Params& params() const { return p_; }

 private:
  Params p_;
  HyperbolicClosure closure_;
};

/// Peak shear displacement of a joint of length L [m] and roughness JRC (Barton & Bandis 1982):
/// delta_peak = (L / 500) (JRC / L)^0.33 [m]. A secant shear stiffness for the Barton-Bandis law is
/// k_s = tau_p(sigma_ref) / delta_peak at a reference normal stress.
double barton_peak_shear_displacement(double length, double jrc);

}  // namespace talus::joints
