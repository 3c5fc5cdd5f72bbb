// Degenerate pairs, persistence of sub-contact ids, spheres and walls against closed forms.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "blocks/cutter.hpp"
#include "contact/narrow_phase.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "support/contact_shapes.hpp"

namespace talus::contact {
namespace {

using test::at;
using test::box_shape;

const ConvexPolyhedron kCube = box_shape(Vec3(0.5, 0.5, 0.5));

Manifold detect(const Shape& a, const Shape& b, NarrowPhaseSettings s = {}) {
  NarrowPhase np(s);
  Manifold m;
  EXPECT_TRUE(np.detect(0, a, 1, b, m));
  EXPECT_EQ(np.counters().failures, 0u);
  return m;
}

void expect_finite(const Manifold& m) {
  EXPECT_TRUE(m.normal.allFinite());
  EXPECT_TRUE(std::isfinite(m.gap));
  EXPECT_TRUE(std::isfinite(m.area));
  for (const SubContact& p : m.points) {
    EXPECT_TRUE(p.point.allFinite());
    EXPECT_TRUE(std::isfinite(p.gap));
  }
}

/// Resultant and moment of a uniform pressure: sum w = area, sum w x = area * centroid of the polygon.
void expect_uniform_pressure_resultant(const Manifold& m, const Vec3& centroid, double area, double tol) {
  double w = 0;
  Vec3 first = Vec3::Zero();
  for (const SubContact& p : m.points) {
    w += p.area;
    first += p.area * p.point;
  }
  EXPECT_NEAR(w, area, tol);
  EXPECT_NEAR(m.area, area, tol);
  EXPECT_LT((first - area * centroid).norm(), tol);
}

TEST(NarrowCases, StackedBoxesCoplanarFacesZeroGap) {
  // b sits exactly on a, shifted 0.3 in x: face-face, zero gap, polygon [-0.2, 0.5] x [-0.5, 0.5] at z = 0.5.
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(0.3, 0, 1.0)));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.normal.z(), 1.0, 1e-15);
  EXPECT_NEAR(m.gap, 0.0, 1e-15);
  ASSERT_EQ(m.points.size(), 4u);
  for (const SubContact& p : m.points) {
    EXPECT_NEAR(p.gap, 0.0, 1e-15);
    EXPECT_NEAR(p.point.z(), 0.5, 1e-15);
  }
  expect_uniform_pressure_resultant(m, Vec3(0.15, 0, 0.5), 0.7, 1e-14);
  // Distinct feature ids.
  std::set<std::uint64_t> ids;
  for (const SubContact& p : m.points) ids.insert(p.feature);
  EXPECT_EQ(ids.size(), 4u);
}

TEST(NarrowCases, FacesParallelWithin1e9Rad) {
  // b tilted by 1e-9 rad about x: still face-face; the sub-contact gaps differ by at most L * 1e-9.
  const Quat q(Eigen::AngleAxisd(1e-9, Vec3::UnitX()));
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(0, 0, 1.0 - 1e-4), q));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.area, 1.0, 1e-8);
  EXPECT_GT(m.normal.z(), 1.0 - 1e-15);
  for (const SubContact& p : m.points) EXPECT_NEAR(p.gap, -1e-4, 1.1e-9);
}

