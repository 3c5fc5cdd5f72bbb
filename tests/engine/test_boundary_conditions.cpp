// Boundary conditions of cut models (docs/cases/engine.md, [boundary_conditions]): roller blocks move as
// the constraint says (closed forms of a free block held in a plane), and the face and block rules give
// the counts a hand count of a 3 x 3 x 3 cube gives.
#include <gtest/gtest.h>

#include <cmath>

#include "blocks/cutter.hpp"
#include "core/error.hpp"
#include "engine/boundary_conditions.hpp"
#include "engine/scene.hpp"
#include "engine/world.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

/// A free 1 x 2 x 3 m box (density 1000) at the origin, held by rollers on faces with `normals`.
World roller_box(const Vec3& gravity, std::vector<Vec3> normals) {
  World w(gravity);
  BodyDefinition d;
  d.shape = blocks::Polyhedron::box(Vec3(-0.5, -1.0, -1.5), Vec3(0.5, 1.0, 1.5));
  d.density = 1000.0;
  d.roller_normals = std::move(normals);
  w.add_body(d);
  return w;
}

}  // namespace

// One roller normal x: gravity (3, 1, -9.81) moves the block only in y and z, at the closed form of a
// constant acceleration (the leapfrog is exact for it: 1e-12 relative); the roller takes the x part.
TEST(Roller, TranslatesOnlyAlongTheHeldPlane) {
  World w = roller_box(Vec3(3.0, 1.0, -9.81), {Vec3::UnitX()});
  ASSERT_TRUE(w.roller(0));
  for (int k = 0; k < 1000; ++k) w.step(1e-3);
  const double t = w.time();
  const Vec3 u = w.displacement(0);
  EXPECT_EQ(u.x(), 0.0);
  EXPECT_NEAR(u.y(), 0.5 * 1.0 * t * t, 1e-12 * t * t);
  EXPECT_NEAR(u.z(), -0.5 * 9.81 * t * t, 1e-12 * 9.81 * t * t);
  EXPECT_EQ(w.rotation_angle(0), 0.0);
  // Ledger: the roller's reaction does no work; gravity work (only its y and z part) is the kinetic energy.
  EXPECT_LT(std::abs(w.energy().balance_error()), 1e-12);
  // (the ledger's kinetic energy is that of the last half-step velocity, g (t - dt/2))
  const double v = t - 0.5e-3;
  EXPECT_NEAR(w.energy().gravity, 0.5 * 6000.0 * (1.0 + 9.81 * 9.81) * v * v, 1e-9 * w.energy().gravity);
}

// A torque (2, 3, 5) N m on the same block turns it about x only, the allowed axis: angle T_x t^2 / (2 I_xx)
// with I_xx = m (2^2 + 3^2) / 12 (exact for a constant torque, 1e-9); two roller normals stop every rotation.
TEST(Roller, TurnsOnlyAboutTheHeldNormal) {
  World w = roller_box(Vec3::Zero(), {Vec3::UnitX()});
  w.set_applied_torque(0, Vec3(2.0, 3.0, 5.0));
  for (int k = 0; k < 1000; ++k) w.step(1e-3);
  const double t = w.time(), m = 6000.0, i_xx = m * (4.0 + 9.0) / 12.0;
  const Quat r = w.rotation_since_start(0);
  const double angle = 2.0 * std::atan2(r.vec().norm(), r.w());
  EXPECT_NEAR(angle, 2.0 * t * t / (2.0 * i_xx), 1e-9 * angle);
  EXPECT_NEAR(std::abs(r.vec().normalized().x()), 1.0, 1e-12);
  EXPECT_NEAR(w.angular_velocity(0).x(), 2.0 * (t - 0.5e-3) / i_xx, 1e-9 * 2.0 * t / i_xx);  // half step
  EXPECT_EQ(w.displacement(0).norm(), 0.0);

  World two = roller_box(Vec3(3.0, 1.0, -9.81), {Vec3::UnitX(), Vec3::UnitY()});
  two.set_applied_torque(0, Vec3(2.0, 3.0, 5.0));
  for (int k = 0; k < 100; ++k) two.step(1e-3);
  EXPECT_EQ(two.rotation_angle(0), 0.0);
  EXPECT_EQ(two.displacement(0).x(), 0.0);
  EXPECT_EQ(two.displacement(0).y(), 0.0);
  EXPECT_LT(two.displacement(0).z(), 0.0);
}

