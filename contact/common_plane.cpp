// The common-plane search of a polyhedron pair (Cundall 1988) by the separating-axis theorem: the face
// normals of both bodies and the edge-edge axes that form a face of the Minkowski difference; the plane of
// largest separation is the common plane (docs/contact.md, "Common plane"). Its manifold comes from
// build_manifold (contact/manifold_builder.cpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact/detail/common_plane_avx2.hpp"
#include "contact/detail/features.hpp"
#include "contact/narrow_phase.hpp"
#include "core/simd/dispatch.hpp"

namespace talus::contact {

using detail::kInf;
using detail::kTouchTolerance;

namespace {

/// Separation of a and b along the unit axis u (from a to b) from their supports: min over b of u.v minus
/// max over a of u.v. A lower bound of the distance for any axis (the separating axis theorem).
double projected_separation(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& u) {
  double hi_a = -kInf, lo_b = kInf;
  for (const Vec3& v : a.vertices) hi_a = std::max(hi_a, u.dot(v));
  for (const Vec3& v : b.vertices) lo_b = std::min(lo_b, u.dot(v));
  return lo_b - hi_a;
}

/// The best axis of the search so far: its separation and unit normal (from a to b), and with
/// NarrowPhaseSettings::track_normal_margin the runner-up, the largest separation of an axis whose normal
/// is not within the face angle tolerance of the best (Manifold::normal_margin). When the best axis changes
/// to another normal, the old best (the largest so far) is that runner-up. (Every function that updates it
/// is inlined into the search, so that it stays in registers.)
struct AxisSearch {
  double best = -kInf;          ///< separation along best_n [m]
  Vec3 best_n = Vec3::UnitZ();  ///< [-]
  bool track = false;           ///< NarrowPhaseSettings::track_normal_margin
  double same = 0.0;            ///< cos of the face angle tolerance: normals closer than this are the same [-]
  double runner_up = -kInf;     ///< [m]

  [[gnu::always_inline]] void consider(double sep, const Vec3& n) {
    if (sep > best) {
      if (track && n.dot(best_n) < same) runner_up = best;
      best = sep;
      best_n = n;
    } else if (track && sep > runner_up && n.dot(best_n) < same) {
      runner_up = sep;
    }
  }
};

/// The face axes of `p`, whose faces are tested against the vertices of `other`: separation = min over
/// `other` of n.v - offset, the minima taken from `lanes` when the AVX2 kernel computed them. The normal
/// from a to b is n for the faces of a and -n for those of b (`faces_of_b`). False when a face axis
/// separates the pair by more than `range`.
[[gnu::always_inline]] inline bool faces_of(const ConvexPolyhedron& p, const ConvexPolyhedron& other,
                                            const double* lanes, bool faces_of_b, double range, AxisSearch& search) {
  for (int f = 0; f < int(p.face_normals.size()); ++f) {
    const Vec3& n = p.face_normals[f];
    double lo = kInf;
    if (lanes) lo = lanes[f];
    else
      for (const Vec3& v : other.vertices) lo = std::min(lo, n.dot(v));
    const double sep = lo - p.face_offsets[f];
    if (sep > range) return false;
    if (faces_of_b) search.consider(sep, -n);
    else search.consider(sep, n);
  }
  return true;
}

/// The face axes: the face normals of a, then those of b. With AVX2 the minima of all faces (at most 8 per
/// body) are taken four faces per register, bitwise as the scalar loop.
[[gnu::always_inline]] inline bool face_axes(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                             const NarrowPhaseSettings& s, double range, AxisSearch& search) {
  double lo_a[8], lo_b[8];
  bool face_lanes = false;
#if defined(__x86_64__)
  face_lanes = simd::runs(s.simd_lanes, 4) && a.face_normals.size() <= 8 && b.face_normals.size() <= 8;
  if (face_lanes) {
    detail::face_minima_avx2(a, b, lo_a);
    detail::face_minima_avx2(b, a, lo_b);
  }
#else
  (void)s;
#endif
  return faces_of(a, b, face_lanes ? lo_a : nullptr, false, range, search) &&
      faces_of(b, a, face_lanes ? lo_b : nullptr, true, range, search);
}

/// The axis of an edge of a and an edge of b whose arcs on the Gauss map cross. An edge axis must beat the
/// best face axis by `margin` so that touching faces stay face contacts.
struct EdgeAxis {
  const ConvexPolyhedron& a;
  const ConvexPolyhedron& b;
  const std::vector<Edge>& ea;
  const std::vector<Edge>& eb;
  double range;   ///< interaction range with the touch tolerance [m]
  double margin;  ///< lead an edge axis needs over the best axis [m]
  AxisSearch& search;