TEST(NarrowCases, ParallelEdgesTouching) {
  // Both cubes turned 45 deg about y: a's top edge and b's bottom edge coincide along y, b shifted 0.3
  // in y. Defined result: two sub-contacts at the ends of the common stretch y in [-0.2, 0.5], zero gap,
  // zero area (a line contact).
  const Quat q(Eigen::AngleAxisd(kPi / 4, Vec3::UnitY()));
  const double h = std::sqrt(0.5);
  const Manifold m = detect(at(kCube, Vec3::Zero(), q), at(kCube, Vec3(0, 0.3, 2 * h), q));
  expect_finite(m);
  ASSERT_EQ(m.points.size(), 2u);
  EXPECT_EQ(m.area, 0.0);
  EXPECT_NEAR(m.gap, 0.0, 1e-15);
  std::vector<double> ys;
  for (const SubContact& p : m.points) {
    EXPECT_NEAR(p.gap, 0.0, 1e-14);
    EXPECT_NEAR(p.point.x(), 0.0, 1e-14);
    EXPECT_NEAR(p.point.z(), h, 1e-14);
    ys.push_back(p.point.y());
  }
  std::sort(ys.begin(), ys.end());
  EXPECT_NEAR(ys[0], -0.2, 1e-14);
  EXPECT_NEAR(ys[1], 0.5, 1e-14);
}

TEST(NarrowCases, VertexExactlyOnFace) {
  // b's body diagonal turned onto -z: its lowest vertex sits exactly on a's top face at (0.1, 0.2, 0.5).
  const Quat q = Quat::FromTwoVectors(Vec3(1, 1, 1).normalized(), -Vec3::UnitZ());
  const double half_diag = std::sqrt(3.0) / 2;
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(0.1, 0.2, 0.5 + half_diag), q));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::VertexFace);
  EXPECT_NEAR(m.normal.z(), 1.0, 1e-12);
  EXPECT_NEAR(m.gap, 0.0, 1e-14);
  ASSERT_EQ(m.points.size(), 1u);
  EXPECT_LT((m.points[0].point - Vec3(0.1, 0.2, 0.5)).norm(), 1e-14);
}

TEST(NarrowCases, HalfOverlap) {
  // b sunk half its height into a: depth 0.5 along z (the lateral depth is 1), full-face polygon.
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(0, 0, 0.5)));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.normal.z(), 1.0, 1e-15);
  EXPECT_NEAR(m.gap, -0.5, 1e-15);
  for (const SubContact& p : m.points) EXPECT_NEAR(p.gap, -0.5, 1e-15);
  expect_uniform_pressure_resultant(m, Vec3(0, 0, 0.25), 1.0, 1e-14);
}

TEST(NarrowCases, SliverBlocksAspect1000) {
  // A 1 x 1 x 0.001 plate, and a 0.001 x 1 x 1 sliver standing on it by its thin face.
  const ConvexPolyhedron plate = box_shape(Vec3(0.5, 0.5, 0.0005));
  const ConvexPolyhedron sliver = box_shape(Vec3(0.0005, 0.5, 0.5));
  const Manifold m = detect(at(plate, Vec3::Zero()), at(sliver, Vec3(0.2, 0, 0.0005 + 0.5 - 1e-6)));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.normal.z(), 1.0, 1e-15);
  EXPECT_NEAR(m.gap, -1e-6, 1e-15);
  expect_uniform_pressure_resultant(m, Vec3(0.2, 0, 0.0005 - 0.5e-6), 0.001, 1e-15);
  // Two plates stacked: face-face over the full 1 m^2.
  const Manifold p = detect(at(plate, Vec3::Zero()), at(plate, Vec3(0, 0, 0.001)));
  EXPECT_EQ(p.type, ContactType::FaceFace);
  EXPECT_NEAR(p.area, 1.0, 1e-12);
  EXPECT_NEAR(p.gap, 0.0, 1e-15);
}

