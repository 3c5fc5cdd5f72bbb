// Polyhedron geometry: mass properties against closed forms, builders, validation, plane split.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/polygon.hpp"
#include "blocks/polyhedron.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "exact_check.hpp"

namespace talus::blocks {
namespace {

Mat3 rotation() {
  return (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.1, Vec3::UnitX()))
      .toRotationMatrix();
}

// Box a x b x c: V = abc, centroid at the centre, I_xx = V (b^2 + c^2) / 12 (unit density).
TEST(MassProperties, BoxRotatedAndTranslated) {
  const double a = 2.0, b = 3.0, c = 5.0;
  const Polyhedron box = Polyhedron::box(Vec3(1, -2, 4), Vec3(1 + a, -2 + b, 4 + c));
  const Mat3 R = rotation();
  const Vec3 t(100.0, -50.0, 7.0);
  const MassProperties m = box.transformed(R, t).mass_properties();
  const double V = a * b * c;
  const Mat3 I0 = (V / 12.0) * Vec3(b * b + c * c, a * a + c * c, a * a + b * b).asDiagonal().toDenseMatrix();
  // Tolerance: a few ulps of the largest term after the translation by ~100 m.
  EXPECT_NEAR(m.volume, V, 1e-12 * V);
  EXPECT_LT((m.centroid - (R * Vec3(1 + a / 2, -2 + b / 2, 4 + c / 2) + t)).norm(), 1e-12 * 100);
  EXPECT_LT((m.inertia - R * I0 * R.transpose()).norm(), 1e-11 * I0.norm());
  EXPECT_NEAR(m.principal_moments.minCoeff(), V * (a * a + b * b) / 12.0, 1e-10 * I0.norm());
  EXPECT_NEAR(m.principal_axes.determinant(), 1.0, 1e-12);
}

// Tetrahedron (0, a e1, b e2, c e3): V = abc/6, centroid (a,b,c)/4, volume covariance
// C_xx = 3 a^2 / 80 V, C_xy = -a b / 80 V (from int x^2 = abc a^2 / 60 and int xy = abc ab / 120);
// inertia I = tr(C) Id - C.
TEST(MassProperties, TetrahedronRotatedAndTranslated) {
  const double a = 1.5, b = 2.0, c = 3.5;
  const Polyhedron tet =
      Polyhedron::from_points({Vec3::Zero(), a * Vec3::UnitX(), b * Vec3::UnitY(), c * Vec3::UnitZ()}, 1e-12);
  ASSERT_EQ(tet.faces().size(), 4u);
  const double V = a * b * c / 6.0;
  Mat3 C;
  C << 3 * a * a / 80, -a * b / 80, -a * c / 80, -a * b / 80, 3 * b * b / 80, -b * c / 80, -a * c / 80, -b * c / 80,
      3 * c * c / 80;
  C *= V;
  const Mat3 I0 = C.trace() * Mat3::Identity() - C;
  const Mat3 R = rotation();
  const Vec3 t(-3.0, 20.0, 11.0);
  const MassProperties m = tet.transformed(R, t).mass_properties();
  EXPECT_NEAR(m.volume, V, 1e-13);
  EXPECT_LT((m.centroid - (R * Vec3(a, b, c) / 4.0 + t)).norm(), 1e-12 * 20);
  EXPECT_LT((m.inertia - R * I0 * R.transpose()).norm(), 1e-12 * I0.norm() * 20);
}

TEST(Builders, FromPointsMergesCoplanarTrianglesAndDropsInteriorPoints) {
  std::vector<Vec3> pts;
  for (int k = 0; k < 8; ++k) pts.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior
  pts.emplace_back(0.5, 0.5, 1.0);  // on the top face
  const Polyhedron p = Polyhedron::from_points(pts, 1e-12);
  EXPECT_EQ(p.vertices().size(), 8u);
  EXPECT_EQ(p.faces().size(), 6u);
  EXPECT_EQ(p.validate(1e-12), "");
  EXPECT_EQ(test::exact_check(p, 1e-12), "");
  EXPECT_NEAR(p.volume(), 1.0, 1e-14);
  EXPECT_THROW(Polyhedron::from_points({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)}, 1e-12),
               InputError);
}

TEST(Builders, FromHalfspacesKeepsInputPlanesAndRejectsUnbounded) {
  std::vector<Plane> planes = {{Vec3::UnitX(), 1}, {-Vec3::UnitX(), 0}, {Vec3::UnitY(), 2},  {-Vec3::UnitY(), 0},
                               {Vec3::UnitZ(), 3}, {-Vec3::UnitZ(), 0}, {Vec3(1, 1, 1), 100}};  // last one redundant
  const Polyhedron p = Polyhedron::from_halfspaces(planes, 1e-12);
  EXPECT_EQ(p.faces().size(), 6u);
  EXPECT_NEAR(p.volume(), 6.0, 1e-13);
  EXPECT_EQ(test::exact_check(p, 1e-12), "");
  for (const Face& f : p.faces()) EXPECT_DOUBLE_EQ(f.plane.normal.norm(), 1.0);
  planes.pop_back();
  planes.erase(planes.begin());  // no x <= 1 and no x + y + z <= 100: unbounded
  EXPECT_THROW(Polyhedron::from_halfspaces(planes, 1e-12), InputError);
  EXPECT_THROW(Polyhedron::from_halfspaces({{Vec3::UnitX(), -1},
                                            {-Vec3::UnitX(), -1},
                                            {Vec3::UnitY(), 1},
                                            {-Vec3::UnitY(), 1},
                                            {Vec3::UnitZ(), 1},
                                            {-Vec3::UnitZ(), 1}},
                                           1e-12),
               InputError);  // empty: x <= -1 and x >= 1
}

