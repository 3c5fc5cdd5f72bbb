// Manifold::normal_margin: the lead of the chosen common-plane axis over the best axis with another
// normal, by hand on unit cubes (separation along a face axis = distance between the two supporting
// planes, negative = overlap of the projections).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "contact/narrow_phase.hpp"
#include "core/rng.hpp"
#include "shapes.hpp"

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
  // (as in the 15^3 mass of bench/engine/scene_rock_mass.hpp) and turned by up to 5e-12 rad, b shifted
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
    const Manifold m = detect(at(kCube, base, tiny_turn()), at(kCube, base + Vec3(1, 1, 1 - 1e-5) + offset, tiny_turn()), 2e-3);
    worst = std::max(worst, m.normal_margin);
    EXPECT_GT(m.gap, -1.1e-5) << trial;  // never deeper than the z overlap
  }
  std::printf("worst normal margin of 2000 corner pairs: %.3e m\n", worst);
  EXPECT_LT(worst, 5e-5);
}

TEST(NormalMargin, SpheresAndWallsHaveNoCompetingNormal) {
  const Manifold ss = detect(Sphere{.radius = 0.5, .center = Vec3::Zero()}, Sphere{.radius = 0.5, .center = Vec3(0.9, 0, 0)});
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
