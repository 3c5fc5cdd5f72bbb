// Manifold::normal_margin: the lead of the chosen common-plane axis over the best axis with another
// normal, by hand on unit cubes (separation along a face axis = distance between the two supporting
// planes, negative = overlap of the projections).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "blocks/polyhedron.hpp"
#include "contact/narrow_phase.hpp"
#include "core/rng.hpp"
#include "support/contact_shapes.hpp"

namespace talus::contact {
namespace {

using test::at;
using test::box_shape;

const ConvexPolyhedron kCube = box_shape(Vec3(0.5, 0.5, 0.5));

/// `range`: interaction range [m] (the engine's 2 d with a geometry update distance d).
Manifold detect(const Shape& a, const Shape& b, double range = 0.0) {
  NarrowPhaseSettings s;
  s.track_normal_margin = true;
  s.interaction_range = range;
  NarrowPhase np(s);
  Manifold m;
  EXPECT_TRUE(np.detect(0, a, 1, b, m));
  return m;
}

TEST(NormalMargin, UntrackedMarginIsZero) {
  // Without track_normal_margin (the default, and the engine's with d = 0) polyhedra report 0: a kept
  // pair would be re-detected at the first motion, never trusted on an unknown margin.
  NarrowPhase np;
  Manifold m;
  ASSERT_TRUE(np.detect(0, at(kCube, Vec3::Zero()), 1, at(kCube, Vec3(0.3, 0, 1.0 - 1e-4)), m));
  EXPECT_EQ(m.normal_margin, 0.0);
}

TEST(NormalMargin, CubesSharingAnEdgeAreATie) {
  // b at (1, 1, 0): separation 0 along x and along y; either is a valid normal, margin 0.
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(1, 1, 0)));
  EXPECT_NEAR(m.gap, 0.0, 1e-15);
  EXPECT_EQ(m.normal_margin, 0.0);
}

TEST(NormalMargin, CubesSharingACornerAreATie) {
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(1, 1, 1)));
  EXPECT_NEAR(m.gap, 0.0, 1e-15);
  EXPECT_EQ(m.normal_margin, 0.0);
}

TEST(NormalMargin, NearEdgeContactLeadsByTheOffset) {
  // b at (1, 0.99, 0): separation 0 along x, -0.01 along y: x wins by 0.01 m.
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(1, 0.99, 0)));
  EXPECT_NEAR(m.normal.x(), 1.0, 1e-15);
  EXPECT_NEAR(m.normal_margin, 0.01, 1e-14);
}

TEST(NormalMargin, StackedFacesLeadByTheLateralOverlap) {
  // b on a, overlapping 1e-4 m, shifted 0.3 m in x: separation -1e-4 along z; along x the projections
  // overlap by 0.7 m (sep -0.7), along y by 1 m (sep -1). Margin = 0.7 - 1e-4.
  const Manifold m = detect(at(kCube, Vec3::Zero()), at(kCube, Vec3(0.3, 0, 1.0 - 1e-4)));
  EXPECT_EQ(m.type, ContactType::FaceFace);
  EXPECT_NEAR(m.normal.z(), 1.0, 1e-15);
  EXPECT_NEAR(m.normal_margin, 0.7 - 1e-4, 1e-13);
}