TEST(Validate, ReportsNonPlanarFaceWithItsDeviation) {
  Polyhedron p = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  p.faces()[5].plane.offset += 3e-6;  // top face plane moved: its vertices are 3e-6 m off it
  EXPECT_EQ(p.validate(1e-9), "face 5 is not planar by 3e-06 m");
  Polyhedron q = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  std::reverse(q.faces()[0].loop.begin(), q.faces()[0].loop.end());
  EXPECT_NE(q.validate(1e-9), "");
  EXPECT_NE(test::exact_check(q, 1e-9), "");
}

void expect_valid(const Polyhedron& p, double tol) {
  EXPECT_EQ(p.validate(tol), "");
  EXPECT_EQ(test::exact_check(p, tol), "");
}

TEST(Split, PlaneThroughThreeVerticesCutsOffTetrahedron) {
  const Polyhedron cube = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  const Vec3 n = Vec3(1, 1, 1).normalized();
  const SplitResult r = split(cube, Plane{n, n.dot(Vec3(1, 0, 0))}, 1e-12);
  ASSERT_TRUE(r.was_cut());
  EXPECT_NEAR(r.below.volume(), 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(r.above.volume(), 5.0 / 6.0, 1e-15);
  EXPECT_EQ(r.below.vertices().size(), 4u);  // no new vertex: the plane passes through 3 vertices
  EXPECT_EQ(r.above.vertices().size(), 7u);
  expect_valid(r.below, 1e-12);
  expect_valid(r.above, 1e-12);
  EXPECT_EQ(r.below.faces()[r.below_cap].plane.normal, n);
  EXPECT_EQ(r.above.faces()[r.above_cap].plane.normal, -n);
}

TEST(Split, PlaneThroughDiagonalEdgesGivesTwoPrisms) {
  const Polyhedron cube = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  const Vec3 n = Vec3(1, -1, 0).normalized();
  const SplitResult r = split(cube, Plane{n, 0.0}, 1e-12);
  ASSERT_TRUE(r.was_cut());
  EXPECT_NEAR(r.below.volume(), 0.5, 1e-15);
  EXPECT_NEAR(r.above.volume(), 0.5, 1e-15);
  EXPECT_EQ(r.below.vertices().size(), 6u);
  EXPECT_EQ(r.below.faces().size(), 5u);
  expect_valid(r.below, 1e-12);
  expect_valid(r.above, 1e-12);
}

TEST(Split, PlaneTouchingVertexEdgeOrFaceDoesNotCut) {
  const Polyhedron cube = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  const double tol = 1e-9;
  const Vec3 n = Vec3(1, 1, 1).normalized();
  EXPECT_FALSE(split(cube, Plane{n, 0.0}, tol).was_cut());                           // through vertex 0
  EXPECT_FALSE(split(cube, Plane{Vec3(1, 1, 0).normalized(), 0.0}, tol).was_cut());  // through an edge
  EXPECT_FALSE(split(cube, Plane{Vec3::UnitZ(), 1.0}, tol).was_cut());               // through a face
  EXPECT_FALSE(split(cube, Plane{Vec3::UnitZ(), 1.0 - 0.5 * tol}, tol).was_cut());   // within tolerance of a face
  const SplitResult r = split(cube, Plane{Vec3::UnitZ(), 1.0}, tol);
  EXPECT_TRUE(r.above.empty());
  EXPECT_NEAR(r.below.volume(), 1.0, 1e-15);
}

TEST(Split, PlaneWithinToleranceOfVertexSnapsToIt) {
  // Offsetting the vertex plane by half the tolerance gives the same topology as the exact plane.
  const Polyhedron cube = Polyhedron::box(Vec3::Zero(), Vec3::Ones());
  const double tol = 1e-9;
  const Vec3 n = Vec3(1, 1, 0.5).normalized();
  const double d = n.dot(Vec3(1, 0, 0));
  for (double shift : {-0.5 * tol, 0.0, 0.5 * tol}) {
    const SplitResult r = split(cube, Plane{n, d + shift}, tol);
    ASSERT_TRUE(r.was_cut());
    EXPECT_EQ(r.below.vertices().size() + r.above.vertices().size(), 14u) << shift;
    expect_valid(r.below, tol);
    expect_valid(r.above, tol);
    EXPECT_NEAR(r.below.volume() + r.above.volume(), 1.0, 1e-14);
  }
}

TEST(Classify, ExactFallbackAgreesWithExactSign) {
  const Plane p{Vec3(0.6, 0.8, 0.0), 0.0};
  // A point whose float distance is at the noise level of the tolerance band edge.
  const double tol = 1e-9;
  EXPECT_EQ(classify(Vec3(0, 0, 0), p, tol), 0);
  EXPECT_EQ(classify(Vec3(1e-8, 0, 0), p, tol), 1);
  EXPECT_EQ(classify(Vec3(-1e-8, 0, 0), p, tol), -1);
  // 0.6 * 0.8 - 0.8 * 0.6 is exactly 0 with the doubles nearest 0.6 and 0.8; with tol = 0 the float
  // test is ambiguous and the exact path decides.
  EXPECT_EQ(classify(Vec3(0.8, -0.6, 0.0), p, 0.0), 0);
  EXPECT_EQ(classify(Vec3(0.8, -0.6, 1e-300), p, 0.0), 0);
  EXPECT_EQ(classify(Vec3(std::nextafter(0.8, 1.0), -0.6, 0.0), p, 0.0), 1);
}

TEST(Polygon, DiscOverlapClosedForms) {
  const std::vector<Vec3> sq = {Vec3(-5, -5, 0), Vec3(5, -5, 0), Vec3(5, 5, 0), Vec3(-5, 5, 0)};
  EXPECT_NEAR(polygon_disc_overlap(sq, Vec3::Zero(), 2.0), kPi * 4.0, 1e-12);  // disc inside
  EXPECT_NEAR(polygon_disc_overlap(sq, Vec3::Zero(), 100.0), 100.0, 1e-11);    // square inside
  // Disc of radius 2 centred 1 m from the edge x = 5: area inside = pi r^2 - segment, segment area
  // r^2 acos(d/r) - d sqrt(r^2 - d^2) with d = 1.
  const double seg = 4.0 * std::acos(0.5) - std::sqrt(3.0);
  EXPECT_NEAR(polygon_disc_overlap(sq, Vec3(4, 0, 0), 2.0), 4.0 * kPi - seg, 1e-12);
  const std::vector<Vec3> tri = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(0, 10, 0)};
  EXPECT_NEAR(polygon_polygon_overlap(sq, tri, Vec3::UnitZ()), 25.0, 1e-12);  // the quadrant [0,5]^2
  // [0,5]^2 minus the corner x + y > 6 (a right triangle with legs 4): 25 - 8.
  const std::vector<Vec3> tri6 = {Vec3(0, 0, 0), Vec3(6, 0, 0), Vec3(0, 6, 0)};
  EXPECT_NEAR(polygon_polygon_overlap(sq, tri6, Vec3::UnitZ()), 17.0, 1e-12);
}

}  // namespace
}  // namespace talus::blocks

