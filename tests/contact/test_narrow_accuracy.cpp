// Narrow phase against the exact reference (contact/exact_reference.hpp: CGAL hull of the Minkowski
// difference + long-double clipping of the overlap) on random pairs.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "contact/exact_reference.hpp"
#include "contact/narrow_phase.hpp"
#include "support/contact_shapes.hpp"

namespace talus::contact {
namespace {

using test::at;

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomPairs = 1000;  // the full 10,000 run in Release; ASan is ~20x slower
constexpr int kFacePairs = 300;
#else
constexpr int kRandomPairs = 10000;
constexpr int kFacePairs = 2000;
#endif

double separation_along(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const Vec3& n) {
  double hi = -1e300, lo = 1e300;
  for (const Vec3& u : a.vertices) hi = std::max(hi, n.dot(u));
  for (const Vec3& v : b.vertices) lo = std::min(lo, n.dot(v));
  return lo - hi;
}

/// Signed distance estimate used only to place b at a target gap (bisection along a ray).
double sat_gap(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  NarrowPhaseSettings s;
  s.interaction_range = 1e300;
  Manifold m;
  polyhedron_polyhedron_common_plane(a, b, s, m);
  return m.gap;
}

/// Where the contact force acts: the (area-weighted) mean of the sub-contacts that overlap (gap <= 0);
/// sub-contacts with a positive gap carry no compressive force.
Vec3 contact_point(const Manifold& m) {
  Vec3 p = Vec3::Zero();
  double w = 0;
  for (const SubContact& c : m.points) {
    if (c.gap > 0) continue;
    const double wi = m.area > 0 ? c.area : 1.0;
    p += wi * c.point;
    w += wi;
  }
  if (w > 0) return p / w;
  for (const SubContact& c : m.points) p += c.point;
  return p / double(m.points.size());
}

struct Pair {
  ConvexPolyhedron a, b;
  double size;  // block size L = smaller of the two minimum widths [m]
  double target;
};

Pair random_pair(Rng& rng) {
  const auto shape = [&]() {
    if (rng.uniform() < 0.5)
      return test::box_shape(Vec3(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7)));
    return test::random_polyhedron(rng, 10, Vec3(rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7)));
  };
  const ConvexPolyhedron la = shape(), lb = shape();
  Pair p;
  p.a = at(la, Vec3::Zero(), test::random_rotation(rng));
  const Quat qb = test::random_rotation(rng);
  const Vec3 u = rng.unit_vector();
  p.size = std::min(la.min_width, lb.min_width);
  p.target = p.size * rng.uniform(-0.10, 0.01);
  double lo = 0, hi = la.radius + lb.radius + 1.0;
  for (int it = 0; it < 40; ++it) {  // bracket / 2^40: ~1e-12 m
    const double mid = 0.5 * (lo + hi);
    (sat_gap(p.a, at(lb, mid * u, qb)) < p.target ? lo : hi) = mid;
  }
  p.b = at(lb, 0.5 * (lo + hi) * u, qb);
  return p;
}

