// GJK/EPA through libccd as the second polyhedron method. libccd reports only penetration, so body a's
// support is inflated by a sphere of radius r = interaction_range + a small positive slack: the inflated
// pair overlaps exactly when the true gap is below r, and then gap = r - depth (Minkowski sum with a
// ball). The result is checked against the separation measured along the returned normal; a result that
// fails the check, or whose features along the normal are two faces (coplanar faces, where EPA's normal is
// only as good as its tolerance and the manifold depends on it), is rejected (-1) so that the caller can
// fall back to the common-plane method and count it.
//
// Bounded time: libccd's EPA loops until a new support point fails to advance the nearest face, with no
// iteration limit, and its expansion only replaces the nearest face by three (faces the new point also
// sees stay), so the polytope can go non-convex and revisit the same support points forever. Seen on
// coplanar faces (finding 12, docs/reliability.md): the witness of a face spanning the flat facet of the
// Minkowski difference is tilted off the facet's normal (6.5e-6 rad there), and the support along it is
// a facet corner that is already a vertex of the polytope yet lies 5e-6 to 1e-4 m beyond that face
// (impossible in a convex polytope, where the face would have gone when the corner was added): EPA
// re-adds two corners in turn, forever, each pass adding three faces that the next passes scan (time
// grows faster than linearly). The support callbacks therefore carry a budget (kMaxSupportPairs); once
// spent they return the origin, which ends EPA at its next step, and the result is rejected (-1).
// Extreme aspect ratios, where EPA's tolerance would sit under the coordinates' round-off (finding 8),
// are rejected before libccd is called.
#include <ccd/ccd.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/library_versions.hpp"
#include "contact/narrow_phase.hpp"

namespace talus::contact {

namespace {

/// Largest accepted disagreement between EPA's gap and the separation along its normal, relative to the
/// smaller block width [-].
constexpr double kAcceptance = 1e-5;
/// Smallest accepted ratio of the thinner block's width to the pair's extent from the origin [-]; below
/// it EPA's tolerance would sit under the coordinates' round-off.
constexpr double kMaxScaleRatioInverse = 1e-10;

/// Support-point pairs libccd may request for one pair of blocks, GJK and EPA together [-]. libccd's EPA
/// has no iteration limit; past this budget the supports collapse to the origin, which ends libccd's
/// loops at their next test (see SupportBudget), and the result is rejected (-1, a counted fallback).
/// The 10,000 random pairs of test_contact_accuracy need at most 26, random pairs of 100-point hulls 61
/// (2,000 pairs, measured with a counting support function); a looping EPA (finding 12) spends
/// the budget in ~3 ms (each of its iterations scans the whole polytope).
constexpr int kMaxSupportPairs = 500;

/// Shared by the two bodies of one query. libccd calls support1 (body a) then support2 (body b) for each
/// Minkowski-difference point, so body a's call decides and body b's follows, and an exhausted budget
/// gives the point a - b = 0 exactly: GJK is bounded by max_iterations anyway (a GJK that runs through
/// all 500 spends the budget too, so it is a fallback, not "no contact"), and EPA stops at its next
/// support because 0 does not advance beyond any face at positive distance (nextSupport returns -1).
/// libccd then returns normally and frees its polytope; nothing unwinds through C code.
struct SupportBudget {
  int remaining = kMaxSupportPairs;
  bool exhausted = false;
};

struct CcdBody {
  const ConvexPolyhedron* shape;
  double inflate;         ///< radius of the ball added to the support [m]
  bool counts;            ///< body a (support1): spends the budget
  SupportBudget* budget;  ///< shared by both bodies
};

void ccd_support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const auto* body = static_cast<const CcdBody*>(obj);
  if (body->counts && !body->budget->exhausted && --body->budget->remaining < 0) body->budget->exhausted = true;
  if (body->budget->exhausted) {
    for (int k = 0; k < 3; ++k) out->v[k] = 0.0;
    return;
  }
  const Vec3 d(dir->v[0], dir->v[1], dir->v[2]);
  const auto& vs = body->shape->vertices;
  std::size_t best = 0;
  double hbest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < vs.size(); ++i) {
    const double h = vs[i].dot(d);
    if (h > hbest) {
      hbest = h;
      best = i;
    }
  }
  Vec3 p = vs[best];
  const double len = d.norm();
  if (len > 0) p += body->inflate * d / len;
  for (int k = 0; k < 3; ++k) out->v[k] = p[k];
}

