#pragma once
/// The per-body arrays of a World that change during a run or that the run driver modifies (density scaling changes
/// inv_mass and inertia, mass scaling also gravity_mass; set_velocity the prescribed velocities): what a checkpoint restores of each block. One
/// declaration: the World steps these arrays, WorldState carries them, and io/checkpoint.cpp writes and reads
/// every member of fields(). Adding a per-body field that a restart needs: declare it here and list it in
/// fields() (the assertion below fails until it is listed), then size it in World::add_body.
#include <tuple>
#include <vector>

#include "core/fields.hpp"
#include "core/types.hpp"

namespace talus::engine {

struct BodyState {
  std::vector<Vec3> position, velocity, angular_momentum, omega;  ///< [m], [m/s], [kg m^2/s], [rad/s] (world frame)
  std::vector<Quat> orientation;                                  ///< principal frame -> world
  std::vector<Vec3> force, torque;                                ///< last step, before damping [N], [N m]
  std::vector<Vec3> contact_force, contact_torque;                ///< last step, from the Interactions [N], [N m]
  std::vector<double> contact_force_abs;                          ///< sum of the contact force magnitudes [N]
  std::vector<double> inv_mass;                                   ///< inertial; 0 for fixed blocks [1/kg]
  std::vector<double> gravity_mass;  ///< mass gravity acts on: the real mass times the added-mass factor [kg]
  std::vector<Vec3> inertia;         ///< principal moments (inertial) [kg m^2]
  std::vector<Vec3> applied_force, applied_torque;          ///< [N], [N m]
  std::vector<Vec3> prescribed_velocity, prescribed_omega;  ///< of fixed blocks [m/s], [rad/s]
  std::vector<Vec3> initial_position;                       ///< [m]
  std::vector<Quat> initial_orientation;

  /// Every member with its checkpoint name, in checkpoint order.
  static constexpr auto fields() {
    using B = BodyState;
    return std::tuple{field("position", &B::position),
                      field("velocity", &B::velocity),
                      field("angular_momentum", &B::angular_momentum),
                      field("omega", &B::omega),
                      field("orientation", &B::orientation),
                      field("force", &B::force),
                      field("torque", &B::torque),
                      field("contact_force", &B::contact_force),
                      field("contact_torque", &B::contact_torque),
                      field("contact_force_abs", &B::contact_force_abs),
                      field("inv_mass", &B::inv_mass),
                      field("gravity_mass", &B::gravity_mass),
                      field("inertia", &B::inertia),
                      field("applied_force", &B::applied_force),
                      field("applied_torque", &B::applied_torque),
                      field("prescribed_velocity", &B::prescribed_velocity),
                      field("prescribed_omega", &B::prescribed_omega),
                      field("initial_position", &B::initial_position),
                      field("initial_orientation", &B::initial_orientation)};
  }
};
static_assert(covers_struct<BodyState>(), "a member of BodyState is not in BodyState::fields(): list it there");

}  // namespace talus::engine
