#pragma once
/// What every joint law reads and writes for one sub-contact in one step: the kinematics the engine
/// measured (ContactKinematics), the per-contact history the law keeps between steps (ContactHistory,
/// joints/contact_history.hpp: a fixed-size trivially copyable record held by the engine in one contiguous
/// array) and the forces, energies and events the law returns (ContactResult).
///
/// Sign conventions (all laws):
///  - `normal` is the unit contact normal pointing from body A to body B.
///  - `overlap` u_n > 0 means closing (interpenetration / joint closure), u_n < 0 opening.
///  - `shear_increment` du_s is the displacement of B relative to A at the contact point during the
///    step, in the contact plane (any normal component is removed by the law).
///  - The result is the force ON BODY B: F = normal_force * normal + shear_force; body A receives -F.
///    normal_force > 0 is compressive. The incremental shear update is f_s = f_s,old - k_s du_s.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "core/small_angle.hpp"
#include "core/types.hpp"
#include "joints/contact_history.hpp"

namespace talus::joints {

/// Kinematics of one sub-contact for one step, measured by the engine.
struct ContactKinematics {
  Vec3 normal = Vec3::UnitZ();      ///< unit normal at the end of this step, from A to B [-]
  Vec3 normal_old = Vec3::UnitZ();  ///< unit normal at the end of the previous step [-]
  /// Spin of the contact plane about `normal` since the last step [rad] (e.g. dt n.(w_A + w_B)/2).
  double twist = 0.0;
  double overlap = 0.0;                 ///< normal displacement u_n, positive closing [m]
  Vec3 shear_increment = Vec3::Zero();  ///< du_s of B relative to A in the contact plane [m]
  /// Area the sub-contact represents [m^2]; for point contacts the equivalent area of
  /// point_contact_area(). Unused by the sphere laws (their stiffness is in N/m).
  double area = 0.0;
  double dt = 0.0;                ///< time step [s] (viscous damping of the sphere laws)
  double closing_velocity = 0.0;  ///< d(u_n)/dt, positive closing [m/s] (sphere-law damping)
  double effective_mass = 0.0;    ///< m_A m_B / (m_A + m_B) [kg] (sphere-law damping)
  /// r_A r_B / (r_A + r_B) [m], or r for a sphere on a wall (sphere laws only).
  double effective_radius = 0.0;
};

/// Output of one law evaluation.
struct ContactResult {
  double normal_force = 0.0;        ///< F_n on body B along `normal`, positive compressive [N]
  Vec3 shear_force = Vec3::Zero();  ///< shear force on body B, in the contact plane [N]
  double elastic_energy = 0.0;      ///< elastic energy stored in the contact after the step [J]
  /// Energy dissipated this step by plasticity [J] (>= 0): frictional slip plus the elastic energy
  /// released by a strength drop (peak to residual, bridge breaking, tension cut-off), so that the work
  /// done on the contact equals the change of elastic energy plus this.
  double slip_dissipation = 0.0;
  double damping_dissipation = 0.0;  ///< energy dissipated this step by contact dashpots [J] (>= 0)
  std::uint8_t events = 0;           ///< ContactEvent bits
};

/// Current tangent stiffnesses of a contact [N/m], for the engine's critical time-step estimate.
struct ContactStiffness {
  double normal = 0.0;  ///< dF_n/du_n [N/m]
  double shear = 0.0;   ///< dF_s/du_s [N/m]
};

inline Vec3 to_vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
inline std::array<double, 3> to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

/// The rotation of the contact plane over one step: the smallest rotation taking `n_old` to `n_new`
/// (Rodrigues' formula with sin/cos taken from the cross/dot product, so no trigonometry), then a spin
/// `twist` [rad] about `n_new`. Applied to a vector in the old plane it gives a vector of the same
/// length in the new plane; the normal component left by round-off is projected out. For a flipped
/// normal (n_old . n_new <= -1 + 1e-12, no unique rotation) the vector is projected onto the new plane
/// and its length restored instead.
class PlaneRotation {
 public:
  PlaneRotation(const Vec3& n_old, const Vec3& n_new, double twist) : n_(n_new), same_normal_(n_old == n_new) {
    // An unchanged normal (between detections, the common case) needs no Rodrigues terms; it is never
    // flipped (n.n >= 0).
    if (!same_normal_) {
      axis_ = n_old.cross(n_new);
      c_ = n_old.dot(n_new);
      flipped_ = c_ <= -1.0 + 1e-12;
      inv_ = flipped_ ? 0.0 : 1.0 / (1.0 + c_);
    }
    // std::cos and std::sin of the twist were a quarter of a relaxation step; a step's twist is small.
    if (twist != 0.0) small_angle_cos_sin(twist, cos_t_, sin_t_);
  }
  // Always inlined: called out of line, the vector goes through memory in two 8-byte stores and one
  // 16-byte load (a store-forwarding stall per call, a seventh of a relaxation step). Inlining changes no
  // result (no FMA contraction in the build).
  [[gnu::always_inline]] Vec3 operator()(const Vec3& v) const {
    // Between detections the normal is unchanged (n_old == n_new, Rodrigues is the identity): only the twist.
    Vec3 r = (flipped_ || same_normal_) ? v : Vec3(c_ * v + axis_.cross(v) + axis_ * (axis_.dot(v) * inv_));
    if (sin_t_ != 0.0 || cos_t_ != 1.0) r = cos_t_ * r + sin_t_ * n_.cross(r);
    r -= n_ * n_.dot(r);
    if (flipped_) {
      const double len = v.norm(), rl = r.norm();
      r = rl > 0.0 ? Vec3(r * (len / rl)) : Vec3::Zero();
    }
    return r;
  }
  [[gnu::always_inline]] std::array<double, 3> operator()(const std::array<double, 3>& a) const {
    if (a[0] == 0.0 && a[1] == 0.0 && a[2] == 0.0) return a;
    const Vec3 r = (*this)(Vec3(a[0], a[1], a[2]));
    return {r.x(), r.y(), r.z()};
  }

