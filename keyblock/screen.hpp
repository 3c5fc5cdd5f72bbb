#pragma once
/// Finite-block screen of a cut model: the blocks exposed on a free surface, each decided with its
/// actual neighbours (removable or keyed, mode, factor of safety by limit equilibrium on its actual
/// faces), and the list of blocks the mechanics should check dynamically. See docs/keyblock.md.
#include <span>
#include <vector>

#include "blocks/model.hpp"
#include "keyblock/block_theory.hpp"

namespace talus::keyblock {

struct ScreenSettings {
  /// A removable block that moves (falling, lifting, sliding) with FS below this needs a dynamic check [-].
  double fs_threshold = 1.5;
  /// Outward unit normals of the model's outer (Domain) faces that are free surfaces: the slope face,
  /// the ground surface. Excavation faces are always free.
  std::vector<Vec3> free_normals;
  /// A Domain face is on a free surface when its outward normal is within this angle of one of
  /// `free_normals` [deg].
  double normal_tolerance_deg = 0.01;
};

struct ScreenedBlock {
  int block = -1;         ///< index into Model::blocks
  double volume = 0.0;    ///< [m^3]
  double weight = 0.0;    ///< [N]
  int free_faces = 0;     ///< faces on a free surface (excavation, free domain face, fracture face with no neighbour)
  int contact_faces = 0;  ///< faces bearing on a neighbour or on the model boundary
  /// Some translation moves it away from or along every contact face (Goodman & Shi: a finite block is
  /// removable iff its joint pyramid is not {0}); a keyed block is held in place by its neighbours.
  bool removable = false;
  Equilibrium equilibrium;  ///< mode NotRemovable when keyed
  bool needs_dynamic_check = false;
};

struct Screen {
  std::vector<ScreenedBlock> exposed;  ///< every block with a free face, in block order
  std::vector<int> dynamic_check;      ///< indices (into Model::blocks) of blocks that need a dynamic check
};

/// Screens `model`. `set_strength[k]` is the strength of joint set k (faces of fractures with
/// Fracture::joint_set = k); `default_strength` serves fractures of no set. Contacts on the model
/// boundary or on bonded (construction) faces hold the block kinematically but add no strength.
/// Loads: weight, seismic, bolts (applied to every exposed block) and water (WaterTable, or
/// FacePressure by joint set); the TensionCrack model has no crack here and gives no water.
Screen screen_blocks(const blocks::Model& model, std::span<const JointPlane> set_strength,
                     const JointPlane& default_strength, const Loads& loads, const ScreenSettings& settings);

}  // namespace talus::keyblock