void ccd_center(const void* obj, ccd_vec3_t* out) {
  const auto* body = static_cast<const CcdBody*>(obj);
  for (int k = 0; k < 3; ++k) out->v[k] = body->shape->center[k];
}

double separation_along(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& n) {
  double hi = -std::numeric_limits<double>::infinity(), lo = std::numeric_limits<double>::infinity();
  for (const Vec3& u : a.vertices) hi = std::max(hi, n.dot(u));
  for (const Vec3& v : b.vertices) lo = std::min(lo, n.dot(v));
  return lo - hi;
}

}  // namespace

int polyhedron_polyhedron_gjk(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s,
                              Manifold& out) {
  const double range = s.interaction_range;
  if ((b.center - a.center).norm() - a.radius - b.radius > range) return 0;
  const double size = std::min(a.min_width, b.min_width);
  // libccd's EPA iterates until its tolerance is met: a tolerance below the round-off of the coordinates
  // never is (a 0.1 m-thin needle 1e12 m long looped in the fuzzer, finding 8). Such extreme pairs are left
  // to the common plane (counted fallback) without spending the support budget, and the tolerances are
  // kept above the coordinates' round-off.
  const double extent =
      std::max({a.center.cwiseAbs().maxCoeff() + a.radius, b.center.cwiseAbs().maxCoeff() + b.radius});
  if (!(size > kMaxScaleRatioInverse * extent)) return -1;
  const double roundoff = 64.0 * std::numeric_limits<double>::epsilon() * extent;
  const double inflate = range + 1e-3 * size;
  SupportBudget budget;
  CcdBody ba{&a, inflate, true, &budget}, bb{&b, 0.0, false, &budget};
  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.support1 = ccd_support;
  ccd.support2 = ccd_support;
  ccd.center1 = ccd_center;
  ccd.center2 = ccd_center;
  ccd.max_iterations = 500;
  ccd.epa_tolerance = std::max(1e-9 * size, roundoff);
  ccd.dist_tolerance = std::max(1e-12 * size, roundoff);
  ccd_real_t depth = 0;
  ccd_vec3_t dir, pos;
  const int res = ccdGJKPenetration(&ba, &bb, &ccd, &depth, &dir, &pos);
  if (budget.exhausted) return -1;  // EPA did not converge within the budget
  if (res != 0) return 0;           // the inflated bodies do not overlap: gap > inflate > range
  Vec3 n(dir.v[0], dir.v[1], dir.v[2]);
  const double len = n.norm();
  if (!(len > 0) || !std::isfinite(depth)) return -1;
  n /= len;
  // libccd returns the direction in which body 2 must move to separate: from a to b.
  const double gap_gjk = inflate - depth;
  const double touch = range + 1e-12 * (a.radius + b.radius);  // as in the common-plane method
  if (gap_gjk > touch) return 0;
  const double gap = separation_along(a, b, n);
  // The separation along any direction is at most the signed distance, and EPA's depth is a lower bound
  // of the true depth, so s(n) <= exact gap <= EPA gap: when the two agree within kAcceptance * size, the
  // reported gap s(n) is within that of the exact one. libccd's EPA stops at ~1e-5 relative on some
  // pairs whatever epa_tolerance says; those are rejected and fall back.
  if (!std::isfinite(gap) || std::abs(gap - gap_gjk) > kAcceptance * size) return -1;
  const double tol = deg2rad(s.face_angle_tolerance);
  // Coplanar faces: ambiguous for EPA.
  double ca = -2, cb = -2;
  for (const Vec3& m : a.face_normals) ca = std::max(ca, m.dot(n));
  for (const Vec3& m : b.face_normals) cb = std::max(cb, -m.dot(n));
  if (ca >= std::cos(tol) && cb >= std::cos(tol)) return -1;
  if (gap > touch) return 0;
  build_manifold(a, b, n, gap, s, out);
  return 1;
}

// libccd has no version macro: TALUS_CCD_VERSION comes from pkg-config (contact/CMakeLists.txt).
std::string detail::ccd_version() { return TALUS_CCD_VERSION; }

}  // namespace talus::contact
