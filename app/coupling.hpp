#pragma once
/// The mechanics side of the fracture-flow coupling (docs/flow.md, "Coupling"): the joint state of every face pair
/// of a cut model read from the contact model of a World, the joint pressures put back on the block faces, and the
/// World of a boundary stress study (the box in three frictionless platens, stresses on its other faces).
///
///   const flow::FaceMap map = flow::build_face_map(model, network, disc);
///   app::JointStates joints(model, map, kase);
///   std::vector<flow::PairState> s = joints.read(world);           // after a relaxation
///   world.set_boundary_loads(joints.with_pressure(stress_loads, pair_pressure));
#include <array>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "engine/world.hpp"
#include "flow/coupling.hpp"
#include "io/case.hpp"
#include "joints/joint_law.hpp"

namespace talus::app {

/// Reads face-pair states from the contact model of a World whose first bodies are the blocks of `model`, in
/// order (engine::build_world, build_study_world).
class JointStates {
 public:
  JointStates(const blocks::Model& model, const flow::FaceMap& map, const io::Case& c);

  /// The state of every pair of the map (flow::pair_state of its sub-contacts; an open joint from the opening of
  /// its faces on the blocks). Throws std::logic_error if `world` has no contact model.
  std::vector<flow::PairState> read(const engine::World& world) const;

  /// `loads` followed by the joint pressure loads of the pairs: pressure p on a pair pushes its two faces apart
  /// with p x open area, so each block face on a fracture gets the pressure sum_pairs p open_area / face area
  /// (uniform over the face: the force is exact, its point of action is the face's centroid). `pair_pressure` per
  /// map.pairs entry [Pa].
  std::vector<engine::BoundaryFaceLoad> with_pressure(std::vector<engine::BoundaryFaceLoad> loads,
                                                      std::span<const double> pair_pressure) const;

  /// Face pairs whose blocks are named in no sub-contact (open joints) in the last read().
  int open_pairs() const { return open_pairs_; }

 private:
  /// The law the contact model gives a sub-contact (engine::ContactModelSettings::fracture_joint: the fracture
  /// of its feature's face on a, else on b; the bridge law where that face is partly rock bridge; else [joint]).
  int law_of(const engine::World& world, BodyId a, BodyId b, std::uint64_t feature) const;

  const blocks::Model& model_;
  const flow::FaceMap& map_;
  std::vector<joints::JointLaw> laws_;  ///< [0] = [joint], then per fracture its joint law and bridge law
  std::optional<Mat3> initial_stress_;  ///< [mechanics] initial_stress [Pa], tension positive
  std::unordered_map<std::uint64_t, int> pair_of_blocks_;  ///< (min block, max block) -> pair index
  mutable int open_pairs_ = 0;
};

/// The World of a stress study on `model`: every block free, and three fixed platens against the x-, y- and z-
/// faces of the box whose contact with the blocks is frictionless (rollers: normal motion held, sliding free);
/// the stresses go on the x+, y+ and z+ faces (stress_faces, stress_loads). Installs the contact model with the case's contact
/// settings plus the platen law (normal stiffness `platen_stiffness`, or the joints' largest if 0).
engine::World build_study_world(const blocks::Model& model, const io::Case& c);

/// The block faces on the x+, y+ and z+ faces of the box, as pressure loads of 1 Pa: selected once, in the
/// configuration the study starts from (a face that moved is not picked again). Throws InputError if a face of
/// the box has no block face on it.
using StressFaces = std::array<std::vector<engine::BoundaryFaceLoad>, 3>;
StressFaces stress_faces(const engine::World& world, const blocks::Model& model, const io::Case& c);

/// The loads of the boundary stress state sigma [Pa] (compression positive, along x, y, z) on those faces.
std::vector<engine::BoundaryFaceLoad> stress_loads(const StressFaces& faces, const Vec3& sigma);

}  // namespace talus::app