TEST(NarrowCases, GjkLeavesANeedleOfAspect1e13ToTheCommonPlane) {
  // Fuzzer finding (tests/reliability/fuzz_inputs/contact/): a 0.1 m-thin needle 1e12 m long. libccd's
  // EPA has no iteration limit and never met a tolerance below the coordinates' round-off; such a pair
  // is now refused by GJK (-1) and handled by the counted common-plane fallback.
  const ConvexPolyhedron needle = box_shape(Vec3(0.05, 0.05, 0.5e12));
  const Shape a = at(needle, Vec3::Zero()), b = at(kCube, Vec3(0.55 - 1e-3, 0, 0));
  Manifold m;
  NarrowPhaseSettings s;
  s.method = Method::Gjk;
  EXPECT_EQ(polyhedron_polyhedron_gjk(std::get<ConvexPolyhedron>(a), std::get<ConvexPolyhedron>(b), s, m), -1);
  NarrowPhase np(s);
  ASSERT_TRUE(np.detect(0, a, 1, b, m));
  EXPECT_EQ(np.counters().fallbacks, 1u);
  expect_finite(m);
  EXPECT_NEAR(m.normal.x(), 1.0, 1e-15);
  EXPECT_NEAR(m.gap, -1e-3, 1e-9);  // coordinates of 5e11 m: round-off ~1e-4 m on z, not on x
}

TEST(NarrowCases, GjkGivesUpOnALoopingEpaAndFallsBackToTheCommonPlane) {
  // Fuzzer finding 12 (tests/reliability/fuzz_inputs/contact/libccd_epa_loops_on_coplanar_faces), decoded
  // as fuzz/contact.hpp does: two hulls whose faces on the plane x = y overlap, touching at gap 0 (b is
  // moved along (1, 1, 1), which keeps that plane). libccd's EPA cycled between two corners of the flat
  // facet of the Minkowski difference forever; now the support budget ends it and the pair falls back.
  const std::vector<Vec3> pa = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0.375}, {0.25, 0.25, -12.5}, {5.625, 5.625, 5.625}};
  const std::vector<Vec3> pb = {{5.625, -11.625, -12.5},
                                {5.625, 5.625, 5.625},
                                {5.625, 5.625, -12.5},
                                {-12.25, -12.5, -12.5},
                                {-12.5, -12.5, -12.5}};
  const blocks::Polyhedron ba = blocks::Polyhedron::from_points(pa, 1e-9);
  const blocks::Polyhedron bb = blocks::Polyhedron::from_points(pb, 1e-9);
  const Vec3 ca = ba.mass_properties().centroid, cb = bb.mass_properties().centroid;
  const ConvexPolyhedron a = at(ConvexPolyhedron::from_block(ba, ca), ca);
  const ConvexPolyhedron b = at(ConvexPolyhedron::from_block(bb, cb), cb + Vec3(-0.125, -0.125, -0.125));
  NarrowPhaseSettings s;
  s.method = Method::Gjk;
  s.interaction_range = 0;
  Manifold m;
  EXPECT_EQ(polyhedron_polyhedron_gjk(a, b, s, m), -1);  // returns (before the fix: never)
  NarrowPhase np(s);
  ASSERT_TRUE(np.detect(0, a, 1, b, m));
  EXPECT_EQ(np.counters().fallbacks, 1u);
  EXPECT_TRUE(m.fallback);
  expect_finite(m);
  // Coplanar faces: normal (1, -1, 0)/sqrt 2 from a to b and gap 0, up to the round-off of posing
  // 12 m coordinates (~1e-15 m).
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_LT((m.normal - Vec3(1, -1, 0).normalized()).norm(), 1e-12);
  EXPECT_NEAR(m.gap, 0.0, 1e-12);
  // Area: a's face (t, z) = (0.25, -12.5), (5.625, 5.625), (0, 1), (0, 0) clipped by b's triangle z <= t,
  // t <= 5.5, z >= -12.625, where t = x = y, is 49317/1376 in (t, z) (exact rational clip), times sqrt 2 for
  // the in-plane length of t. The tolerance is round-off relative to the 12 m coordinates, with margin.
  const double area = 49317.0 / 1376.0 * std::sqrt(2.0);
  EXPECT_NEAR(m.area, area, 1e-12 * area);
  double weights = 0;
  for (const SubContact& p : m.points) weights += p.area;
  EXPECT_NEAR(weights, area, 1e-12 * area);
}

