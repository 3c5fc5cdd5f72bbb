#pragma once
/// Continuously yielding (CY) joint of Cundall & Lemos (1990), the form implemented in UDEC/3DEC:
///   normal:  d sigma_n = k_n d u_n,  k_n = a_n sigma_n^e_n
///   shear:   d tau = F k_s d u_s,    k_s = a_s sigma_n^e_s
///            F = (1 - tau/tau_m) / (1 - r),   tau_m = sigma_n tan(phi_m)   (bounding strength)
///            r = tau/tau_m at the last shear reversal (0 initially), so that every reversal starts
///            with the full stiffness k_s
///   plastic: d u_p = (1 - F) |d u_s|,   d phi_m = -(phi_m - phi) d u_p / R
/// so the shear stress approaches the bound smoothly (hardening of the stress-displacement curve),
/// and phi_m decays with plastic shear from phi_m0 to the basic friction angle phi (softening).
///
/// Choices of this implementation (documented in docs/joints.md):
///  - k_n and k_s have lower bounds k_n0, k_s0 (the stiffness at zero normal stress), without which
///    a fresh contact at sigma_n = 0 would have zero stiffness and could never be loaded.
///  - The normal law is integrated in closed form (the exact solution of d sigma/du = max(a_n
///    sigma^e_n, k_n0)), so sigma_n is a function of the closure only: no drift, exact energy.
///  - The phi_m update is integrated exactly over a step (exponential), stable for any step.
///  - 3D: d u_s and tau are vectors; tau/tau_m is the signed projection of tau on the loading
///    direction -d u_s / |d u_s|, and a reversal is a shear increment with a negative dot product with
///    the previous one. For collinear shear this is the scalar model exactly.
///  - r is limited to [-1, 0.75] (keeps 1 - r >= 0.25), F to [0, 1].
///  - No dilation and no tensile strength: the joint opens (no force) when the closure is <= 0.
///
/// History used: shear (traction [Pa]), shear_displacement, normal_shift, plastic_shear,
/// friction_state (phi_m), reversal_factor (r), last_direction, state (kInitialised).
#include "core/types.hpp"
#include "joints/contact_state.hpp"

namespace talus::joints {

class ContinuouslyYielding {
 public:
  struct Params {
    double normal_coefficient = 1e8;                ///< a_n [Pa^(1-e_n)/m], > 0
    double normal_exponent = 0.0;                   ///< e_n [-], [0, 1)
    double shear_coefficient = 1e7;                 ///< a_s [Pa^(1-e_s)/m], > 0
    double shear_exponent = 0.0;                    ///< e_s [-], [0, 1)
    double min_normal_stiffness = 1e9;              ///< k_n0, stiffness at zero normal stress [Pa/m], > 0
    double min_shear_stiffness = 1e8;               ///< k_s0 [Pa/m], > 0
    double friction_angle = deg2rad(30.0);          ///< basic friction angle phi [rad], [0, pi/2)
    double initial_friction_angle = deg2rad(40.0);  ///< phi_m0 [rad], [0, pi/2)
    double roughness = 1e-3;                        ///< R, plastic shear length of the phi_m decay [m], > 0
  };
  /// Upper limit of the reversal factor r [-].
  static constexpr double kMaxReversalFactor = 0.75;

  explicit ContinuouslyYielding(const Params& p);

  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  void set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau, ContactHistory& h) const;

  /// Normal stress at closure u [Pa] (closed-form integral of d sigma/du = k_n(sigma)).
  double normal_stress(double u) const;
  /// Closure at normal stress sigma_n [m] (inverse of normal_stress).
  double closure(double sigma_n) const;
  /// Elastic normal energy per unit area at closure u [J/m^2].
  double normal_energy(double u) const;
  /// Tangent stiffnesses at normal stress sigma_n [Pa/m].
  double normal_tangent(double sigma_n) const;
  double shear_tangent(double sigma_n) const;
  const Params& params() const { return p_; }

 private:
  Params p_;
  double sigma_star_, u_star_;  // end of the k_n0 branch (infinite for e_n = 0 with a_n <= k_n0)
};

}  // namespace talus::joints
