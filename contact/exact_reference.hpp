#pragma once
/// Exact reference for tests: independent of the common-plane code.
///
/// * Normal and gap from the convex hull of the Minkowski difference D = B - A, computed by CGAL with
///   exact predicates (the hull's combinatorics are exact; distances are evaluated in double):
///   origin inside D -> overlap, depth = distance from the origin to the nearest facet plane, normal =
///   minus that facet's outward normal; origin outside -> gap = distance from the origin to D, normal = the
///   closest point's direction. Normal points from a to b.
/// * Overlap polytope A ∩ B by clipping A with every face plane of B in long double: its volume,
///   centroid, diameter, and area projected onto the plane perpendicular to the normal.
#include "contact/shape.hpp"
#include "core/types.hpp"

namespace talus::contact {

struct ExactResult {
  Vec3 normal = Vec3::UnitZ();           ///< from a to b [-]
  double gap = 0.0;                      ///< signed distance, negative = penetration depth [m]
  double overlap_volume = 0.0;           ///< [m^3]
  Vec3 overlap_centroid = Vec3::Zero();  ///< [m] (meaningful when overlap_volume > 0)
  double overlap_diameter = 0.0;         ///< largest distance between two overlap vertices [m]
  double projected_area = 0.0;           ///< area of the overlap projected along `normal` [m^2]
};

ExactResult exact_reference(const ConvexPolyhedron& a, const ConvexPolyhedron& b);

/// The overlap of a and b, with b shifted by `shift_b` first (long-double clipping); its projected area is
/// measured along `direction`. Fills volume, centroid, diameter and projected_area of `out`.
void exact_overlap(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& shift_b, const Vec3& direction,
                   ExactResult& out);

}  // namespace talus::contact
