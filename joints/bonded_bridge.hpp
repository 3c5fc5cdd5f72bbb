#pragma once
/// Bonded rock bridge: the intact part of a joint plane where the joint set's persistence is < 1.
/// Until it breaks the bridge is linear elastic with the intact strength of rock:
///   sigma_n = k_n (u_n + u_shift),  tau = tau_old - k_s du_s,
///   tensile failure when sigma_n < -T_b, shear failure when |tau| > c_b + sigma_n tan(phi_b).
/// On breaking (kBridgeBroken with kTensileFailure or kShearFailure) the contact switches for good to
/// the law of its joint set. The hand-over keeps the displacement history and the stresses sensible:
///  - shear failure: the joint starts from the bridge's normal stress and shear traction at the start
///    of the step (set_initial_stress), then takes this step's increment (and is capped at once by
///    its own strength);
///  - tensile failure: the joint starts stress-free at the current opening (the new crack faces mate
///    where they broke), so it reloads in compression only when the blocks come back together.
/// The elastic energy lost in the hand-over is reported as slip_dissipation.
///
/// History used: as the joint law, plus state bit kBrokenBridge.
#include "core/types.hpp"
#include "joints/contact_state.hpp"
#include "joints/rock_joint_law.hpp"

namespace talus::joints {

class BondedBridge {
 public:
  struct Params {
    double normal_stiffness = 1e11;         ///< intact k_n [Pa/m], > 0
    double shear_stiffness = 1e10;          ///< intact k_s [Pa/m], > 0
    double tensile_strength = 5e6;          ///< T_b [Pa], >= 0
    double cohesion = 10e6;                 ///< c_b [Pa], >= 0
    double friction_angle = deg2rad(45.0);  ///< phi_b of the intact envelope [rad], [0, pi/2)
  };

  /// `joint`: the law of the joint set, used once the bridge is broken.
  BondedBridge(const Params& p, RockJointLaw joint);

  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  /// In-situ stress of an intact bridge (of the joint law once broken).
  void set_initial_stress(const ContactKinematics& k, double sigma_n, const Vec3& tau, ContactHistory& h) const;

  const Params& params() const { return p_; }
  const RockJointLaw& joint() const { return joint_; }

 private:
  Params p_;
  double tan_phi_;
  RockJointLaw joint_;
};

}  // namespace talus::joints
