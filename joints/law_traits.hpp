#pragma once
/// What the engine needs to know of a joint law without its formulas: whether it scales with the area, whether
/// it can carry tension, whether it has a vector kernel, and that kernel's parameter table. The engine keeps
/// one entry per law of its table and decides from these alone how to step a sub-contact (docs/joints.md,
/// "Adding a joint law").
#include <cstdint>
#include <vector>

#include "joints/joint_law.hpp"
#include "joints/linear_coulomb_lanes.hpp"

namespace talus::joints {

struct LawTraits {
  /// Stiffness per unit area (ContactKinematics::area): a sub-contact of area 0 carries nothing (inert).
  bool uses_area = true;
  /// False for a law that carries no tension in any state: an inert pair of it may be kept while it separates
  /// (the engine's approach rule).
  bool carries_tension = true;
  /// The law has a vector kernel (joints/<law>_lanes.hpp) that the engine runs for kept sub-contacts.
  bool vector_kernel = false;
};

/// The traits of `law`.
LawTraits traits(const JointLaw& law);

/// The parameters of the LinearCoulomb laws of a law table, by law index, as LinearCoulombLanes reads them
/// (entries of other laws are 0).
class LinearCoulombTable {
 public:
  explicit LinearCoulombTable(const std::vector<JointLaw>& laws);
  /// The arrays as the kernel reads them (valid while the table lives and is not moved).
  LinearCoulombLaws view() const;

 private:
  std::vector<double> kn_, ks_, tan_phi_, tan_phi_residual_, cohesion_, cohesion_residual_, tensile_, tensile_residual_,
      dilates_;
};

}  // namespace talus::joints
