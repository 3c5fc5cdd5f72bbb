#pragma once
/// Boundary conditions of the blocks of a cut model: each face of the intact volume is free, fixed,
/// roller or loaded ([boundary_conditions], docs/cases/engine.md), then blocks chosen by id or region are
/// fixed or freed. The result says, per block, whether it is fixed, which faces hold it as a roller, and
/// which rule decided, and per rule how many faces and blocks it took.
#include <cstdint>
#include <string>
#include <vector>

#include "blocks/model.hpp"
#include "blocks/settings.hpp"
#include "engine/settings.hpp"

namespace talus::engine {

struct BlockConditions {
  std::vector<std::uint8_t> fixed;                ///< per block
  std::vector<std::vector<Vec3>> roller_normals;  ///< per block: outward unit normals of its roller faces
  /// Per block: the rule that fixed it ("boundary_conditions.base = \"fixed\" (default)"), else "".
  std::vector<std::string> fixed_by;
  /// Per block and face: the face of the intact volume it lies on (-1: a fracture or construction face).
  std::vector<std::vector<int>> surface_of_face;
  struct RuleCount {
    std::string rule;    ///< "base", "west", ..., or "blocks[k]"
    std::string action;  ///< "fixed", "roller", "free", "loaded", or for a block rule "fix" / "free"
    int faces = 0;       ///< block faces on the surface (face rules)
    int blocks = 0;      ///< blocks whose condition the rule set (fixed by it, held as rollers by it, freed)
  };
  std::vector<RuleCount> rules;  ///< the face rules that have faces, in surface order, then the block rules
  int count_fixed() const;
  int count_rollers() const;
};

/// Applies `bc` to the blocks of `model`, cut from `domain`. Throws InputError naming the block rule's key
/// when an id does not exist.
BlockConditions assign_boundary_conditions(const blocks::Model& model, const blocks::DomainSettings& domain,
                                           const BoundaryConditionSettings& bc);

/// The block rules of `bc` applied to `fixed` (one flag per block, e.g. the [[block]]s' own): the same
/// report without face rules.
BlockConditions assign_block_rules(std::vector<std::uint8_t> fixed, const std::vector<Vec3>& centroids,
                                   const BoundaryConditionSettings& bc);

/// How a rule reads in messages: `boundary_conditions.base = "fixed" (default)` or `... (set in the case)`.
std::string describe_face_rule(const BoundaryConditionSettings& bc, blocks::DomainSurface s);

}  // namespace talus::engine
