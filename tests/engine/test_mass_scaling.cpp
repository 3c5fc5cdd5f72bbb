// Mass scaling of dynamic runs (docs/engine.md, "Mass scaling"): small blocks are made denser until their
// own critical step reaches the chosen one. The factors and the added mass follow the critical-step
// formula; the step is the largest whose added mass stays within the limit; and a scaled block sliding
// under its own weight keeps the closed-form acceleration (the motion does not depend on the density).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/world.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

constexpr double kK = 1e9;  // [Pa/m]

BodyId add_cube(World& w, const Vec3& centre, double side, bool fixed = false) {
  BodyDefinition d;
  d.shape = blocks::Polyhedron::box(centre - Vec3::Constant(0.5 * side), centre + Vec3::Constant(0.5 * side));
  d.fixed = fixed;
  return w.add_body(d);
}

}  // namespace

// A 1 m and a 0.1 m cube: the critical step of a cube scales with its side (m / S ~ side), so scaling to
// the big one's step multiplies the small one's mass, moments and weight by (dt_big / dt_small)^2 = 10.
TEST(MassScaling, SmallBlockIsMadeDenserToTheStep) {
  World w;
  const BodyId big = add_cube(w, Vec3::Zero(), 1.0), small = add_cube(w, Vec3(5, 0, 0), 0.1);
  const double dt_big = w.own_critical_step(big, kK), dt_small = w.own_critical_step(small, kK);
  EXPECT_NEAR(dt_big / dt_small, std::sqrt(10.0), 1e-12);
  const double m_small = w.mass(small);
  const Vec3 i_small = w.principal_inertia(small);
  const double added = w.add_mass_for_step(kK, 0.5 * dt_big, 0.5);
  EXPECT_NEAR(w.mass_scale(small), 10.0, 1e-9);
  EXPECT_EQ(w.mass_scale(big), 1.0);
  EXPECT_NEAR(added, 9.0 * m_small, 1e-9 * m_small);
  EXPECT_NEAR(w.inertial_mass(small), 10.0 * m_small, 1e-9 * m_small);
  EXPECT_NEAR(w.gravity_mass(small), 10.0 * m_small, 1e-9 * m_small);
  EXPECT_NEAR(w.principal_inertia(small).x(), 10.0 * i_small.x(), 1e-9 * i_small.x());
  EXPECT_NEAR(w.own_critical_step(small, kK), dt_big, 1e-9 * dt_big);
  EXPECT_EQ(w.mass(small), m_small);  // the real mass is kept (reports, geometry hash)
}

// Blocks of sides 1, 0.3, 0.1, 0.03 m resting on a plate: the run picks the largest step whose added mass is at
// most the limit x the free mass (equal to it, 1e-9, when a block is scaled), and the step grows with the limit.
TEST(MassScaling, StepIsTheLargestWithinTheAddedMassLimit) {
  double last_dt = 0.0;
  for (const double limit : {1e-4, 1e-3, 1e-2}) {
    World w(Vec3(0, 0, -9.81));
    add_cube(w, Vec3(0, 0, -0.5), 20.0, true);
    double x = -8.0, free_mass = 0.0;
    for (double side : {1.0, 0.3, 0.1, 0.03}) {
      free_mass += w.mass(add_cube(w, Vec3(x, 0, 9.5 + 0.5 * side), side));
      x += 3.0;
    }
    ContactModelSettings cs;
    cs.joint.normal_stiffness = cs.joint.shear_stiffness = kK;
    install_contacts(w, cs);
    MechanicsSettings m;
    m.mode = RunMode::Dynamic;
    m.time = 1e-3;
    m.mass_scaling = MassScaling::AddedMass;
    m.mass_scaling_limit = limit;
    const RunReport rep = run(w, m);
    double added = 0.0;
    for (BodyId i = 1; i < w.body_count(); ++i) added += w.gravity_mass(i) - w.mass(i);
    EXPECT_NEAR(added, limit * free_mass, 1e-9 * free_mass) << "limit " << limit;
    EXPECT_GT(rep.dt, last_dt);
    EXPECT_GT(rep.dt, m.dt_safety * rep.critical.dt);  // beyond the unscaled step
    last_dt = rep.dt;
    // No block is left below the chosen step.
    for (BodyId i = 1; i < w.body_count(); ++i)
      EXPECT_GE(w.own_critical_step(i, kK), rep.dt / m.dt_safety * (1 - 1e-12));
  }
}

// A 0.2 m cube on a 30-degree plane with friction 20 degrees, made 25 times denser by a step 5 times its own,
// slides 0.5 g (sin psi - cos psi tan phi) t^2 in 0.5 s within 1 % (measured +0.87 %; unscaled +0.17 %, the
// release transient of a block that starts exactly touching, whose contact period grows with the root of its
// mass): its weight, normal force and friction grow with its inertia. Scaling only the inertia would divide
// the acceleration by 25.
TEST(MassScaling, DenserBlockSlidesWithTheClosedFormAcceleration) {
  const double psi = deg2rad(30.0), phi = deg2rad(20.0), side = 0.2;
  const Mat3 R = Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix();
  World w(Vec3(0, 0, -9.81));
  BodyDefinition plate;
  plate.shape = blocks::Polyhedron::box(Vec3(-4, -1, -1), Vec3(4, 1, 0)).transformed(R, Vec3::Zero());
  plate.fixed = true;
  w.add_body(plate);
  BodyDefinition b;
  b.shape = blocks::Polyhedron::box(Vec3(-0.1, -0.1, 0), Vec3(0.1, 0.1, side)).transformed(R, Vec3::Zero());
  const BodyId block = w.add_body(b);
  ContactModelSettings cs;
  cs.joint.normal_stiffness = cs.joint.shear_stiffness = kK;
  cs.joint.friction_angle = 20.0;
  install_contacts(w, cs);
  MechanicsSettings m;
  m.mode = RunMode::Dynamic;
  m.time = 0.5;
  m.damping = DampingKind::None;
  m.local_damping = 0.0;
  m.mass_scaling = MassScaling::AddedMass;
  m.dt = 5.0 * m.dt_safety * w.own_critical_step(block, kK);
  run(w, m);
  EXPECT_NEAR(w.mass_scale(block), 25.0, 1e-9);
  const double t = w.time(), a = 9.81 * (std::sin(psi) - std::cos(psi) * std::tan(phi));
  const double got = w.displacement(block).dot(R * Vec3::UnitX()), expected = 0.5 * a * t * t;
  std::printf("scaled x25: %.6f m, closed form %.6f m (%+.2e)\n", got, expected, (got - expected) / expected);
  EXPECT_NEAR(got, expected, 0.01 * expected);
}
