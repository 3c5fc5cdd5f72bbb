#pragma once
/// Rotation of a rigid body over one step with its angular momentum held fixed in the world frame
/// (the "drift" of a kick-drift leapfrog).
///
/// Splitting of the free rigid body (Dullweber, Leimkuhler & McLachlan 1997, J. Chem. Phys. 107:5840;
/// the same "NO_SQUISH" splitting as Miller et al. 2002): the kinetic energy
///   T = pi_1^2/(2 I_1) + pi_2^2/(2 I_2) + pi_3^2/(2 I_3)
/// (pi = body-frame angular momentum, I = principal moments) is split into its three terms, each of which
/// is integrated exactly as a rotation about one principal axis. The symmetric sequence
///   R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2)
/// is second order, symplectic and time reversible: the world angular momentum is conserved to round-off
/// and the energy error stays bounded (O(h^2), no drift).
#include <cmath>

#include "core/small_angle.hpp"
#include "core/types.hpp"

namespace talus::engine {

/// Rotates orientation `q` (principal body frame -> world) over `h` seconds at constant world angular
/// momentum `angular_momentum` [kg m^2/s], for principal moments `inertia` [kg m^2]. `q` is renormalised.
inline void rotate_free_body(Quat& q, const Vec3& angular_momentum, const Vec3& inertia, double h) {
  Vec3 pi = q.conjugate() * angular_momentum;  // body-frame angular momentum
  auto sub_rotation = [&](int k, double t) {
    const double theta = t * pi[k] / inertia[k];
    if (theta == 0.0) return;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    double c, s, c_half, s_half;
    small_angle_cos_sin(theta, c, s);
    small_angle_cos_sin(0.5 * theta, c_half, s_half);
    // The body turns by +theta about axis k, so a world-fixed vector seen from the body turns by -theta.
    const double pa = pi[a], pb = pi[b];
    pi[a] = c * pa + s * pb;
    pi[b] = -s * pa + c * pb;
    Quat dq(c_half, 0.0, 0.0, 0.0);
    dq.vec()[k] = s_half;
    q = q * dq;
  };
  sub_rotation(0, 0.5 * h);
  sub_rotation(1, 0.5 * h);
  sub_rotation(2, h);
  sub_rotation(1, 0.5 * h);
  sub_rotation(0, 0.5 * h);
  q.normalize();
}

/// Rotates `q` by the constant world angular velocity `omega` [rad/s] over `h` seconds (prescribed motion).
inline void rotate_prescribed(Quat& q, const Vec3& omega, double h) {
  const double angle = omega.norm() * h;
  if (angle == 0.0) return;
  q = Quat(Eigen::AngleAxisd(angle, omega.normalized())) * q;
  q.normalize();
}

/// World angular velocity [rad/s] from world angular momentum, orientation and principal moments.
inline Vec3 angular_velocity_of(const Quat& q, const Vec3& angular_momentum, const Vec3& inertia) {
  const Vec3 pi = q.conjugate() * angular_momentum;
  return q * Vec3(pi.x() / inertia.x(), pi.y() / inertia.y(), pi.z() / inertia.z());
}

}  // namespace talus::engine