TEST(NarrowCases, IdenticalBlocksSamePlace) {
  // Defined result: the minimum-depth direction is a tie among all six faces; the first face of a (the
  // -x face of blocks::Polyhedron::box) wins, gap = -width, full-face polygon.
  const Manifold m = detect(at(kCube, Vec3(1, 2, 3)), at(kCube, Vec3(1, 2, 3)));
  expect_finite(m);
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.normal.x(), -1.0, 1e-15);
  EXPECT_NEAR(m.gap, -1.0, 1e-15);
  EXPECT_NEAR(m.area, 1.0, 1e-14);
  EXPECT_EQ(m.points.size(), 4u);
}

TEST(NarrowCases, NonFiniteInputIsAFailureNotACrash) {
  ConvexPolyhedron bad = at(kCube, Vec3::Zero());
  bad.vertices[3].x() = std::numeric_limits<double>::quiet_NaN();
  bad.update_finite();  // the documented step after editing a shape by hand
  NarrowPhase np;
  Manifold m;
  EXPECT_FALSE(np.detect(0, bad, 1, at(kCube, Vec3(0, 0, 1)), m));
  EXPECT_EQ(np.counters().failures, 1u);
  EXPECT_EQ(np.counters().contacts, 0u);
}

TEST(NarrowCases, NonFinitePoseIsAFailureNotACrash) {
  // A body whose pose blew up (NaN position, or a NaN quaternion): posing marks the shape non-finite.
  NarrowPhase np;
  Manifold m;
  ConvexPolyhedron bad;
  kCube.pose_into(Pose{Vec3(0, 0, std::numeric_limits<double>::quiet_NaN()), Quat::Identity()}, bad);
  EXPECT_FALSE(np.detect(0, bad, 1, at(kCube, Vec3(0, 0, 1)), m));
  kCube.pose_into(Pose{Vec3::Zero(), Quat(std::numeric_limits<double>::quiet_NaN(), 0, 0, 1)}, bad);
  EXPECT_FALSE(np.detect(0, at(kCube, Vec3(0, 0, 1)), 1, bad, m));
  EXPECT_EQ(np.counters().failures, 2u);
  EXPECT_EQ(np.counters().contacts, 0u);
}

TEST(NarrowCases, ReversedOrderFlipsNormalAndSwapsIds) {
  const ConvexPolyhedron a = at(kCube, Vec3::Zero()), b = at(kCube, Vec3(0.3, 0.1, 1.0 - 1e-3));
  const Manifold ab = detect(a, b), ba = detect(b, a);
  EXPECT_LT((ab.normal + ba.normal).norm(), 1e-15);
  std::set<std::uint64_t> x, y;
  for (const SubContact& p : ab.points) x.insert(p.feature);
  for (const SubContact& p : ba.points) y.insert(swap_feature_id(p.feature));
  EXPECT_EQ(x, y);
}

TEST(NarrowCases, SlidingBlockKeepsIdsWhileFeaturesStay) {
  // A unit cube (yawed 0.2 rad) slides in x over a 4 m plate whose edge is at x = 2. The id set may change
  // only when one of the cube's bottom vertices crosses that edge.
  const ConvexPolyhedron plate = box_shape(Vec3(2, 2, 0.5));
  const Quat yaw(Eigen::AngleAxisd(0.2, Vec3::UnitZ()));
  std::vector<double> offsets;  // x of the cube's bottom vertices relative to its centre
  for (int k = 0; k < 4; ++k) offsets.push_back((yaw * Vec3(k & 1 ? 0.5 : -0.5, k & 2 ? 0.5 : -0.5, 0)).x());
  const double step = 0.004;
  int changes = 0, expected = 0;
  std::set<std::uint64_t> previous;
  for (int i = 0; i <= 600; ++i) {
    const double x = i * step;
    const Manifold m = detect(at(plate, Vec3::Zero()), at(kCube, Vec3(x, 0.1, 1.0 - 1e-4), yaw));
    ASSERT_EQ(m.type, ContactType::FaceFace);
    std::set<std::uint64_t> ids;
    for (const SubContact& p : m.points) ids.insert(p.feature);
    if (i > 0) {
      changes += ids != previous;
      for (double off : offsets) expected += (x - step + off < 2.0) && (x + off >= 2.0);
    }
    previous = ids;
  }
  EXPECT_EQ(changes, expected);
  // Offsets are +-0.5 (cos 0.2 +- sin 0.2) = +-0.589, +-0.391: the vertex crosses x = 2 at centre
  // x = 2 - offset, so three of them (offsets 0.589, 0.391, -0.391) cross within x <= 2.4.
  EXPECT_EQ(expected, 3);
}