TEST(NarrowAccuracy, RandomPairsAgainstExactReference) {
  Rng rng(20261214);
  int overlapping = 0, separated = 0, normal_ties = 0, gjk_fallbacks = 0, gjk_checked = 0;
  double cp_gap_err = 0, cp_sep_err = 0, cp_point_excess = -1e300, gjk_gap_err = 0, gjk_angle = 0;
  double cp_sep_under = 0;  // largest (ref gap - cp gap) / L for separated pairs
  NarrowPhaseSettings cps, gjks;
  cps.interaction_range = gjks.interaction_range = 0.0;  // set per pair to 2 % of L
  gjks.method = Method::Gjk;
  for (int i = 0; i < kRandomPairs; ++i) {
    const Pair p = random_pair(rng);
    const ExactResult ref = exact_reference(p.a, p.b);
    const double L = p.size;
    cps.interaction_range = gjks.interaction_range = 0.02 * L;
    NarrowPhase cp(cps), gj(gjks);
    Manifold m, g;
    const bool hit = cp.detect(0, p.a, 1, p.b, m);
    const bool ghit = gj.detect(0, p.a, 1, p.b, g);
    ASSERT_TRUE(hit) << "pair " << i << " ref gap " << ref.gap;  // every pair has gap <= 1 % L < range
    ASSERT_TRUE(ghit) << "pair " << i;
    ASSERT_TRUE(m.normal.allFinite());
    EXPECT_NEAR(m.normal.norm(), 1.0, 1e-12);
    // The common plane's own consistency: its gap is the separation measured along its normal.
    cp_sep_err = std::max(cp_sep_err, std::abs(separation_along(p.a, p.b, m.normal) - m.gap) / L);
    if (ref.gap < -1e-9 * L) {
      ++overlapping;
      // Overlap: the separating-axis minimum over face normals and Minkowski edge-edge axes is the exact
      // penetration depth (SAT for convex polyhedra); only rounding remains: 1e-9 L.
      cp_gap_err = std::max(cp_gap_err, std::abs(m.gap - ref.gap) / L);
      // Normal: a minimum-penetration direction. Where two directions have the same depth (ties) the
      // normals may differ, so the criterion is that the separation along OUR normal is the exact depth.
      if (std::acos(std::clamp(m.normal.dot(ref.normal), -1.0, 1.0)) > 1e-6) ++normal_ties;
      // Contact point: inside the overlap region's extent around its centroid (plus the depth, since the
      // sub-contact lies midway between the two surfaces).
      if (ref.overlap_volume > 0) {
        const double d = (contact_point(m) - ref.overlap_centroid).norm();
        const double ex = (d - ref.overlap_diameter - std::abs(ref.gap)) / L;
        cp_point_excess = std::max(cp_point_excess, ex);
      }
      if (!g.fallback) {
        ++gjk_checked;
        gjk_gap_err = std::max(gjk_gap_err, std::abs(g.gap - ref.gap) / L);
        gjk_angle = std::max(gjk_angle, std::acos(std::clamp(g.normal.dot(ref.normal), -1.0, 1.0)));
      }
    } else {
      ++separated;
      // Separated: the separation along any direction is at most the distance, so the common plane's gap
      // is a lower bound (exact for vertex-face and edge-edge closest features).
      EXPECT_LE(m.gap, ref.gap + 1e-9 * L) << "pair " << i;
      cp_sep_under = std::max(cp_sep_under, (ref.gap - m.gap) / L);
    }
    gjk_fallbacks += g.fallback;
  }
  std::printf("pairs %d: overlapping %d separated %d\n", kRandomPairs, overlapping, separated);
  std::printf(
      "common_plane: max |gap-ref|/L %.3g, max |sep(n)-gap|/L %.3g, normal ties %d, point excess/L %.3g,"
      " max (ref-gap)/L separated %.3g\n",
      cp_gap_err, cp_sep_err, normal_ties, cp_point_excess, cp_sep_under);
  std::printf("gjk: checked %d fallbacks %d max |gap-ref|/L %.3g max angle %.3g rad\n", gjk_checked, gjk_fallbacks,
              gjk_gap_err, gjk_angle);
  EXPECT_LT(cp_gap_err, 1e-9);
  EXPECT_LT(cp_sep_err, 1e-9);
  EXPECT_LT(normal_ties, overlapping / 100 + 1);  // ties are rare for random orientations
  EXPECT_LE(cp_point_excess, 1e-9);
  // Separated pairs with vertex-vertex or vertex-edge closest features: the gap is underestimated by at
  // most the whole interval; gaps here are <= 1 % L.
  EXPECT_LE(cp_sep_under, 0.0101);
  // GJK/EPA: accepted only if its gap matches the separation along its normal to 1e-5 L, which bounds the
  // error against the exact gap (see gjk.cpp); the rest fall back to the common plane.
  EXPECT_LT(gjk_gap_err, 1e-5);
  // libccd's EPA misses that acceptance on ~13 % of these pairs (measured); they fall back, counted.
  EXPECT_LT(gjk_fallbacks, kRandomPairs / 5);
  EXPECT_LT(gjk_angle, 1e-3);
  EXPECT_GT(overlapping, kRandomPairs / 2);
}