TEST(NormalMargin, NearlyParallelEdgesDoNotBringASeparationTheyDoNotHave) {
  // Corner neighbours of a settling cut mass, where the blocks are turned only by rounding: b is a's
  // diagonal neighbour at (+1, +1, +1), sunk 10 um into a's top plane, both at coordinates of about 10 m
  // (as in the 15^3 mass of tests/support/rock_mass.hpp) and turned by up to 5e-12 rad, b shifted
  // by up to 1e-11 m sideways. The true separations are about 0 along x and y and -10 um along z, so the
  // margin is 10 um at most. Parallel edges of the two cubes then differ in direction by about 1e-12,
  // just above the parallel cut-off of the edge axes, and their cross product points anywhere in the
  // plane normal to them (the vertices' rounding at 10 m is 2e-15): an edge pair whose Gauss-map arcs
  // meet at an end passed the crossing test by rounding, and its axis, tilted by up to 1e-3, carried the
  // edge formula's separation tilt x 1 m. Before the fix the worst margin here was 0.9 mm (the same as
  // the kept vertical vertex contact that carried 8 kN in the 15^3 mass); after, 2.3e-11. Bound 5e-5 m:
  // above any true margin of this geometry (at most the 10 um z overlap), 18x below the failure.
  Rng rng(7);
  const auto tiny_turn = [&] {
    const Vec3 axis = Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)).normalized();
    return Quat(Eigen::AngleAxisd(rng.uniform(0, 5e-12), axis));
  };
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 base(10.5, 9.5, 5.5), offset(rng.uniform(-1e-11, 1e-11), rng.uniform(-1e-11, 1e-11), 0.0);
    // Interaction range 2 mm, as the engine's with d = 1 mm.
    const Manifold m =
        detect(at(kCube, base, tiny_turn()), at(kCube, base + Vec3(1, 1, 1 - 1e-5) + offset, tiny_turn()), 2e-3);
    worst = std::max(worst, m.normal_margin);
    EXPECT_GT(m.gap, -1.1e-5) << trial;  // never deeper than the z overlap
  }
  std::printf("worst normal margin of 2000 corner pairs: %.3e m\n", worst);
  EXPECT_LT(worst, 5e-5);
}

