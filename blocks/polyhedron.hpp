#pragma once
/// Convex polyhedral block: vertices, face loops and face planes kept consistent (outward normals).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace talus::blocks {

/// Oriented plane n.x = d with unit normal n. For a polyhedron face, n points out of the block.
struct Plane {
  Vec3 normal = Vec3::UnitZ();  ///< unit normal [-]
  double offset = 0.0;          ///< d in n.x = d [m]
  /// Signed distance of p from the plane, positive on the side n points to [m].
  double signed_distance(const Vec3& p) const { return normal.dot(p) - offset; }
};

/// Where a face came from: the outer boundary of the intact volume, an excavation, or a fracture.
/// Construction faces are cuts the mesher needs to keep blocks convex (a non-convex domain split into
/// convex parts, the extension of an excavation plane beyond the excavation): they are bonded rock,
/// fracture_fraction = 0, fracture = -1.
enum class FaceOrigin : std::int8_t { Domain = 0, Excavation = 1, Fracture = 2, Construction = 3 };

struct Face {
  std::vector<int> loop;  ///< vertex indices, counter-clockwise seen from outside the block
  Plane plane;            ///< outward plane of the face
  FaceOrigin origin = FaceOrigin::Domain;
  /// Fracture id (index into Model::fractures) that made this face, or -1 for Domain / Excavation faces.
  FractureId fracture = -1;
  /// Fraction of the face area that is real (open) fracture; the rest is bonded rock bridge [-].
  double fracture_fraction = 1.0;
  /// The face lies on a fracture that is partly bonded rock bridge (fracture_fraction < 1).
  bool on_rock_bridge() const { return fracture >= 0 && fracture_fraction < 1.0; }
};

struct Aabb {
  Vec3 min = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 max = Vec3::Constant(-std::numeric_limits<double>::infinity());
  void extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  bool overlaps(const Aabb& o) const {
    return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
  }
  Vec3 size() const { return max - min; }
};

/// Mass properties of a homogeneous polyhedron of unit density (multiply by density for mass).
struct MassProperties {
  double volume = 0.0;                     ///< [m^3]
  Vec3 centroid = Vec3::Zero();            ///< [m]
  Mat3 inertia = Mat3::Zero();             ///< second moment about the centroid, world axes, per unit density [m^5]
  Vec3 principal_moments = Vec3::Zero();   ///< eigenvalues of `inertia`, ascending [m^5]
  Mat3 principal_axes = Mat3::Identity();  ///< columns are the principal axes (right-handed)
};

class Polyhedron {
 public:
  Polyhedron() = default;
  Polyhedron(std::vector<Vec3> vertices, std::vector<Face> faces)
      : vertices_(std::move(vertices)), faces_(std::move(faces)) {}

  /// Axis-aligned box [lo, hi].
  static Polyhedron box(const Vec3& lo, const Vec3& hi);
  /// Convex hull of `points` (CGAL exact predicates); coplanar hull triangles are merged into one
  /// polygonal face when their planes agree within `tolerance` [m]. Throws InputError if the points are
  /// coplanar/collinear (no volume). Face attributes are Domain defaults.
  static Polyhedron from_points(const std::vector<Vec3>& points, double tolerance);
  /// Intersection of the half-spaces {x : n.x <= d} of `planes` (n need not be unit; it is normalised).
  /// Each face keeps (normalised) the input plane it lies on; redundant planes give no face. Throws InputError if the region is empty, flat or unbounded.
  static Polyhedron from_halfspaces(const std::vector<Plane>& planes, double tolerance);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<Face>& faces() const { return faces_; }
  std::vector<Face>& faces() { return faces_; }
  bool empty() const { return faces_.empty(); }

  Aabb bounds() const;
  /// Rigidly moved copy: x -> R x + t.
  Polyhedron transformed(const Mat3& rotation, const Vec3& translation) const;

  MassProperties mass_properties() const;
  /// Volume [m^3] (cheaper than mass_properties().volume).
  double volume() const;

  /// Area of face `f` [m^2] and its area centroid [m].
  double face_area(int f) const;
  Vec3 face_centroid(int f) const;
  /// Positions of the loop of face `f`, in order [m].
  std::vector<Vec3> face_polygon(int f) const;
  /// Length of the longest bounding-box side [m].
  double size() const { return empty() ? 0.0 : bounds().size().maxCoeff(); }
  /// Ratio of the largest to the smallest principal extent (square root of the ratio of the extreme
  /// eigenvalues of the volume covariance); 1 for a cube, ~w/t for a plate of width w and thickness t.
  double aspect_ratio() const;

  /// Empty string when valid; otherwise a precise message ("face 12 is not planar by 3e-6 m").
  /// `tolerance` is the geometric tolerance [m].
  std::string validate(double tolerance) const;

 private:
  std::vector<Vec3> vertices_;
  std::vector<Face> faces_;
};

/// The two parts of a polyhedron cut by a plane: `below` (signed distance <= 0) and `above`.
/// Either may be empty (the plane misses the block or only touches it within the tolerance).
/// When both exist, `below_cap` / `above_cap` are the indices of the new cut face in each
/// (outward normal +n in `below`, -n in `above`); the caller sets its origin, fracture and fraction.
struct SplitResult {
  Polyhedron below, above;
  int below_cap = -1, above_cap = -1;
  bool was_cut() const { return below_cap >= 0; }
};

/// Side of `p` relative to `plane` with tolerance `tolerance` [m]: -1 below, +1 above, 0 on
/// (|signed distance| <= tolerance). Where the floating-point distance is too close to the tolerance
/// band for its rounding error to be ruled out, the comparison is made in exact rational arithmetic
/// (CGAL::Exact_rational), so the answer is an exact function of the input coordinates.
int classify(const Vec3& p, const Plane& plane, double tolerance);

/// Cuts `poly` by `plane`. Vertices within `tolerance` of the plane are taken as on it, so a plane
/// through a vertex, edge or face gives no zero-thickness face and no duplicate vertex.
/// Intersection points are computed from the edge in a canonical vertex order so that blocks sharing
/// an edge get bit-identical new vertices; one within `tolerance` of a vertex already on the plane is
/// that vertex (no edge shorter than the tolerance), and a side that this leaves flat is no cut.
SplitResult split(const Polyhedron& poly, const Plane& plane, double tolerance);

}  // namespace talus::blocks