TEST(NarrowCases, SphereSphereClosedForm) {
  Sphere a{0.5, Vec3(0, 0, 0)}, b{0.3, Vec3(0.6, 0.0, 0.0)};
  const Manifold m = detect(a, b);
  EXPECT_EQ(m.type, ContactType::SphereSphere);
  EXPECT_NEAR(m.gap, 0.6 - 0.8, 1e-15);
  EXPECT_LT((m.normal - Vec3::UnitX()).norm(), 1e-15);
  // Midway between the two surfaces: x = (0.5 + 0.3) / 2 along the axis.
  EXPECT_LT((m.points[0].point - Vec3(0.4, 0, 0)).norm(), 1e-15);
  NarrowPhaseSettings s;
  s.interaction_range = 0.05;
  NarrowPhase np(s);
  Manifold out;
  EXPECT_FALSE(np.detect(0, Sphere{0.5, Vec3::Zero()}, 1, Sphere{0.3, Vec3(0.86, 0, 0)}, out));
  EXPECT_TRUE(np.detect(0, Sphere{0.5, Vec3::Zero()}, 1, Sphere{0.3, Vec3(0.84, 0, 0)}, out));
  EXPECT_NEAR(out.gap, 0.04, 1e-15);
}

TEST(NarrowCases, SpherePolyhedronClosedForms) {
  const ConvexPolyhedron box = at(kCube, Vec3::Zero());
  const double r = 0.2, a = 0.1;
  // Face: centre 0.15 above the top face.
  Manifold m = detect(Sphere{r, Vec3(0.1, 0.2, 0.65)}, box);
  EXPECT_EQ(m.type, ContactType::SphereFace);
  EXPECT_NEAR(m.gap, 0.15 - r, 1e-15);
  EXPECT_LT((m.normal + Vec3::UnitZ()).norm(), 1e-15);  // from the sphere to the box
  // Edge: centre at distance a*sqrt(2) from the edge x = z = 0.5.
  m = detect(Sphere{r, Vec3(0.5 + a, 0, 0.5 + a)}, box);
  EXPECT_EQ(m.type, ContactType::SphereEdge);
  EXPECT_NEAR(m.gap, a * std::sqrt(2.0) - r, 1e-15);
  EXPECT_LT((m.normal - Vec3(-1, 0, -1).normalized()).norm(), 1e-15);
  // Vertex: distance a*sqrt(3).
  m = detect(Sphere{r, Vec3::Constant(0.5 + a)}, box);
  EXPECT_EQ(m.type, ContactType::SphereVertex);
  EXPECT_NEAR(m.gap, a * std::sqrt(3.0) - r, 1e-15);
  // Centre inside, 0.1 below the top face: pushed out through it, gap = -(0.1 + r).
  m = detect(Sphere{r, Vec3(0, 0, 0.4)}, box);
  EXPECT_NEAR(m.gap, -0.1 - r, 1e-15);
  EXPECT_LT((m.normal + Vec3::UnitZ()).norm(), 1e-15);
  // Reversed order flips the normal.
  m = detect(box, Sphere{r, Vec3(0.1, 0.2, 0.65)});
  EXPECT_LT((m.normal - Vec3::UnitZ()).norm(), 1e-15);
}

