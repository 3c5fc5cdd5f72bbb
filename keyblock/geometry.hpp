#pragma once
/// Geometry used by block theory: polyhedral cones through the origin given by inequalities, convex
/// cells built by intersecting tagged half-spaces, and integrals of pressure fields over planar polygons.
#include <optional>
#include <span>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "core/types.hpp"

namespace talus::keyblock {

/// Angular tolerance of the cone tests [rad-ish: sine of an angle]. Directions closer than this to a
/// cone boundary count as on it. 1e-9 is far above the rounding of unit vectors (~1e-16) and far below
/// any angle a field measurement resolves (0.5 deg ~ 1e-2).
inline constexpr double kConeTolerance = 1e-9;

/// A direction strictly inside the cone {x : u_k . x >= 0 for all k}, if the cone has an interior.
/// Computed as the minimum-norm point p of conv{u_k / |u_k|}: when p != 0, u_k . p >= |p|^2 > 0 for
/// every k, and |p| is the largest margin min_k u_k . x over unit x (von Neumann's minimax). Returns the
/// unit direction and sets `margin` (0 when the cone has no interior).
std::optional<Vec3> interior_direction(std::span<const Vec3> u, double* margin = nullptr);

/// True when the cone {x : u_k . x >= 0 for all k} contains a non-zero direction (its closure within
/// kConeTolerance). Uses the extreme-ray candidates +-(u_i x u_j); a cone with a lineality space
/// (all u coplanar) or fewer than two independent constraints is never {0}.
bool cone_is_nonzero(std::span<const Vec3> u);

/// The extreme rays (unit vectors) of the pointed cone {x : u_k . x >= 0}. Empty if the cone is {0}
/// or not pointed.
std::vector<Vec3> extreme_rays(std::span<const Vec3> u);

/// A half-space {x : normal . x <= offset} with a tag the caller uses to recognise the faces it makes.
struct HalfSpace {
  Vec3 normal = Vec3::UnitZ();  ///< outward normal of the face it makes (need not be unit)
  double offset = 0.0;          ///< [m] (for unit normal)
  int tag = 0;
};

/// A convex polyhedron with, for each face, the tag of the half-space that made it.
struct ConvexCell {
  blocks::Polyhedron shape;
  std::vector<int> face_tag;  ///< same size as shape.faces()
};

/// Intersection of `halfspaces` (blocks::Polyhedron::from_halfspaces), each face tagged with the tag of
/// the half-space it lies on. Returns nullopt when the intersection is empty, flat (volume below tol^3)
/// or unbounded. `tol` is the geometric tolerance [m].
std::optional<ConvexCell> intersect_halfspaces(std::span<const HalfSpace> halfspaces, double tol);

/// Area of a planar polygon [m^2].
double polygon_area(const std::vector<Vec3>& poly);
/// Area centroid of a planar polygon [m].
Vec3 polygon_centroid(const std::vector<Vec3>& poly);
/// Part of a planar convex polygon where g . x + a >= 0.
std::vector<Vec3> clip_polygon_positive(const std::vector<Vec3>& poly, const Vec3& g, double a);

/// Pressure p(x) = min(cap, max(0, a + g . x)) [Pa]: a hydrostatic or linearly varying water pressure.
struct PressureField {
  double a = 0.0;                                        ///< [Pa]
  Vec3 g = Vec3::Zero();                                 ///< [Pa/m]
  double cap = std::numeric_limits<double>::infinity();  ///< [Pa]
};
/// Exact integral of the pressure field over a planar convex polygon [N].
double integrate_pressure(const std::vector<Vec3>& poly, const PressureField& p);

}  // namespace talus::keyblock
