// The common-plane search of narrow_phase.cpp is optimised (tabulated Gauss-map test, an AVX2 version of
// it). This test keeps a plain implementation of the same search, written as
// the method is described in docs/contact.md, and checks that both give the same manifold on random pairs
// and on every candidate pair of a dense block assembly.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/dense_grid.hpp"
#include "contact/broad_phase.hpp"
#include "contact/narrow_phase.hpp"
#include "core/simd/dispatch.hpp"
#include "support/contact_shapes.hpp"

namespace talus::contact {
namespace {

using test::at;

/// Largest separation over the face normals of a and b (places pairs by bisection; a lower bound of the
/// distance, so the placed pairs have gaps at most the target) [m].
double face_separation(const ConvexPolyhedron& a, const ConvexPolyhedron& b) {
  double best = -1e300;
  for (std::size_t f = 0; f < a.face_normals.size(); ++f) {
    double lo = 1e300;
    for (const Vec3& v : b.vertices) lo = std::min(lo, a.face_normals[f].dot(v));
    best = std::max(best, lo - a.face_offsets[f]);
  }
  for (std::size_t f = 0; f < b.face_normals.size(); ++f) {
    double lo = 1e300;
    for (const Vec3& v : a.vertices) lo = std::min(lo, b.face_normals[f].dot(v));
    best = std::max(best, lo - b.face_offsets[f]);
  }
  return best;
}

/// Plain separating-axis search: every face normal of a and of b, then every edge pair whose Gauss-map
/// arcs cross (Gregorius, GDC 2013: arcs AB of a and -C-D of b cross iff CBA DBA < 0, ADC BDC < 0 and
/// CBA BDC > 0, with XYZ = X.(Y x Z)), each test evaluated directly. Same tie rules as the library: strict
/// improvement, and an edge axis must beat the best so far by 1e-9 (r_a + r_b).
bool reference_common_plane(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s,
                            Manifold& out) {
  const double range = s.interaction_range + 1e-12 * (a.radius + b.radius);
  if ((b.center - a.center).norm() - a.radius - b.radius > range) return false;
  double best = -1e300;
  Vec3 best_n = Vec3::UnitZ();
  for (std::size_t f = 0; f < a.face_normals.size(); ++f) {
    double lo = 1e300;
    for (const Vec3& v : b.vertices) lo = std::min(lo, a.face_normals[f].dot(v));
    const double sep = lo - a.face_offsets[f];
    if (sep > range) return false;
    if (sep > best) {
      best = sep;
      best_n = a.face_normals[f];
    }
  }
  for (std::size_t f = 0; f < b.face_normals.size(); ++f) {
    double lo = 1e300;
    for (const Vec3& v : a.vertices) lo = std::min(lo, b.face_normals[f].dot(v));
    const double sep = lo - b.face_offsets[f];
    if (sep > range) return false;
    if (sep > best) {
      best = sep;
      best_n = -b.face_normals[f];
    }
  }
  const double margin = 1e-9 * (a.radius + b.radius);
  for (const Edge& ei : a.topology->edges) {
    const Vec3 A = a.face_normals[ei.left], B = a.face_normals[ei.right];
    const Vec3 BxA = B.cross(A);
    for (const Edge& ej : b.topology->edges) {
      const Vec3 C = -b.face_normals[ej.left], D = -b.face_normals[ej.right];
      const Vec3 DxC = b.face_normals[ej.right].cross(b.face_normals[ej.left]);  // = D x C
      const double cba = C.dot(BxA), dba = D.dot(BxA), adc = A.dot(DxC), bdc = B.dot(DxC);
      if (!(cba * dba < 0 && adc * bdc < 0 && cba * bdc > 0)) continue;
      const Vec3 pa = a.vertices[ei.v0], da = a.vertices[ei.v1] - pa;
      const Vec3 pb = b.vertices[ej.v0], db = b.vertices[ej.v1] - pb;
      Vec3 n = da.cross(db);
      if (n.squaredNorm() <= 1e-24 * da.squaredNorm() * db.squaredNorm()) continue;
      if (n.dot(pa - a.center) < 0) n = -n;
      const double len = n.norm();
      const double sep = n.dot(pb - pa) / len;
      if (sep > range) return false;
      if (sep > best + margin) {
        best = sep;
        best_n = n / len;
      }
    }
  }
  if (!(best <= range)) return false;
  build_manifold(a, b, best_n, best, s, out);
  return true;
}

/// The benchmark's dense grid of side^3 blocks, posed, with its broad-phase pairs (skin 0.01 m).
struct DenseGrid {
  std::vector<ConvexPolyhedron> world;
  std::vector<BodyPair> pairs;
};
DenseGrid dense_grid_pairs(int side) {
  const scenes::Assembly as = scenes::dense_grid(side);
  DenseGrid g;
  std::vector<blocks::Aabb> boxes;
  for (std::size_t i = 0; i < as.local.size(); ++i) {
    g.world.push_back(as.local[i].posed(as.poses[i]));
    boxes.push_back(g.world.back().bounds());
  }
  BroadPhaseSettings bs;
  bs.skin = 0.01;
  auto broad = make_broad_phase(bs);
  broad->update(boxes);
  g.pairs = broad->pairs();
  return g;
}

/// Compares two manifolds to `tol` (lengths) and tol * L (areas); counts the bitwise-identical ones.
struct Comparison {
  int pairs = 0, contacts = 0, identical = 0;
  void check(const ConvexPolyhedron& a, const ConvexPolyhedron& b, const NarrowPhaseSettings& s, double L,
             const char* what, int index) {
    Manifold m, r;
    NarrowPhase np(s);
    const bool hit = np.detect(0, a, 1, b, m);
    const bool ref = reference_common_plane(a, b, s, r);
    ++pairs;
    ASSERT_EQ(hit, ref) << what << " " << index;
    if (!hit) return;
    ++contacts;
    const double tol = 1e-12 * L;
    ASSERT_EQ(m.type, r.type) << what << " " << index;
    EXPECT_LT((m.normal - r.normal).norm(), 1e-12) << what << " " << index;
    EXPECT_NEAR(m.gap, r.gap, tol) << what << " " << index;
    EXPECT_NEAR(m.area, r.area, tol * L) << what << " " << index;
    ASSERT_EQ(m.points.size(), r.points.size()) << what << " " << index;
    ASSERT_EQ(m.polygon.size(), r.polygon.size()) << what << " " << index;
    bool same = m.normal == r.normal && m.gap == r.gap && m.area == r.area;
    for (std::size_t k = 0; k < m.points.size(); ++k) {
      EXPECT_EQ(m.points[k].feature, r.points[k].feature) << what << " " << index;
      EXPECT_LT((m.points[k].point - r.points[k].point).norm(), tol) << what << " " << index;
      EXPECT_NEAR(m.points[k].gap, r.points[k].gap, tol) << what << " " << index;
      EXPECT_NEAR(m.points[k].area, r.points[k].area, tol * L) << what << " " << index;
      same = same && m.points[k].point == r.points[k].point && m.points[k].gap == r.points[k].gap &&
          m.points[k].area == r.points[k].area;
    }
    for (std::size_t k = 0; k < m.polygon.size(); ++k)
      EXPECT_LT((m.polygon[k] - r.polygon[k]).norm(), tol) << what << " " << index;
    identical += same;
  }
};

TEST(NarrowSearch, RandomPairsMatchPlainSearch) {
  // Boxes and 10-point hulls in random orientations, placed by bisection at a face-axis separation of
  // -10 % ... +3 % of the block size L (interaction range 2 % L, so some separated pairs are out of range).
  Rng rng(20261216);
  Comparison c;
  for (int i = 0; i < 10000; ++i) {
    const auto shape = [&]() {
      if (rng.uniform() < 0.5)
        return test::box_shape(Vec3(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7)));
      return test::random_polyhedron(rng, 10,
                                     Vec3(rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7)));
    };
    const ConvexPolyhedron la = shape(), lb = shape();
    const ConvexPolyhedron a = at(la, Vec3::Zero(), test::random_rotation(rng));
    const Quat qb = test::random_rotation(rng);
    const Vec3 u = rng.unit_vector();
    const double L = std::min(la.min_width, lb.min_width);
    const double target = L * rng.uniform(-0.10, 0.03);
    double lo = 0, hi = la.radius + lb.radius + 1.0;
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      (face_separation(a, at(lb, mid * u, qb)) < target ? lo : hi) = mid;
    }
    const ConvexPolyhedron b = at(lb, 0.5 * (lo + hi) * u, qb);
    NarrowPhaseSettings s;
    s.interaction_range = 0.02 * L;
    c.check(a, b, s, L, "random pair", i);
    c.check(b, a, s, L, "random pair swapped", i);
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf("random: %d pairs, %d contacts, %d bitwise identical\n", c.pairs, c.contacts, c.identical);
  EXPECT_GT(c.contacts, c.pairs / 2);
}

