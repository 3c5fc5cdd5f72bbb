#pragma once
/// Contact shapes in body-local coordinates, their pose, and their world-space (posed) copies.
///
/// A body's reference point is its centroid; local coordinates are measured from it. A shape is posed
/// once per step (O(vertices)), and the narrow phase then works on the posed copies of both bodies.
#include <memory>
#include <variant>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "core/types.hpp"

namespace talus::contact {

/// Rigid placement of a body: world x = position + orientation * x_local.
struct Pose {
  Vec3 position = Vec3::Zero();         ///< world position of the body's reference point (centroid) [m]
  Quat orientation = Quat::Identity();  ///< unit quaternion, local -> world
  Vec3 apply(const Vec3& local) const { return position + orientation * local; }
};

/// One edge of a convex polyhedron. Seen from outside, face `left` traverses the edge from v0 to v1
/// in its counter-clockwise loop and face `right` from v1 to v0.
struct Edge {
  int v0 = -1, v1 = -1;
  int left = -1, right = -1;
};

/// Topology shared by a polyhedron and all its posed copies (never changes while the body moves).
struct PolyhedronTopology {
  std::vector<int> face_begin;   ///< CSR offsets into face_vertex / face_edge, size faces+1
  std::vector<int> face_vertex;  ///< loop vertex indices, counter-clockwise seen from outside
  std::vector<int> face_edge;    ///< face_edge[k]: edge from face_vertex[k] to the next loop vertex
  std::vector<Edge> edges;
  std::vector<int> vertex_begin;  ///< CSR offsets into vertex_edge, size vertices+1
  std::vector<int> vertex_edge;   ///< edges incident to each vertex
  int face_count() const { return int(face_begin.size()) - 1; }
  int loop_size(int f) const { return face_begin[f + 1] - face_begin[f]; }
};

/// Convex polyhedron with precomputed edges and face adjacency. In a local shape coordinates are
/// relative to the body's reference point; in a posed shape they are world coordinates.
struct ConvexPolyhedron {
  std::shared_ptr<const PolyhedronTopology> topology;
  std::vector<Vec3> vertices;        ///< [m]
  std::vector<Vec3> face_normals;    ///< outward unit normals [-]
  std::vector<double> face_offsets;  ///< n.x = offset on each face [m]
  Vec3 center = Vec3::Zero();        ///< reference point (origin of local coordinates; world centroid when posed) [m]
  double radius = 0.0;               ///< bounding-sphere radius about `center` [m]
  double min_width = 0.0;            ///< smallest width over the face normals (thickness of a sliver) [m]
  /// Every vertex, normal and offset and the radius are finite, and the arrays agree in size: set by
  /// from_block() and pose_into() (so that the narrow phase checks a shape once per pose, not once per
  /// pair); call update_finite() after editing the members by hand.
  bool finite = false;

  /// Builds the shape from a block; local coordinates are x - reference_point.
  /// Throws InputError when the block has no faces or an edge is not shared by exactly two faces.
  static ConvexPolyhedron from_block(const blocks::Polyhedron& block, const Vec3& reference_point);
  /// World-space copy at `pose` (shares the topology).
  ConvexPolyhedron posed(const Pose& pose) const;
  /// Same as posed(), into `out`, reusing its storage (no allocation once sized; for the per-step loop).
  void pose_into(const Pose& pose, ConvexPolyhedron& out) const;
  /// Recomputes `finite` from the members.
  void update_finite();
  /// Tight axis-aligned box of the vertices [m].
  blocks::Aabb bounds() const;
};

/// Sphere centred at the body's reference point.
struct Sphere {
  double radius = 0.0;         ///< [m]
  Vec3 center = Vec3::Zero();  ///< zero in a local shape; world centre when posed [m]
};

/// Infinite half-space (a fixed wall): the solid is {x : normal.x <= offset}; `normal` points out of the
/// wall into the free space.
struct HalfSpace {
  Vec3 normal = Vec3::UnitZ();  ///< unit outward normal [-]
  double offset = 0.0;          ///< [m]
};

/// A contact shape: the index of the alternative selects the narrow-phase routine (dispatch table).
using Shape = std::variant<ConvexPolyhedron, Sphere, HalfSpace>;

enum class ShapeKind : int { Polyhedron = 0, Sphere = 1, HalfSpace = 2 };
inline ShapeKind kind_of(const Shape& s) { return ShapeKind(s.index()); }

/// World-space copy of a local shape at `pose`.
Shape posed(const Shape& local, const Pose& pose);
/// Axis-aligned bounds of a posed shape [m]; a half-space is unbounded (infinite) except along the
/// axis of an axis-aligned normal.
blocks::Aabb bounds(const Shape& world);

}  // namespace talus::contact
