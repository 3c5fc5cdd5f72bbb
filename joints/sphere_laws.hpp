#pragma once
/// Contact laws of the sphere-DEM mode. Stiffnesses are in N/m (no contact area); the history field
/// `shear` holds the tangential spring force [N]. Both use k.effective_radius R* = r_A r_B/(r_A + r_B)
/// (R* = r for a sphere on a wall), k.effective_mass m* and k.closing_velocity for the dashpots.
///
/// LinearSpringDashpot (Cundall & Strack 1979), with the stiffnesses of YADE's FrictPhys for equal
/// moduli: k_n = 2 E r_A r_B / (r_A + r_B) = 2 E R*, k_s = ratio k_n (YADE's default ratio 0.3):
///   F_n = k_n delta + c_n d(delta)/dt,  c_n = 2 zeta sqrt(m* k_n),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
///   f_s = f_s,old - k_s du_s,  |f_s| <= tan(phi) max(F_n, 0)
/// The dashpot may pull (F_n < 0) just before separation, as in the classical model; that keeps the
/// coefficient of restitution exactly e for a binary collision.
///
/// HertzMindlin (Hertz normal, Mindlin 1949 no-slip tangential stiffness; Johnson 1985, ch. 4 and 7;
/// damping of Tsuji, Tanaka & Ishida 1992 in the form used by EDEM/LIGGGHTS):
///   F_n = 4/3 E* sqrt(R*) delta^1.5 + F_nd,   S_n = 2 E* sqrt(R* delta)   (= dF_n/d delta)
///   S_t = 8 G* sqrt(R* delta),                f_t = f_t,old - S_t du_t,  |f| <= tan(phi) max(F_n, 0)
///   F_nd = -2 sqrt(5/6) beta sqrt(S_n m*) v_close,  F_td = -2 sqrt(5/6) beta sqrt(S_t m*) (-v_t),
///   beta = ln e / sqrt(ln^2 e + pi^2)
/// The tangential dashpot acts only while sticking and the total shear force is kept within the
/// Coulomb limit. No Mindlin-Deresiewicz load-history scaling of the tangential force.
#include "core/types.hpp"
#include "joints/contact_state.hpp"

namespace talus::joints {

class LinearSpringDashpot {
 public:
  struct Params {
    double young_modulus = 1e9;             ///< E [Pa], > 0 (k_n = 2 E R*)
    double shear_stiffness_ratio = 0.3;     ///< k_s / k_n [-], > 0
    double friction_angle = deg2rad(30.0);  ///< [rad], [0, pi/2)
    double restitution = 1.0;               ///< coefficient of restitution e [-], (0, 1]
  };
  explicit LinearSpringDashpot(const Params& p);
  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  const Params& params() const { return p_; }

 private:
  Params p_;
  double tan_phi_, zeta_;
};

class HertzMindlin {
 public:
  struct Params {
    double effective_modulus = 1e9;         ///< E* [Pa], > 0: 1/E* = (1-nu_A^2)/E_A + (1-nu_B^2)/E_B
    double effective_shear_modulus = 4e8;   ///< G* [Pa], > 0: 1/G* = 2(2-nu_A)(1+nu_A)/E_A + (A->B)
    double friction_angle = deg2rad(30.0);  ///< [rad], [0, pi/2)
    double restitution = 1.0;               ///< e [-], (0, 1]
  };
  /// E*, G* for two bodies of the same material (Young's modulus E [Pa], Poisson's ratio nu):
  /// E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu)).
  static Params same_material(double young_modulus, double poisson_ratio, double friction_angle, double restitution);
  explicit HertzMindlin(const Params& p);
  ContactResult evaluate(const ContactKinematics& k, ContactHistory& h) const;
  ContactStiffness stiffness(const ContactKinematics& k, const ContactHistory& h) const;
  /// Elastic normal force at overlap delta for effective radius R [N].
  double normal_force(double delta, double radius) const;
  const Params& params() const { return p_; }

 private:
  Params p_;
  double tan_phi_, beta_;
};

}  // namespace talus::joints