TEST(NarrowSearch, DenseAssemblyPairsMatchPlainSearch) {
  // Every candidate pair of the benchmark's dense grid (face, edge and corner neighbours overlapping by
  // 5e-4 m, near-parallel faces and edges: the ties and near-degenerate Gauss-map tests).
  const DenseGrid grid = dense_grid_pairs(8);
  const std::vector<ConvexPolyhedron>& world = grid.world;
  Comparison c;
  NarrowPhaseSettings s;
  for (const BodyPair& p : grid.pairs) {
    c.check(world[p.a], world[p.b], s, 1.0, "grid pair", p.a);
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf("grid: %d pairs, %d contacts, %d bitwise identical\n", c.pairs, c.contacts, c.identical);
  EXPECT_GT(c.contacts, c.pairs * 9 / 10);
}

/// The AVX2 Gauss-map test (NarrowPhaseSettings::simd_lanes 4) against the scalar one (simd_lanes 1): the same
/// manifold, bit for bit, including the normal margin. Skipped on a CPU without AVX2.
bool same_bits(const Manifold& x, const Manifold& y) {
  if (!(x.type == y.type && x.normal == y.normal && x.gap == y.gap && x.area == y.area &&
        x.normal_margin == y.normal_margin && x.points.size() == y.points.size() &&
        x.polygon.size() == y.polygon.size()))
    return false;
  for (std::size_t k = 0; k < x.points.size(); ++k)
    if (!(x.points[k].feature == y.points[k].feature && x.points[k].point == y.points[k].point &&
          x.points[k].gap == y.points[k].gap && x.points[k].area == y.points[k].area))
      return false;
  for (std::size_t k = 0; k < x.polygon.size(); ++k)
    if (!(x.polygon[k] == y.polygon[k])) return false;
  return true;
}

TEST(NarrowSearch, SimdAndScalarGaussMapTestsAreBitwiseEqual) {
  if (!simd::runs(4, 4)) GTEST_SKIP() << "this CPU has no AVX2: the narrow phase has no vector path to compare";
  Rng rng(20261217);
  int pairs = 0, contacts = 0;
  const auto compare = [&](const ConvexPolyhedron& a, const ConvexPolyhedron& b, NarrowPhaseSettings s) {
    for (const bool track : {false, true}) {
      s.track_normal_margin = track;
      s.simd_lanes = 4;
      Manifold m1, m0;
      const bool hit1 = NarrowPhase(s).detect(0, a, 1, b, m1);
      s.simd_lanes = simd::kScalar;
      const bool hit0 = NarrowPhase(s).detect(0, a, 1, b, m0);
      ++pairs;
      ASSERT_EQ(hit1, hit0) << pairs;
      if (!hit1) continue;
      ++contacts;
      ASSERT_TRUE(same_bits(m1, m0)) << pairs;
    }
  };
  for (int i = 0; i < 3000; ++i) {
    // Boxes (6 faces: the AVX2 path) and 6-point hulls (at most 8 faces), near one another.
    const auto shape = [&]() {
      if (rng.uniform() < 0.6)
        return test::box_shape(Vec3(rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7), rng.uniform(0.3, 0.7)));
      return test::random_polyhedron(rng, 6, Vec3(rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7), rng.uniform(0.4, 0.7)));
    };
    const ConvexPolyhedron la = shape(), lb = shape();
    const ConvexPolyhedron a = at(la, Vec3::Zero(), test::random_rotation(rng));
    const ConvexPolyhedron b = at(lb, rng.unit_vector() * rng.uniform(0.3, 1.2), test::random_rotation(rng));
    NarrowPhaseSettings s;
    s.interaction_range = rng.uniform() < 0.5 ? 0.0 : 0.05;
    compare(a, b, s);
    compare(b, a, s);
    if (::testing::Test::HasFatalFailure()) return;
  }
  // Every candidate pair of the dense grid: nearly aligned blocks, the near-degenerate tests.
  const DenseGrid grid = dense_grid_pairs(8);
  const std::vector<ConvexPolyhedron>& world = grid.world;
  for (const BodyPair& p : grid.pairs) {
    compare(world[p.a], world[p.b], NarrowPhaseSettings{});
    if (::testing::Test::HasFatalFailure()) return;
  }
  std::printf("simd vs scalar: %d searches, %d contacts, all bitwise equal\n", pairs, contacts);
  EXPECT_GT(contacts, pairs / 2);
}

}  // namespace
}  // namespace talus::contact