 private:
  Vec3 n_, axis_ = Vec3::Zero();  // |axis_| = sin(theta)
  double c_ = 1.0, inv_ = 0.0, cos_t_ = 1.0, sin_t_ = 0.0;
  bool same_normal_, flipped_ = false;
};

/// Rotates one vector with the contact plane (see PlaneRotation).
inline Vec3 rotate_with_plane(const Vec3& v, const Vec3& n_old, const Vec3& n_new, double twist) {
  return PlaneRotation(n_old, n_new, twist)(v);
}

/// Rotates the stored vectors of `h` (shear, shear_displacement, last_direction) with the contact plane.
inline void rotate_history(ContactHistory& h, const ContactKinematics& k) {
  if (k.normal_old == k.normal && k.twist == 0.0) return;
  const PlaneRotation rot(k.normal_old, k.normal, k.twist);
  h.shear = rot(h.shear);
  h.shear_displacement = rot(h.shear_displacement);
  h.last_direction = rot(h.last_direction);
}

/// Energy dissipated per unit area [J/m^2] (per unit of "area" for the sphere laws, whose stiffness is
/// in N/m) when an elastic trial shear |tau_trial| = a is returned radially to the strength `cap`:
/// sliding at `cap` over the plastic slip s = min((a - onset)/k_s, |du|), which cannot exceed the
/// step's shear displacement, plus the elastic energy lost when the remaining excess a - k_s s drops
/// onto the cap at fixed displacement (a strength drop: lower normal stress, peak to residual).
/// `onset` is the strength at which sliding started: the cap itself, or the peak in a failure step.
/// Exact for sliding at a constant cap (cap s) and for a drop at rest ((a^2 - cap^2)/(2 k_s)).
inline double return_dissipation(double a, double cap, double onset, double du_len, double ks) {
  const double s = std::min(std::max(a - onset, 0.0) / ks, du_len);
  const double ad = std::max(a - ks * s, cap);
  return cap * s + 0.5 * (ad * ad - cap * cap) / ks;
}

/// The shear increment with any normal component removed [m].
inline Vec3 tangential_increment(const ContactKinematics& k) {
  return k.shear_increment - k.normal * k.normal.dot(k.shear_increment);
}

}  // namespace talus::joints
