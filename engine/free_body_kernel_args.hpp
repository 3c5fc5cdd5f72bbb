#pragma once
/// What the free-body kernels (engine/free_body_kernel.hpp) read and write, as plain pointers only: the kernels
/// are compiled in their own translation units with their instruction set enabled, and such a unit must not
/// emit any inline function of another header (engine/coulomb_kernel_args.hpp says why).
#include <cstdint>

namespace talus::engine::detail {

/// World::integrate's damping variant.
enum class FreeBodyDamping : std::int8_t { None = 0, Local = 1, Combined = 2 };

/// The World's per-body arrays; a 3-vector array holds 3 doubles per body, the orientations 4 (x, y, z, w).
struct FreeBodyArgs {
  const std::uint8_t* fixed;      ///< 1 for a fixed block (not stepped by the kernels)
  const double* mass;             ///< real mass [kg] (gravity)
  const double* inv_mass;         ///< inertial [1/kg]
  const double* inertia;          ///< principal moments (inertial) [kg m^2]
  const double* applied_force;    ///< [N]
  const double* boundary_force;   ///< [N]
  const double* applied_torque;   ///< [N m]
  const double* boundary_torque;  ///< [N m]
  const double* contact_force;    ///< [N]
  const double* contact_torque;   ///< [N m]
  double* position;               ///< [m], advanced
  double* velocity;               ///< [m/s], kicked
  double* angular_momentum;       ///< world frame [kg m^2/s], kicked
  double* orientation;            ///< principal frame -> world, rotated
  double* omega;                  ///< world frame [rad/s], at the new orientation
  double* force;                  ///< total before damping [N], written
  double* torque;                 ///< total before damping [N m], written
  double gravity[3];              ///< [m/s^2]
  double kick;                    ///< the kick's time step [s] (dt/2 at the first step)
  double dt;                      ///< [s]
  double alpha;                   ///< local damping coefficient [-]
  FreeBodyDamping damping;
};

/// A block's contributions to World::integrate's energy sums [J], in the order the scalar path adds them: rows of
/// a kernel's `energy` output (row r of lane l at energy[r * lanes + l]).
enum FreeBodyEnergyRow : int {
  kGravityWork,
  kAppliedForceWork,
  kDampingForceWork,
  kContactForceWork,
  kAppliedTorqueWork,
  kDampingTorqueWork,
  kContactTorqueWork,
  kKinetic,
  kFreeBodyEnergies  ///< the number of rows
};

/// The widest kernel's lanes.
inline constexpr int kFreeBodyMaxLanes = 8;

/// A kernel: steps the blocks first ... first + its lane width - 1 (all exist); returns the mask of the lanes it
/// completed (bit l for block first + l) and their energy contributions in `energy` (kFreeBodyEnergies x the
/// width, aligned to 64 bytes). A lane not completed (a fixed block, a sub-rotation of 1e-3 rad or more) has not
/// been written.
using FreeBodyKernel = unsigned (*)(const FreeBodyArgs& g, int first, double* energy);

/// The two widths, each defined in its own translation unit.
unsigned step_free_bodies_avx2(const FreeBodyArgs& g, int first, double* energy);
unsigned step_free_bodies_avx512(const FreeBodyArgs& g, int first, double* energy);

}  // namespace talus::engine::detail
