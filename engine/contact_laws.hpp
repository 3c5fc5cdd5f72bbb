#pragma once
/// The joint laws of a ContactModel and what the engine reads of them: the law table (the [joint] law, then per
/// fracture its joint law and its bridge law), each law's traits (joints::LawTraits), the law of a sub-contact
/// from its features, and the largest stiffness per area (the critical time step).
#include <cstdint>
#include <vector>

#include "engine/contact_settings.hpp"
#include "engine/world.hpp"
#include "joints/joint_law.hpp"
#include "joints/law_traits.hpp"

namespace talus::engine {

/// A sub-contact of area 0 under a law that scales with the area carries nothing: the law pass skips its law and
/// the gather its force. One definition for both, so that they cannot disagree.
inline bool is_inert(double area, std::uint8_t law_uses_area) { return area == 0.0 && law_uses_area != 0; }

class ContactLaws {
 public:
  /// Builds the laws of `settings` for the faces of the blocks of `world`. Throws InputError for invalid law
  /// parameters.
  ContactLaws(const World& world, const ContactModelSettings& settings);

  /// The law (index into laws()) of a sub-contact between a and b with feature id `feature`: the law of the
  /// fracture of a's face, else of b's face, else the [joint] law (index 0).
  int law_of(BodyId a, BodyId b, std::uint64_t feature) const;
  const std::vector<joints::JointLaw>& laws() const { return laws_; }
  /// Per law: joints::LawTraits::uses_area; an area law that never carries tension; has a vector kernel.
  const std::uint8_t* uses_area() const { return uses_area_.data(); }
  const std::uint8_t* tension_free() const { return tension_free_.data(); }
  const std::uint8_t* vector_kernel() const { return vector_kernel_.data(); }
  bool inert(double area, int law) const { return is_inert(area, uses_area_[static_cast<std::size_t>(law)]); }
  /// The LinearCoulomb parameters of the table, as its vector kernel reads them.
  joints::LinearCoulombLaws coulomb() const { return coulomb_.view(); }
  /// Largest stiffness per area of the laws [Pa/m].
  double stiffness_scale() const { return stiffness_scale_; }

  /// Interaction range [m] that keeps a contact with tensile strength detected until it fails in tension (the
  /// laws of `settings` on the faces of `world`; see the definition).
  static double tension_range(const World& world, const ContactModelSettings& settings);

  /// Replaces the laws by those of `joint` and `fracture_joint` (as ContactModelSettings); the face laws and the
  /// stiffness scale stay. Throws InputError unless each new law matches the old one in kind, stiffness per area
  /// and tension (ContactModel::replace_laws).
  void replace(const joints::JointSettings& joint, const std::vector<joints::JointSettings>& fracture_joint);

 private:
  std::vector<joints::JointLaw> laws_;  // [0] = [joint], then per fracture: joint law, bridge law
  std::vector<std::uint8_t> uses_area_, tension_free_, vector_kernel_;
  joints::LinearCoulombTable coulomb_{{}};
  std::vector<std::vector<int>> face_law_;  // per block, per face: index into laws_
  double stiffness_scale_ = 0.0;
};

}  // namespace talus::engine
