#pragma once
/// Viscous contact damping: a dashpot of zeta x critical damping of a sub-contact's spring, c = 2 zeta
/// sqrt(k m_ab) (k the law's tangent stiffness [N/m], m_ab the reduced mass), on the normal and the shear
/// relative velocity (docs/engine.md, "Contact damping"). The engine adds it to the law's force while the
/// contact is closed.
#include <cmath>

#include "core/types.hpp"
#include "joints/contact_state.hpp"

namespace talus::joints {

struct DashpotForce {
  Vec3 force = Vec3::Zero();  ///< on B [N]
  double dissipated = 0.0;    ///< this step, c v^2 dt summed over both directions [J]
};

/// The dashpot of fraction `zeta` of critical damping for tangent stiffnesses `k`, reduced mass `mass` [kg],
/// normal `n` (from A to B), relative velocity of B `v_rel` [m/s], closing velocity -v_rel.n [m/s] and step `dt`
/// [s]. `shear` false: no shear dashpot (a slipping contact, whose shear force is the Coulomb limit, and a new one,
/// which has no shear increment yet and cannot tell whether it slips).
inline DashpotForce contact_dashpot(const ContactStiffness& k, double mass, double zeta, const Vec3& n,
                                    const Vec3& v_rel, double closing_velocity, bool shear, double dt) {
  const double cn = 2.0 * zeta * std::sqrt(k.normal * mass);
  const double cs = 2.0 * zeta * std::sqrt(k.shear * mass);
  const Vec3 vt = shear ? Vec3(v_rel - n * v_rel.dot(n)) : Vec3::Zero();
  return {cn * closing_velocity * n - cs * vt, (cn * closing_velocity * closing_velocity + cs * vt.squaredNorm()) * dt};
}

}  // namespace talus::joints