namespace {

/// A 3 m cube cut by three persistent sets 1 m apart into 27 unit blocks.
blocks::Model cube27(blocks::DomainSettings& domain) {
  blocks::ModelSettings s;
  s.domain.min = Vec3::Zero();
  s.domain.max = Vec3::Constant(3.0);
  s.cut.min_volume = 0.0;
  for (const auto& [dip, dd] : {std::pair{0.0, 0.0}, std::pair{90.0, 90.0}, std::pair{90.0, 0.0}}) {
    blocks::JointSetSettings j;
    j.dip = dip;
    j.dip_direction = dd;
    j.spacing = 1.0;
    j.origin = Vec3::Constant(1.0);
    s.joint_sets.push_back(j);
  }
  domain = s.domain;
  return blocks::cut(s, 1);
}

int block_at(const blocks::Model& m, const Vec3& c) {
  for (std::size_t i = 0; i < m.blocks.size(); ++i)
    if ((m.blocks[i].mass_properties().centroid - c).norm() < 1e-9) return int(i);
  return -1;
}

}  // namespace

// Default rules on the 27 unit cubes: the 9 on the base fixed; the 16 others with a side face rollers; the
// centre blocks of the middle and top layers free. Per rule, the faces on each face of the cube (9) and the
// blocks it decided (base 9; each side 6 above the base; top 9 free). Block rules then fix the centre block
// and free the base layer.
TEST(BoundaryConditions, FaceAndBlockRulesOfACubeByHand) {
  blocks::DomainSettings domain;
  const blocks::Model m = cube27(domain);
  ASSERT_EQ(m.blocks.size(), 27u);
  BoundaryConditionSettings bc;
  BlockConditions c = assign_boundary_conditions(m, domain, bc);
  EXPECT_EQ(c.count_fixed(), 9);
  EXPECT_EQ(c.count_rollers(), 16);
  ASSERT_EQ(c.rules.size(), 6u);  // base, top, west, east, south, north
  for (const BlockConditions::RuleCount& r : c.rules) {
    EXPECT_EQ(r.faces, 9) << r.rule;
    EXPECT_EQ(r.blocks, r.rule == "base" || r.rule == "top" ? 9 : 6) << r.rule;
    EXPECT_EQ(r.action, r.rule == "base" ? "fixed" : r.rule == "top" ? "free" : "roller") << r.rule;
  }
  const int corner = block_at(m, Vec3(0.5, 0.5, 1.5)), centre = block_at(m, Vec3(1.5, 1.5, 1.5));
  ASSERT_GE(corner, 0);
  ASSERT_GE(centre, 0);
  EXPECT_EQ(c.roller_normals[static_cast<std::size_t>(corner)].size(), 2u);  // west and south
  EXPECT_TRUE(c.roller_normals[static_cast<std::size_t>(centre)].empty());
  EXPECT_EQ(c.fixed_by[static_cast<std::size_t>(block_at(m, Vec3(1.5, 1.5, 0.5)))],
            "boundary_conditions.base = \"fixed\" (default)");

  // Sides fixed by option: 9 + 16 fixed.
  bc.rule[static_cast<int>(blocks::DomainSurface::West)] = FaceRule::Fixed;
  bc.rule[static_cast<int>(blocks::DomainSurface::East)] = FaceRule::Fixed;
  bc.rule[static_cast<int>(blocks::DomainSurface::South)] = FaceRule::Fixed;
  bc.rule[static_cast<int>(blocks::DomainSurface::North)] = FaceRule::Fixed;
  EXPECT_EQ(assign_boundary_conditions(m, domain, bc).count_fixed(), 25);

  BoundaryConditionSettings rules;
  rules.blocks.push_back({{centre}, std::nullopt, std::nullopt, true, "boundary_conditions.blocks[0]"});
  rules.blocks.push_back({{}, Vec3(0, 0, 0), Vec3(3, 3, 1), false, "boundary_conditions.blocks[1]"});
  c = assign_boundary_conditions(m, domain, rules);
  EXPECT_EQ(c.count_fixed(), 1);
  EXPECT_EQ(c.fixed_by[static_cast<std::size_t>(centre)], "boundary_conditions.blocks[0] (fix)");
  ASSERT_EQ(c.rules.size(), 8u);
  EXPECT_EQ(c.rules[6].blocks, 1);
  EXPECT_EQ(c.rules[7].blocks, 9);
  // The world follows them.
  const World w = build_world(m, RockSettings{}, Vec3(0, 0, -9.81), c);
  EXPECT_TRUE(w.fixed(centre));
  EXPECT_TRUE(w.roller(corner));
  EXPECT_FALSE(w.fixed(block_at(m, Vec3(0.5, 0.5, 0.5))));

  rules.blocks[0].ids = {27};
  try {
    (void)assign_boundary_conditions(m, domain, rules);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "boundary_conditions.blocks[0].ids");
  }
}
