// Contacts with tensile strength keep being detected while they open (engine/contacts.cpp raises the
// interaction range to 2 x (T / kn)): with the default [contact] settings (interaction_range = 0) a bonded
// joint or rock bridge pulled below its strength holds at the elastic opening F / (kn A), above it breaks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

constexpr double kKn = 1e9;       // [Pa/m]
constexpr double kTensile = 1e5;  // [Pa]; opening at failure T / kn = 1e-4 m

/// A 1 m cube (body 1) on a fixed base (body 0), no gravity, pulled up by `pull` [N] at its centroid.
/// `bridge`: the joint is a rock bridge of fracture 0 (fracture_fraction 0.5) with tensile strength T;
/// otherwise the [joint] (Coulomb) law has the tensile strength T (and cohesion 2 T).
struct PullScene {
  World world{Vec3::Zero()};
  ContactModel* contacts = nullptr;
};

PullScene pull_scene(double pull, bool bridge) {
  PullScene s;
  BodyDefinition base, cube;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0));
  base.fixed = true;
  cube.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 1));
  cube.applied_force = Vec3(0, 0, pull);
  if (bridge) {
    for (blocks::Face& f : base.shape.faces())
      if (f.plane.normal.z() > 0.99) f.fracture = 0, f.fracture_fraction = 0.5;
    for (blocks::Face& f : cube.shape.faces())
      if (f.plane.normal.z() < -0.99) f.fracture = 0, f.fracture_fraction = 0.5;
  }
  s.world.add_body(base);
  s.world.add_body(cube);
  ContactModelSettings cs = contact_settings(kKn, kKn, 30.0);  // default detection: interaction_range 0
  if (bridge) {
    joints::JointSettings j = cs.joint;
    j.bridge_tensile_strength = kTensile;
    j.bridge_normal_stiffness = kKn;
    j.bridge_shear_stiffness = kKn;
    cs.fracture_joint = {j};
  } else {
    // Under tension the Coulomb shear strength is c + sigma tan(phi) < c: with c = 0 any round-off shear
    // would be a shear failure (and the tensile strength would go with it).
    cs.joint.tensile_strength = kTensile;
    cs.joint.cohesion = 2.0 * kTensile;
  }
  s.contacts = install_contacts(s.world, cs);
  return s;
}

}  // namespace

TEST(TensionRange, BondedContactHoldsBelowItsStrengthAtTheElasticOpening) {
  // Pull 0.5 T A: the contact opens by F / (kn A) = 5e-5 m and holds. Relaxed to a ratio of 1e-7, the
  // opening is within 1 % (the elastic solution is exact; the residual is the relaxation tolerance).
  for (const bool bridge : {false, true}) {
    PullScene s = pull_scene(0.5 * kTensile * 1.0, bridge);
    MechanicsSettings m;
    m.ratio_max = 1e-7;
    m.ratio_mean = 1e-8;
    const RunReport rep = run(s.world, m);
    ASSERT_TRUE(rep.converged) << rep.stop_reason << (bridge ? " (bridge)" : " (joint)");
    const SubContactArrays& sc = s.contacts->sub_contacts();
    double area = 0.0, force = 0.0;
    for (std::size_t k = 0; k < sc.size(); ++k) area += sc.area[k], force += sc.normal_force[k];
    ASSERT_GT(area, 0.0) << "the contact was lost" << (bridge ? " (bridge)" : " (joint)");
    const double opening = 0.5 * kTensile * 1.0 / (kKn * area);
    std::printf("%s under 0.5 T: opening %.4g m, expected %.4g m\n", bridge ? "bridge" : "joint",
                s.world.displacement(1).z(), opening);
    EXPECT_NEAR(area, 1.0, 1e-9);
    EXPECT_NEAR(s.world.displacement(1).z(), opening, 0.01 * opening);
    EXPECT_NEAR(-force, 0.5 * kTensile, 0.01 * 0.5 * kTensile);  // tension: negative compressive force
    for (std::size_t k = 0; k < sc.size(); ++k) EXPECT_NEAR(-sc.overlap[k], opening, 0.01 * opening);
  }
}

TEST(TensionRange, BondedContactBreaksAboveItsStrength) {
  // Pull 1.5 T A: the tension exceeds T before the opening reaches T / kn = 1e-4 m (the contact is still
  // detected there), the contact fails (residual tensile strength 0) and the cube flies off with
  // a = F / m = 57.7 m/s^2. After 0.1 s it has risen by a t^2 / 2 = 0.289 m less the delay of the elastic
  // phase before failure (about 1 %); bound: within 3 % of the free flight, and no force left in the contact.
  for (const bool bridge : {false, true}) {
    const double pull = 1.5 * kTensile * 1.0;
    PullScene s = pull_scene(pull, bridge);
    const RunReport rep = run(s.world, dynamic_run(0.1));
    ASSERT_TRUE(rep.time_reached);
    const double a = pull / s.world.mass(1), t = s.world.time();
    std::printf("%s under 1.5 T: rose %.4g m, free flight %.4g m\n", bridge ? "bridge" : "joint",
                s.world.displacement(1).z(), 0.5 * a * t * t);
    EXPECT_GT(s.world.displacement(1).z(), 0.97 * 0.5 * a * t * t);
    EXPECT_LT(s.world.displacement(1).z(), 0.5 * a * t * t * (1 + 1e-9));
    double force = 0.0;
    for (double f : s.contacts->sub_contacts().normal_force) force += f;
    EXPECT_EQ(force, 0.0);
  }
}

TEST(TensionRange, AContactFirstSeenAcrossAGapIsNotBondedNorPrestressed) {
  // The raised range detects contacts across gaps up to 2 T / kn = 2e-4 m. One first seen with a gap of
  // 1e-4 m was never in contact: it is not bonded (else it would pull the cube down with kn x gap = T)
  // and carries no in-situ stress (else 1 MPa x 1 m^2 would throw the cube off). After one step: no
  // force, no velocity (no gravity).
  World w(Vec3::Zero());
  BodyDefinition base, cube;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0));
  base.fixed = true;
  cube.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, 1e-4), Vec3(0.5, 0.5, 1 + 1e-4));
  w.add_body(base);
  w.add_body(cube);
  ContactModelSettings cs = contact_settings(kKn, kKn, 30.0);
  cs.joint.tensile_strength = kTensile;
  cs.joint.cohesion = 2.0 * kTensile;
  cs.initial_stress = -1e6 * Mat3::Identity();
  ContactModel* c = install_contacts(w, cs);
  w.step(1e-5);
  ASSERT_GT(c->sub_contacts().size(), 0u);  // detected across the gap
  for (double f : c->sub_contacts().normal_force) EXPECT_EQ(f, 0.0);
  EXPECT_EQ(w.velocity(1).norm(), 0.0);
}
