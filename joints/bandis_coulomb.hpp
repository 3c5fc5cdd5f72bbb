#pragma once
/// Bandis-Coulomb joint: the hyperbolic normal closure of Bandis, Lumsden & Barton (1983) with Coulomb friction
/// and shear dilation, the joint of the stress-dependent permeability studies (a closure bounded by the maximum
/// closure V_m, so the mechanical aperture b0 - closure + dilation stays above the residual aperture b0 - V_m):
///   sigma_n = K_ni dv / (1 - dv / V_m)          dv = u_n + u_shift > 0 (closure), else open (no tension)
///   tau     = tau_old - k_s du_s,  |tau| <= sigma_n tan(phi)   (radial return)
///   dilation: du_shift = tan(psi) du_p while sliding, du_p the plastic shear displacement of the step, until the
///             plastic shear path reaches the dilation limit (a reversal does not contract)
/// The normal-spring energy gained by dilation, A (E(dv + d) - E(dv)) with E the closure energy per area, is taken
/// out of the slip dissipation, so that work = change of elastic energy + dissipation holds.
/// The normal part is joints/hyperbolic_closure.hpp (as BartonBandis's); parameters from [joint]
/// (model = "bandis_coulomb": bb_initial_normal_stiffness, bb_max_closure, shear_stiffness, friction_angle,
/// dilation_angle, dilation_limit).
///
/// History used: shear (traction [Pa]), shear_displacement, normal_shift, plastic_shear, dilation.
#include "core/types.hpp"
#include "joints/contact_state.hpp"
#include "joints/hyperbolic_closure.hpp"

namespace talus::joints {

class BandisCoulomb {
 public:
  struct Params {
    double initial_normal_stiffness = 1e10;  ///< K_ni [Pa/m], > 0
    double max_closure = 1e-3;               ///< V_m [m], > 0
    double shear_stiffness = 1e9;            ///< k_s [Pa/m], > 0
    double friction_angle = deg2rad(30.0);   ///< phi [rad], [0, pi/2)
    double dilation_angle = 0.0;             ///< psi [rad], [0, phi]
    double dilation_limit = 0.0;             ///< plastic shear path at which dilation stops [m]; 0 = no limit
  };

  /// Validates `p`; throws InputError naming the offending parameter.
  explicit BandisCoulomb(const Params& p);

  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  /// Tangent stiffnesses [N/m]: the hyperbola's at the current closure, k_s A.
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  /// The history of a new contact carrying `sigma_n` [Pa] and `tau` [Pa] at overlap k.overlap (in-situ stress).
  void set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau, ContactHistory& h) const;

  const Params& params() const { return p_; }
  const HyperbolicClosure& closure() const { return closure_; }

 private:
  Params p_;
  HyperbolicClosure closure_;
  double tan_phi_, tan_psi_;
};

}  // namespace talus::joints