  /// sep = sn / len along the unit axis is compared with t without the square root and the division:
  /// sep > t  <=>  (sn >= 0 and (t < 0 or sn^2 > t^2 len^2)) or (sn < 0 and t < 0 and sn^2 < t^2 len^2).
  static bool exceeds(double sn, double len2, double t) {
    if (sn >= 0) return t < 0 || sn * sn > t * t * len2;
    return t < 0 && sn * sn < t * t * len2;
  }

  /// The axis of edge i of a and edge j of b; false when it separates the pair beyond the range.
  [[gnu::always_inline]] bool operator()(int i, int j) {
    const Vec3 pa = a.vertices[ea[i].v0];
    const Vec3 da = a.vertices[ea[i].v1] - pa;
    const Vec3 pb = b.vertices[eb[j].v0];
    const Vec3 db = b.vertices[eb[j].v1] - pb;
    Vec3 n = da.cross(db);
    const double len2 = n.squaredNorm();
    if (len2 <= 1e-24 * da.squaredNorm() * db.squaredNorm()) return true;  // parallel edges: covered by the face axes
    if (n.dot(pa - a.center) < 0) n = -n;
    const double sn = n.dot(pb - pa);
    if (exceeds(sn, len2, search.best + margin)) {
      const double len = std::sqrt(len2);
      const Vec3 u = n / len;
      // The edge formula is the separation along u only if the two edges support the bodies along u,
      // which the Gauss-map test decides. For nearly parallel edges whose arcs meet at an end (the edges
      // of two faces that are parallel within the blocks' rotation, as in a cut mass) that decision is
      // rounding, and the axis, tilted by the rounding, can then bring a separation of millimetres the
      // bodies do not have: the normal of a vertex contact between diagonal neighbours, which a large
      // normal margin would freeze (docs/contact.md, "Edge axes"); beyond the range, a block sliding on a
      // plate declared separated from it for a step. The supports decide instead.
      const double sep = std::min(sn / len, projected_separation(a, b, u));
      if (sep > range) return false;
      if (sep > search.best + margin) {
        if (search.track && u.dot(search.best_n) < search.same)
          search.runner_up = std::max(search.runner_up, search.best);
        search.best = sep;
        search.best_n = u;
      } else if (search.track && sep > search.runner_up && u.dot(search.best_n) < search.same) {
        search.runner_up = sep;
      }
    } else if (search.track && exceeds(sn, len2, search.runner_up)) {
      // Only an axis that would raise the runner-up pays for the square root.
      const double len = std::sqrt(len2);
      if ((n / len).dot(search.best_n) < search.same) search.runner_up = sn / len;
    }
    return true;
  }
};

/// The Gauss-map test of every edge pair by scalar code, from tabulated values: for each edge i of a, the
/// face normals of b (negated) against the arc plane of edge i; for each edge j of b, the face normals of a
/// against the arc plane of edge j (E_a F_b + E_b F_a dot products instead of 4 E_a E_b). Each pair whose
/// arcs cross goes to `edge_axis`; false when one separates the pair beyond the range.
[[gnu::always_inline]] inline bool scalar_edge_axes(EdgeAxis& edge_axis) {
  const ConvexPolyhedron& a = edge_axis.a;
  const ConvexPolyhedron& b = edge_axis.b;
  const auto& ea = edge_axis.ea;
  const auto& eb = edge_axis.eb;
  const int na = int(ea.size()), nb = int(eb.size());
  const int fa = int(a.face_normals.size()), fb = int(b.face_normals.size());
  static thread_local std::vector<double> va, vb;
  va.resize(std::size_t(na) * fb);
  vb.resize(std::size_t(nb) * fa);
  for (int i = 0; i < na; ++i) {
    const Vec3 arc = a.face_normals[ea[i].right].cross(a.face_normals[ea[i].left]);  // B x A
    for (int f = 0; f < fb; ++f) va[std::size_t(i) * fb + f] = -b.face_normals[f].dot(arc);
  }
  for (int j = 0; j < nb; ++j) {
    const Vec3 arc = b.face_normals[eb[j].right].cross(b.face_normals[eb[j].left]);  // D x C = B2 x B1
    for (int f = 0; f < fa; ++f) vb[std::size_t(j) * fa + f] = a.face_normals[f].dot(arc);
  }
  for (int i = 0; i < na; ++i) {
    const double* vai = &va[std::size_t(i) * fb];
    for (int j = 0; j < nb; ++j) {
      // Arc (A1, A2) of a against arc (-B1, -B2) of b.
      const double* vbj = &vb[std::size_t(j) * fa];
      const double cba = vai[eb[j].left], dba = vai[eb[j].right];
      const double adc = vbj[ea[i].left], bdc = vbj[ea[i].right];
      // Non-short-circuit '&': one well-predicted branch instead of three data-dependent ones.
      if (!((cba * dba < 0) & (adc * bdc < 0) & (cba * bdc > 0))) continue;
      if (!edge_axis(i, j)) return false;
    }
  }
  return true;
}

/// The edge-edge axes, only for edge pairs that form a face of the Minkowski difference (their arcs on the
/// Gauss map cross: Gregorius, "The Separating Axis Test between Convex Polyhedra", GDC 2013). With AVX2
/// the crossings of every pair are found first (shapes of at most 8 faces), and the pairs are visited in
/// the scalar loop's order, so the result is bitwise the same. False when an axis separates the pair by
/// more than `range`.
[[gnu::always_inline]] inline bool edge_axes(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                             const NarrowPhaseSettings& s, double range, AxisSearch& search) {
  EdgeAxis edge_axis{a, b, a.topology->edges, b.topology->edges, range, 1e-9 * (a.radius + b.radius), search};
  const int na = int(edge_axis.ea.size()), nb = int(edge_axis.eb.size());
  static thread_local std::vector<std::uint64_t> crossing;
  crossing.resize(std::size_t(na));
#if defined(__x86_64__)
  const bool vectorised = simd::runs(s.simd_lanes, 4) && detail::gauss_crossings_avx2(a, b, crossing.data());
#else
  const bool vectorised = false;
#endif
  if (!vectorised) return scalar_edge_axes(edge_axis);
  for (int i = 0; i < na; ++i) {
    const std::uint64_t m = crossing[std::size_t(i)];
    for (int j = 0; j < nb; ++j)
      if (((m >> j) & 1u) && !edge_axis(i, j)) return false;
  }
  return true;
}

}  // namespace

bool polyhedron_polyhedron_common_plane(const ConvexPolyhedron& a, const ConvexPolyhedron& b,
                                        const NarrowPhaseSettings& s, Manifold& out) {
  // Touching within rounding counts as touching: a zero-gap pair must not be lost to a 1e-16 gap.
  const double range = s.interaction_range + kTouchTolerance * (a.radius + b.radius);
  // Bounding spheres first: cheap rejection of far pairs.
  if ((b.center - a.center).norm() - a.radius - b.radius > range) return false;
  AxisSearch search;
  search.track = s.track_normal_margin;
  search.same = search.track ? std::cos(deg2rad(s.face_angle_tolerance)) : 0.0;
  if (!face_axes(a, b, s, range, search)) return false;
  if (!edge_axes(a, b, s, range, search)) return false;
  if (!(search.best <= range)) return false;
  build_manifold(a, b, search.best_n, search.best, s, out);
  // The separation along each axis is 1-Lipschitz in the relative displacement of the two bodies'
  // points, so another axis can win only once the relative motion reaches half the lead.
  out.normal_margin = search.track ? std::max(0.0, search.best - search.runner_up) : 0.0;
  return true;
}

}  // namespace talus::contact