TEST(NormalMargin, NearlyParallelEdgesDoNotSeparateASlidingBlockFromItsPlate) {
  // A pose of the engine's inclined-plane scene (tests/support/engine_scenes.hpp, slope_scene: a 1 m cube on an
  // 8 x 3 x 1 m plate, both turned by 30 deg about y), taken from a run where the cube had slid 0.17 m and
  // its orientation had drifted by about 1e-11 rad; the vertices are the posed ones, bit for bit. The
  // cube's bottom edges are parallel to the plate's top edges within rounding, their cross product is an
  // axis set by rounding, and the edge formula along it gives a separation of +0.36 mm where the supports
  // give -0.95 mm (with these face planes, recomputed from the vertices). Before the supports decided such
  // an axis also against the interaction range, the narrow phase reported the overlapping pair separated
  // (97 times in that run): the cube lost its contact for a step, and the kick set it rocking, 65 percent
  // short of the closed-form slide.
  const std::vector<Vec3> plate_vertices = {Vec3(-0x1.fb67ae8584cabp+1, -0x1.7ffffffffffffp+0, 0x1.224c28bd3d9a8p+0),
                                            Vec3(0x1.7b67ae8584cadp+1, -0x1.7ffffffffffffp+0, -0x1.6ed9eba161329p+1),
                                            Vec3(-0x1.fb67ae8584cabp+1, 0x1.7ffffffffffffp+0, 0x1.224c28bd3d9a8p+0),
                                            Vec3(0x1.7b67ae8584cadp+1, 0x1.7ffffffffffffp+0, -0x1.6ed9eba161329p+1),
                                            Vec3(-0x1.bb67ae8584cabp+1, -0x1.7ffffffffffffp+0, 0x1.ffffffffffffep+0),
                                            Vec3(0x1.bb67ae8584cacp+1, -0x1.7ffffffffffffp+0, -0x1.ffffffffffffdp+0),
                                            Vec3(-0x1.bb67ae8584cabp+1, 0x1.7ffffffffffffp+0, 0x1.ffffffffffffep+0),
                                            Vec3(0x1.bb67ae8584cacp+1, 0x1.7ffffffffffffp+0, -0x1.ffffffffffffdp+0)};
  const std::vector<Vec3> cube_vertices = {Vec3(-0x1.026a9f6b3370ep+1, -0x1.fffffffffcd44p-2, 0x1.2a63b7202a918p+0),
                                           Vec3(-0x1.2721ee77283ebp+0, -0x1.0000000000a3cp-1, 0x1.54c59afde0b65p-1),
                                           Vec3(-0x1.026a9f6b32f58p+1, 0x1.000000000195dp-1, 0x1.2a63b7202a031p+0),
                                           Vec3(-0x1.2721ee7727481p+0, 0x1.fffffffffeb86p-2, 0x1.54c59afddf997p-1),
                                           Vec3(-0x1.84d455352cab5p+0, -0x1.fffffffffcd42p-2, 0x1.040b83bfb49a4p+1),
                                           Vec3(-0x1.4e4209abdc108p-1, -0x1.0000000000a3bp-1, 0x1.88161dde2efe3p+0),
                                           Vec3(-0x1.84d455352bb4bp+0, 0x1.000000000195ep-1, 0x1.040b83bfb453p+1),
                                           Vec3(-0x1.4e4209abda234p-1, 0x1.fffffffffeb88p-2, 0x1.88161dde2e6fcp+0)};
  const Vec3 plate_centre(-0x1.0000000000003p-2, 0x1.5555555555554p-57, -0x1.bb67ae8584ca9p-2);
  const Vec3 cube_centre(-0x1.55fb21d629f9bp+0, 0x1.e4306b3157274p-43, 0x1.593cea7f2c80ap+0);
  const auto shape = [](const std::vector<Vec3>& vertices, const Vec3& centre) {
    // The box topology of blocks::Polyhedron::box (vertex k at lo/hi by the bits of k); planes from the loops.
    const blocks::Polyhedron box = blocks::Polyhedron::box(Vec3::Zero(), Vec3::Ones());
    std::vector<blocks::Face> faces = box.faces();
    for (blocks::Face& f : faces) {
      const Vec3& p0 = vertices[std::size_t(f.loop[0])];
      f.plane.normal =
          (vertices[std::size_t(f.loop[1])] - p0).cross(vertices[std::size_t(f.loop[3])] - p0).normalized();
      f.plane.offset = f.plane.normal.dot(p0);
    }
    // World vertices as posed (reference point 0), with the posed centre.
    ConvexPolyhedron c = ConvexPolyhedron::from_block(blocks::Polyhedron(vertices, faces), Vec3::Zero());
    c.center = centre;
    c.radius = 0.0;
    for (const Vec3& v : c.vertices) c.radius = std::max(c.radius, (v - centre).norm());
    c.update_finite();
    return c;
  };
  const ConvexPolyhedron plate = shape(plate_vertices, plate_centre), cube = shape(cube_vertices, cube_centre);
  NarrowPhase np;
  Manifold m;
  ASSERT_TRUE(np.detect(0, plate, 1, cube, m));
  EXPECT_EQ(m.type, ContactType::FaceFace);
  // The exact reference (CGAL hull of the Minkowski difference) gives the penetration depth; the common
  // plane must agree to rounding (1e-12 of the 4 m coordinates, with margin).
  Manifold exact;
  ASSERT_TRUE(polyhedron_polyhedron_exact(plate, cube, NarrowPhaseSettings{}, exact));
  std::printf("sliding cube on its plate: gap %.3e m, exact %.3e m\n", m.gap, exact.gap);
  EXPECT_LT(m.gap, 0.0);  // overlapping, as the supports say along every axis
  EXPECT_NEAR(m.gap, exact.gap, 1e-11);
}

TEST(NormalMargin, SpheresAndWallsHaveNoCompetingNormal) {
  const Manifold ss =
      detect(Sphere{.radius = 0.5, .center = Vec3::Zero()}, Sphere{.radius = 0.5, .center = Vec3(0.9, 0, 0)});
  EXPECT_TRUE(std::isinf(ss.normal_margin));
  const Manifold wall = detect(HalfSpace{Vec3::UnitZ(), 0.0}, at(kCube, Vec3(0.2, 0, 0.5 - 1e-4)));
  EXPECT_TRUE(std::isinf(wall.normal_margin));
  // A sphere whose centre is inside a cube, 0.1 m below the top face and 0.3 m from the nearest other
  // face: the top face leads by 0.2 m.
  const Manifold inside = detect(Sphere{.radius = 0.2, .center = Vec3(0.2, 0, 0.4)}, at(kCube, Vec3::Zero()));
  EXPECT_NEAR(inside.normal_margin, 0.2, 1e-14);
}

}  // namespace
}  // namespace talus::contact