TEST(NarrowCases, WallsClosedForms) {
  const HalfSpace floor{Vec3::UnitZ(), 0.0};
  // Sphere: gap = n.c - d - r.
  Manifold m = detect(floor, Sphere{0.5, Vec3(1, 2, 0.45)});
  EXPECT_EQ(m.type, ContactType::SphereFace);
  EXPECT_NEAR(m.gap, -0.05, 1e-15);
  // Cube resting 0.01 into the floor: face-face, four weights of 1/4 m^2 summing to the face's resultant.
  m = detect(floor, at(kCube, Vec3(0.2, 0.3, 0.49)));
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.gap, -0.01, 1e-15);
  expect_uniform_pressure_resultant(m, Vec3(0.2, 0.3, -0.005), 1.0, 1e-14);
  // Cube tilted about x on its edge: edge-face, two sub-contacts with the same gap.
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitX()));
  const double low = (q * Vec3(0, -0.5, -0.5)).z();  // lowest edge height relative to the centre
  m = detect(floor, at(kCube, Vec3(0, 0, -low - 0.002), q));
  EXPECT_EQ(m.type, ContactType::EdgeFace);
  ASSERT_EQ(m.points.size(), 2u);
  for (const SubContact& p : m.points) EXPECT_NEAR(p.gap, -0.002, 1e-15);
  // Tilted wall: a sphere touching a 30 degree slope.
  const Vec3 n = Vec3(0, -std::sin(kPi / 6), std::cos(kPi / 6));
  m = detect(HalfSpace{n, 1.0}, Sphere{0.25, n * 1.2});
  EXPECT_NEAR(m.gap, 1.2 - 1.0 - 0.25, 1e-15);
  // Polyhedron given first: normal flipped.
  m = detect(at(kCube, Vec3(0, 0, 0.49)), floor);
  EXPECT_LT((m.normal + Vec3::UnitZ()).norm(), 1e-15);
}

TEST(Shapes, TopologyPosingAndBadBlocks) {
  const blocks::Polyhedron block = blocks::Polyhedron::box(Vec3(1, 2, 3), Vec3(3, 3, 7));  // 2 x 1 x 4
  const ConvexPolyhedron s = ConvexPolyhedron::from_block(block, Vec3(2, 2.5, 5));
  const PolyhedronTopology& t = *s.topology;
  EXPECT_EQ(t.edges.size(), 12u);  // Euler: V - E + F = 2 with V = 8, F = 6
  for (const Edge& e : t.edges) EXPECT_NE(e.left, e.right);
  for (int v = 0; v < 8; ++v) EXPECT_EQ(t.vertex_begin[v + 1] - t.vertex_begin[v], 3);
  EXPECT_NEAR(s.min_width, 1.0, 1e-15);
  EXPECT_NEAR(s.radius, std::sqrt(1 + 0.25 + 4), 1e-15);  // half-diagonal of 2 x 1 x 4
  // Posing: a quarter turn about z and a shift; pose_into gives the same as posed.
  Pose p;
  p.position = Vec3(10, 0, 0);
  p.orientation = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));
  const ConvexPolyhedron w = s.posed(p);
  ConvexPolyhedron w2;
  s.pose_into(p, w2);
  const blocks::Aabb b = w.bounds();
  EXPECT_LT((b.min - Vec3(9.5, -1, -2)).norm(), 1e-14);  // x-extent 1 (was y), y-extent 2 (was x)
  EXPECT_LT((b.max - Vec3(10.5, 1, 2)).norm(), 1e-14);
  for (std::size_t f = 0; f < w.face_normals.size(); ++f) {
    EXPECT_EQ(w.face_normals[f], w2.face_normals[f]);
    for (int k = t.face_begin[f]; k < t.face_begin[f + 1]; ++k)  // every vertex on its face plane
      EXPECT_NEAR(w.face_normals[f].dot(w.vertices[t.face_vertex[k]]), w.face_offsets[f], 1e-14);
  }
  // Walls: posing moves the plane; an axis-aligned wall is bounded on one side.
  const Shape wall = posed(Shape(HalfSpace{Vec3::UnitZ(), 1.0}), p);
  EXPECT_NEAR(std::get<HalfSpace>(wall).offset, 1.0, 1e-15);  // shift along x does not move z = 1
  EXPECT_EQ(bounds(wall).max.z(), 1.0);
  EXPECT_TRUE(std::isinf(bounds(wall).min.z()));
  // A block with a face missing is not closed: InputError, not a crash.
  blocks::Polyhedron open = block;
  open.faces().pop_back();
  EXPECT_THROW(ConvexPolyhedron::from_block(open, Vec3::Zero()), InputError);
}