namespace talus::blocks {
namespace {

// Planes through 1, 2 or 3 vertices of random convex polyhedra (so exactly through vertices, edges,
// faces and diagonals): every piece valid by both checks, volume conserved to 1e-12 relative
// (rounding of the new vertices only), nothing cut when the plane only touches.
TEST(Split, RandomPlanesThroughVerticesEdgesAndFaces) {
  Rng rng(99);
  const double tol = 1e-9;
  int cuts = 0, touches = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec3> pts;
    for (int k = 0; k < 12; ++k) pts.push_back(Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * 10.0);
    const Polyhedron p = Polyhedron::from_points(pts, tol);
    ASSERT_EQ(p.validate(tol), "");
    const auto& V = p.vertices();
    const int a = int(rng.uniform() * V.size()), b = int(rng.uniform() * V.size()), c = int(rng.uniform() * V.size());
    Vec3 n;
    const int kind = trial % 3;
    if (kind == 0 || a == b) n = rng.unit_vector();                                      // through vertex a
    else if (kind == 1 || c == a || c == b) n = (V[b] - V[a]).cross(rng.unit_vector());  // through a and b
    else n = (V[b] - V[a]).cross(V[c] - V[a]);                                           // through a, b, c
    if (n.norm() < 1e-6) continue;
    n.normalize();
    const SplitResult r = split(p, Plane{n, n.dot(V[a])}, tol);
    if (!r.was_cut()) {
      ++touches;
      const Polyhedron& whole = r.below.empty() ? r.above : r.below;
      EXPECT_EQ(whole.vertices().size(), V.size());
      continue;
    }
    ++cuts;
    for (const Polyhedron* q : {&r.below, &r.above}) {
      ASSERT_EQ(q->validate(tol), "") << trial;
      ASSERT_EQ(test::exact_check(*q, tol), "") << trial;
    }
    EXPECT_NEAR(r.below.volume() + r.above.volume(), p.volume(), 1e-12 * p.volume()) << trial;
    // The vertex the plane passes through is in both parts, not duplicated by a new vertex.
    int copies = 0;
    for (const Polyhedron* q : {&r.below, &r.above})
      for (const Vec3& v : q->vertices()) copies += (v - V[a]).norm() <= tol;
    EXPECT_EQ(copies, 2) << trial;
  }
  EXPECT_GT(cuts, 150);
  EXPECT_GT(touches, 10);
}

}  // namespace
}  // namespace talus::blocks