TEST(NarrowAccuracy, FaceFacePairsArea) {
  Rng rng(77);
  double area_err = 0, point_err = 0, gap_err = 0;
  int gjk_fallbacks = 0;
  for (int i = 0; i < kFacePairs; ++i) {
    const Vec3 ha(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7));
    const Vec3 hb(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7));
    const Quat qa = test::random_rotation(rng);
    const Quat qb = qa * Quat(Eigen::AngleAxisd(rng.uniform(0, 2 * kPi), Vec3::UnitZ()));
    const Vec3 up = qa * Vec3::UnitZ();
    const double L = 2 * std::min(ha.minCoeff(), hb.minCoeff());
    const double g = L * rng.uniform(-0.10, 0.01);
    // Lateral offset small enough that b's footprint centre stays on a's top face (so that the vertical is
    // the minimum-penetration direction).
    const Vec3 lateral = qa * Vec3(rng.uniform(-0.5, 0.5) * ha.x(), rng.uniform(-0.5, 0.5) * ha.y(), 0);
    const ConvexPolyhedron a = at(test::box_shape(ha), Vec3::Zero(), qa);
    const ConvexPolyhedron b = at(test::box_shape(hb), up * (ha.z() + hb.z() + g) + lateral, qb);
    // Reference area: overlap of a with b pushed down to a 1e-3 L overlap: a slab whose projection is the
    // intersection of the two faces.
    ExactResult ref;
    exact_overlap(a, b, -up * (g + 1e-3 * L), up, ref);
    ASSERT_GT(ref.overlap_volume, 0);
    if (i < 200) {
      // The reference itself on parallel faces (many coplanar Minkowski-difference points, sliver facets):
      // gap and normal are known in closed form here.
      const ExactResult ex = exact_reference(a, b);
      EXPECT_NEAR(ex.gap, g, 1e-9 * L) << i;
      EXPECT_NEAR(ex.normal.dot(up), 1.0, 1e-9) << i;
    }
    NarrowPhaseSettings s;
    s.interaction_range = 0.02 * L;
    NarrowPhase cp(s);
    Manifold m;
    ASSERT_TRUE(cp.detect(0, a, 1, b, m));
    ASSERT_EQ(m.type, ContactType::FaceFace) << i;
    EXPECT_NEAR(m.normal.dot(up), 1.0, 1e-12);
    area_err = std::max(area_err, std::abs(m.area - ref.projected_area) / (L * L));
    // The slab centroid projects onto the polygon centroid; the area weights reproduce it exactly.
    Vec3 c = Vec3::Zero();
    for (const SubContact& p : m.points) c += p.area * p.point;
    c /= m.area;
    const Vec3 d = (c - ref.overlap_centroid) - up * up.dot(c - ref.overlap_centroid);
    point_err = std::max(point_err, d.norm() / L);
    for (const SubContact& p : m.points) gap_err = std::max(gap_err, std::abs(p.gap - g) / L);
    s.method = Method::Gjk;
    NarrowPhase gj(s);
    Manifold mg;
    ASSERT_TRUE(gj.detect(0, a, 1, b, mg));
    gjk_fallbacks += int(gj.counters().fallbacks);
  }
  std::printf(
      "face-face %d: max area err/L^2 %.3g, centroid err/L %.3g, sub-contact gap err/L %.3g, gjk fallbacks %d\n",
      kFacePairs, area_err, point_err, gap_err, gjk_fallbacks);
  EXPECT_LT(area_err, 1e-9);  // both are the exact polygon intersection; rounding only
  EXPECT_LT(point_err, 1e-9);
  EXPECT_LT(gap_err, 1e-9);
  EXPECT_EQ(gjk_fallbacks, kFacePairs);  // coplanar faces are always handed to the common plane
}

}  // namespace
}  // namespace talus::contact
