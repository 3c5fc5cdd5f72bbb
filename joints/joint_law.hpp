#pragma once
/// The one type the engine holds per law: JointLaw, a std::variant over every law class. The engine
/// keeps a small table of JointLaw (one per joint set, plus bridges and the outer faces) and, per
/// sub-contact, a law index and a ContactHistory in contiguous arrays; evaluate() dispatches with
/// std::visit (a jump on the variant index, no virtual call, no allocation).
///
///   std::vector<JointLaw> laws = {make_joint_law(case.joint)};
///   ContactResult r = evaluate(laws[law_of[c]], kinematics, history[c]);
#include <variant>

#include "joints/bonded_bridge.hpp"
#include "joints/rock_joint_law.hpp"
#include "joints/settings.hpp"
#include "joints/sphere_laws.hpp"

namespace talus::joints {

using JointLaw = std::variant<LinearCoulomb, BartonBandis, ContinuouslyYielding, BandisCoulomb, BondedBridge,
                              LinearSpringDashpot, HertzMindlin>;

inline ContactResult evaluate(const JointLaw& law, const ContactKinematics& k, ContactHistory& h) {
  return std::visit([&](const auto& l) { return l.evaluate(k, h); }, law);
}
/// Current tangent stiffnesses [N/m] for the critical time step. For the sphere laws and
/// Barton-Bandis they depend on the overlap in `k` (Hertz: zero at zero overlap, so estimate the
/// step at an expected overlap).
inline ContactStiffness stiffness(const JointLaw& law, const ContactKinematics& k, const ContactHistory& h) {
  return std::visit([&](const auto& l) { return l.stiffness(k, h); }, law);
}
/// In-situ stress initialisation of a new contact: normal stress sigma_n [Pa] (compression > 0) and
/// shear traction tau [Pa] at the overlap in `k`. Returns false (history untouched) for the sphere
/// laws, which have no stress state.
bool set_initial_stress(const JointLaw& law, const ContactKinematics& k, double sigma_n, const Vec3& tau,
                        ContactHistory& h);

/// Joint stresses induced on a plane of unit normal n (from A to B) by an in-situ stress tensor S
/// [Pa] given tension-positive (continuum convention, compression < 0): the traction on B is -S n, so
///   sigma_n = -n.S.n  (compression positive, as the laws use)   tau = -(S n - (n.S n) n)
/// Feed both to set_initial_stress().
struct JointStress {
  double sigma_n = 0.0;     ///< [Pa], compression positive
  Vec3 tau = Vec3::Zero();  ///< shear traction on B [Pa], in the plane
};
inline JointStress joint_stress_from_tensor(const Mat3& stress, const Vec3& n) {
  const Vec3 t = stress * n;
  const double sn = n.dot(t);
  return {-sn, -(t - sn * n)};
}

/// The normal opening state of a sub-contact, for a flow model: its mechanical aperture is b = b0 - closure +
/// dilation, b0 the aperture at zero normal stress (docs/joints.md, "Opening of a joint").
struct JointOpening {
  /// The normal closure that carries the joint's normal stress [m]: u_n + u_shift (the normal stress is the law's
  /// function of it: linear, hyperbolic, ...); < 0 where the joint is open.
  double closure = 0.0;
  /// The part of the closure that shear dilation added [m] (0 for a law without dilation).
  double dilation = 0.0;
};
/// The opening of a sub-contact at overlap u_n [m] with history `h` under `law`: a law may define
/// `JointOpening opening(double overlap, const ContactHistory&) const`; every other law reports the record's
/// closure (overlap + normal_shift) and dilation.
JointOpening opening(const JointLaw& law, double overlap, const ContactHistory& h);

/// True for the laws whose stiffness is per unit area (they need ContactKinematics::area > 0).
bool uses_area(const JointLaw& law);

/// The rock-joint law selected by `s.model`, with angles converted to radians. Throws InputError keyed
/// "joint.<key>" for a parameter out of range or inconsistent with another.
RockJointLaw make_rock_joint_law(const JointSettings& s);
inline JointLaw make_joint_law(const JointSettings& s) {
  return std::visit([](auto&& l) -> JointLaw { return l; }, make_rock_joint_law(s));
}
/// A bonded rock bridge that becomes the joint law of `s` once broken.
JointLaw make_bridge_law(const JointSettings& s);
/// The sphere law selected by `s.sphere_model`.
JointLaw make_sphere_law(const JointSettings& s);

/// Parameter structs from the settings (angles in radians); no validation (the constructors validate).
LinearCoulomb::Params coulomb_params(const JointSettings& s);
BartonBandis::Params barton_bandis_params(const JointSettings& s);
ContinuouslyYielding::Params continuously_yielding_params(const JointSettings& s);
BandisCoulomb::Params bandis_coulomb_params(const JointSettings& s);
BondedBridge::Params bridge_params(const JointSettings& s);

}  // namespace talus::joints
