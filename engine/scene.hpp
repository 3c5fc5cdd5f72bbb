#pragma once
/// Building a World from a case: explicit [[block]]s (box, prism, convex polyhedron) or a cut model.
#include <vector>

#include "blocks/model.hpp"
#include "blocks/polyhedron.hpp"
#include "engine/boundary_conditions.hpp"
#include "engine/settings.hpp"
#include "engine/world.hpp"

namespace talus::engine {

/// Rotation of a [[block]]: about x by r.x, then about y by r.y, then about z by r.z (fixed axes) [deg].
Mat3 rotation_xyz_deg(const Vec3& r);

/// The shape of one [[block]] in world coordinates: built in its own frame, moved so that its centroid is
/// at the origin, rotated by `rotation`, then translated to `position`. Throws InputError naming
/// `block[index]` and the offending key.
blocks::Polyhedron block_shape(const BlockSettings& b, int index);

/// World of the explicit blocks. Densities: the block's own, else [rock].
World build_world(const std::vector<BlockSettings>& blocks, const RockSettings& rock, const Vec3& gravity);

/// The load of entry `b` on face `face` of block `body`.
BoundaryFaceLoad face_load(const BoundarySettings& b, BodyId body, int face);

/// The faces that the [[boundary]] entries load, in the world's current configuration: for each entry,
/// every face whose vertices all lie within `tolerance` of the plane and whose outward normal is within
/// 1 degree of the entry's normal. Throws InputError (at the entry's file, line and key) when an entry's
/// plane selects no face.
std::vector<BoundaryFaceLoad> select_boundary_faces(const World& world,
                                                    const std::vector<BoundarySettings>& boundaries);

/// World of a cut model, density of [rock], each block fixed, held by rollers or free as `conditions` say
/// (engine::assign_boundary_conditions).
World build_world(const blocks::Model& model, const RockSettings& rock, const Vec3& gravity,
                  const BlockConditions& conditions);

}  // namespace talus::engine
