#pragma once
/// The settings of a ContactModel (engine/contacts.hpp): detection, joint laws, contact damping and the
/// incremental geometry update. Plain data; ContactModel validates them.
#include <optional>
#include <vector>

#include "contact/settings.hpp"
#include "core/types.hpp"
#include "joints/settings.hpp"

namespace talus::engine {

struct ContactModelSettings {
  contact::ContactSettings detection;  ///< interaction ranges are raised to 2 x geometry_update_distance
  /// The joint law of every contact ([joint]); point-like sub-contacts (area weight 0) get the equivalent
  /// area joints::point_contact_area(V_a, V_b, joint.point_contact_area_fraction).
  joints::JointSettings joint;
  double contact_damping = 0.0;           ///< zeta, fraction of critical damping [-], in [0, 1]
  double geometry_update_distance = 0.0;  ///< see engine/contacts.hpp [m]; 0 = narrow phase every step
  /// A kept pair is re-detected once 2 drift > normal margin + this x (r_a + r_b) [-]. The slack keeps
  /// rounding drift of blocks at rest from re-detecting every exact tie (margin 0) every step; a larger one
  /// re-detects the ties of a settling cut mass less often, at the price of up to this x (r_a + r_b) of
  /// relative motion along a frozen normal (docs/engine.md, "Normal-margin tolerance").
  double normal_margin_tolerance = 1e-7;
  /// Joint settings per fracture (index = FractureId): [joint] with the fracture's joint-set overrides.
  /// A sub-contact whose feature on a (else on b) is a face of fracture f follows
  /// joints::make_joint_law(fracture_joint[f]), or joints::make_bridge_law(fracture_joint[f]) when that
  /// face's fracture_fraction < 1 (rock bridge). Every other sub-contact follows `joint`.
  std::vector<joints::JointSettings> fracture_joint;
  /// In-situ stress tensor [Pa], tension positive (compression < 0). When set, every sub-contact that
  /// exists at the first force evaluation starts with the joint stresses this tensor induces on its plane
  /// (joints::joint_stress_from_tensor, joints::set_initial_stress), instead of an unloaded spring.
  std::optional<Mat3> initial_stress;
  /// Storage layout of the incremental path (geometry_update_distance > 0): the approach rule's pairs stored
  /// after all others (true), or the list in key order (false). The results do not depend on it; split, the law
  /// pass of a freshly cut 22^3 mass took 9.9 instead of 14.3 ms per step (docs/engine.md, "Split layout").
  bool split_layout = true;
};

}  // namespace talus::engine