TEST(NarrowCases, SettingsSpellings) {
  Method m;
  EXPECT_TRUE(parse_method("gjk", m));
  EXPECT_EQ(m, Method::Gjk);
  EXPECT_FALSE(parse_method("epa", m));
  BroadPhaseKind k;
  EXPECT_TRUE(parse_broad_phase("aabb_tree", k));
  EXPECT_EQ(k, BroadPhaseKind::DynamicAabbTree);
  FallbackPolicy f;
  EXPECT_TRUE(parse_fallback("none", f));
  EXPECT_EQ(f, FallbackPolicy::None);
}

}  // namespace
}  // namespace talus::contact

namespace talus::contact {
namespace {

TEST(NarrowCases, SubContactIdsAreUniqueInEveryManifoldOfACutMass) {
  // A 3 m cube cut by three orthogonal joint sets into 27 exactly touching unit cubes: face, edge and corner
  // neighbours, coplanar faces touching along an edge (two-vertex contact polygons: both ends once had
  // the same id) and at a point. Also with the blocks turned and shifted by up to 1e-12 ... 1e-6 m/rad.
  blocks::ModelSettings ms;
  ms.domain.type = "box";
  ms.domain.min = Vec3::Zero();
  ms.domain.max = Vec3::Constant(3.0);
  ms.joint_sets.resize(3);
  const double dips[3][2] = {{0.0, 0.0}, {90.0, 0.0}, {90.0, 90.0}};
  for (int k = 0; k < 3; ++k) {
    ms.joint_sets[std::size_t(k)].dip = dips[k][0];
    ms.joint_sets[std::size_t(k)].dip_direction = dips[k][1];
    ms.joint_sets[std::size_t(k)].spacing = 1.0;
    ms.joint_sets[std::size_t(k)].origin = Vec3::Zero();
  }
  const blocks::Model model = blocks::cut(ms, 1);
  ASSERT_EQ(model.blocks.size(), 27u);
  for (const double amp : {0.0, 1e-12, 1e-9, 1e-6}) {
    Rng rng(11);
    std::vector<ConvexPolyhedron> w;
    for (const blocks::Polyhedron& b : model.blocks) {
      const Vec3 c = b.mass_properties().centroid;
      const Quat q(Eigen::AngleAxisd(amp * rng.uniform(-1.0, 1.0), rng.unit_vector()));
      w.push_back(ConvexPolyhedron::from_block(b, c).posed(Pose{c + amp * rng.unit_vector(), q}));
    }
    NarrowPhase np;
    int contacts = 0, edge_stretches = 0;
    for (int i = 0; i < 27; ++i)
      for (int j = i + 1; j < 27; ++j) {
        Manifold m;
        if (!np.detect(i, w[std::size_t(i)], j, w[std::size_t(j)], m)) continue;
        ++contacts;
        edge_stretches += m.type == ContactType::EdgeFace;
        std::set<std::uint64_t> ids;
        for (const SubContact& p : m.points)
          EXPECT_TRUE(ids.insert(p.feature).second) << "amp " << amp << " pair " << i << " " << j;
      }
    // 54 face, 72 edge and 32 corner neighbours touch exactly; a perturbation opens gaps at most edge and
    // corner ties (these draws keep 60 or more contacts).
    EXPECT_GE(contacts, 54) << amp;
    if (amp == 0.0) {
      EXPECT_EQ(contacts, 54 + 72 + 32);
      EXPECT_EQ(edge_stretches, 72);  // every edge neighbour touches along an edge stretch
    }
  }
}

// Area weights (vertex_area_weights): sum = area and first moment = area x centroid (a uniform pressure's
// resultant and moment), independent of which vertex comes first, and continuous when a vertex splits in two
// (blocks cut from one volume meet corner to corner, so their contact polygons gain and lose vertices within
// the clipping tolerance from one step to the next). With the earlier fan from vertex 0, a rectangle got
// 1/3, 1/6, 1/3, 1/6 of its area, and a start one vertex on moved each weight by 1/6 of the area.
TEST(AreaWeights, AreSymmetricFirstMomentExactAndContinuous) {
  using V2 = Eigen::Vector2d;
  const std::vector<V2> pentagon = {V2(0, 0), V2(4, 0), V2(5, 2), V2(2, 4), V2(-1, 2)};
  std::vector<double> w;
  const double area = vertex_area_weights(pentagon, w);
  // Shoelace area and centroid of the pentagon.
  double a2 = 0;
  V2 c = V2::Zero();
  for (std::size_t i = 0; i < pentagon.size(); ++i) {
    const V2& p = pentagon[i];
    const V2& q = pentagon[(i + 1) % pentagon.size()];
    const double cr = p.x() * q.y() - p.y() * q.x();
    a2 += cr;
    c += cr * (p + q);
  }
  c /= 3 * a2;
  EXPECT_NEAR(area, 0.5 * a2, 1e-14 * area);
  double sum = 0;
  V2 moment = V2::Zero();
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_GT(w[i], 0.0);
    sum += w[i];
    moment += w[i] * pentagon[i];
  }
  EXPECT_NEAR(sum, area, 1e-14 * area);
  EXPECT_LT((moment / area - c).norm(), 1e-14 * 5);
  // Cyclic start: the same weight per vertex (to rounding).
  for (std::size_t k = 1; k < pentagon.size(); ++k) {
    std::vector<V2> turned(pentagon.begin() + static_cast<std::ptrdiff_t>(k), pentagon.end());
    turned.insert(turned.end(), pentagon.begin(), pentagon.begin() + static_cast<std::ptrdiff_t>(k));
    std::vector<double> wt;
    vertex_area_weights(turned, wt);
    for (std::size_t i = 0; i < pentagon.size(); ++i) EXPECT_NEAR(wt[i], w[(i + k) % pentagon.size()], 1e-14 * area);
  }
  // A rectangle: a quarter of the area at each corner.
  std::vector<double> wr;
  vertex_area_weights({V2(0, 0), V2(3, 0), V2(3, 1), V2(0, 1)}, wr);
  for (double x : wr) EXPECT_NEAR(x, 0.75, 1e-15);
  // Vertex 2 split into two 1e-12 apart: the two share its weight, the others keep theirs.
  std::vector<V2> split = pentagon;
  split.insert(split.begin() + 3, pentagon[2] + V2(-1e-12, 1e-12));
  std::vector<double> ws;
  vertex_area_weights(split, ws);
  EXPECT_NEAR(ws[2] + ws[3], w[2], 1e-11 * area);
  EXPECT_NEAR(ws[0], w[0], 1e-11 * area);
  EXPECT_NEAR(ws[4], w[3], 1e-11 * area);
  // Fewer than three vertices: no area, no weights.
  std::vector<double> w2;
  EXPECT_EQ(vertex_area_weights({V2(0, 0), V2(1, 0)}, w2), 0.0);
  EXPECT_EQ(w2, std::vector<double>({0.0, 0.0}));
}

}  // namespace
}  // namespace talus::contact
