// Boundary face loads ([[boundary]], engine::select_boundary_faces, World::boundary_face_resultant): the
// resultant and torque of a traction by hand, a block under a top pressure relaxed through the case file,
// a split cube under a boundary stress equal to its in-situ stress, and the errors of a bad plane.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "io/case.hpp"
#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

const std::string kCase = std::string(TALUS_SOURCE_DIR) + "/cases/verification/boundary_pressure.toml";

BoundarySettings plane_load(const Vec3& point, const Vec3& normal) {
  BoundarySettings b;
  b.point = point;
  b.normal = normal;
  return b;
}

/// Sum of the normal force [N] and area [m^2] of the sub-contacts between bodies a and b.
std::pair<double, double> joint_force_and_area(const ContactModel& c, BodyId a, BodyId b) {
  double force = 0.0, area = 0.0;
  const SubContactArrays& sc = c.sub_contacts();
  for (std::size_t s = 0; s < sc.size(); ++s)
    if (sc.a[s] == a && sc.b[s] == b) force += sc.normal_force[s], area += sc.area[s];
  return {force, area};
}

}  // namespace

TEST(BoundaryLoad, TractionOnAnOffCentreFaceByHand) {
  // A right triangular prism: base triangle (0,0), (1,0), (0,1), height 1 along z. Block centroid
  // (1/3, 1/3, 1/2). The hypotenuse face x + y = 1 has area sqrt(2), outward normal (1, 1, 0)/sqrt(2) and
  // centroid (1/2, 1/2, 1/2). A traction t = (0, 0, tau) on it: F = (0, 0, tau sqrt 2) and, with the arm
  // (1/6, 1/6, 0), torque = arm x F = tau sqrt(2) / 6 (1, -1, 0). A pressure p on it: F = -p sqrt(2) n =
  // -p (1, 1, 0), parallel to the arm: no torque. Exact up to round-off.
  World w(Vec3::Zero());
  BodyDefinition d;
  BlockSettings prism;
  prism.shape = BlockShape::Prism;
  prism.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  prism.height = 1.0;
  prism.position = Vec3(1.0 / 3.0, 1.0 / 3.0, 0.5);
  d.shape = block_shape(prism, 0);
  w.add_body(d);
  const double tau = 1000.0, p = 2000.0;
  BoundarySettings b = plane_load(Vec3(1, 0, 0), Vec3(1, 1, 0).normalized());
  b.kind = BoundaryLoadKind::Traction;
  b.traction = Vec3(0, 0, tau);
  std::vector<BoundaryFaceLoad> loads = select_boundary_faces(w, {b});
  ASSERT_EQ(loads.size(), 1u);
  const FaceResultant r = w.boundary_face_resultant(loads[0]);
  EXPECT_LT((r.force - Vec3(0, 0, tau * std::sqrt(2.0))).norm(), 1e-9 * tau);
  EXPECT_LT((r.torque - tau * std::sqrt(2.0) / 6.0 * Vec3(1, -1, 0)).norm(), 1e-9 * tau);
  loads[0].kind = BoundaryLoadKind::Pressure;
  loads[0].pressure = p;
  const FaceResultant rp = w.boundary_face_resultant(loads[0]);
  EXPECT_LT((rp.force - Vec3(-p, -p, 0)).norm(), 1e-9 * p);
  EXPECT_LT(rp.torque.norm(), 1e-9 * p);
  // A stress tensor: t = sigma n. sigma = [[0, 0, s], [0, 0, 0], [s, 0, 0]]: sigma S = sqrt2 (0, 0, s/sqrt2)
  // = (0, 0, s): torque s / 6 (1, -1, 0).
  loads[0].kind = BoundaryLoadKind::Stress;
  loads[0].stress << 0, 0, tau, 0, 0, 0, tau, 0, 0;
  const FaceResultant rs = w.boundary_face_resultant(loads[0]);
  EXPECT_LT((rs.force - Vec3(0, 0, tau)).norm(), 1e-9 * tau);
  EXPECT_LT((rs.torque - tau / 6.0 * Vec3(1, -1, 0)).norm(), 1e-9 * tau);
  // A pressure follows the face as the block turns: spun about z by 90 deg (free rotation about the
  // principal axis z, which the prism's axis is), F = -p sqrt(2) R_z(90) n = -p (-1, 1, 0).
  {
    World spun(Vec3::Zero());
    BodyDefinition ds = d;
    ds.angular_velocity = Vec3(0, 0, 0.5 * M_PI);  // 90 deg/s
    spun.add_body(ds);
    for (int n = 0; n < 1000; ++n) spun.step(1e-3);
    BoundaryFaceLoad l = loads[0];
    l.kind = BoundaryLoadKind::Pressure;
    l.pressure = p;
    const FaceResultant rr = spun.boundary_face_resultant(l);
    EXPECT_NEAR(spun.rotation_angle(0), 0.5 * M_PI, 1e-6);
    EXPECT_LT((rr.force - Vec3(p, -p, 0)).norm(), 1e-5 * p) << rr.force.transpose();
  }
  // In one step the loads enter the equation of motion: L = dt/2 x torque after the first (half) kick.
  w.set_boundary_loads({loads[0]});
  w.step(1e-3);
  EXPECT_LT((w.boundary_torque(0) - rs.torque).norm(), 1e-9 * tau);
  EXPECT_LT((w.angular_momentum(0) - 0.5e-3 * rs.torque).norm(), 1e-12 * tau);
  EXPECT_LT((w.velocity(0) - 0.5e-3 * rs.force / w.mass(0)).norm(), 1e-15 * tau);
}

TEST(BoundaryLoad, TopPressureAddsToTheWeightOnTheJoint) {
  // cases/verification/boundary_pressure.toml: a 1 m cube on a fixed base, pressure p = 0.1 MPa on its
  // top face. Relaxed, the joint carries p + rho g a = 125506 Pa and closes by that / kn. Tolerance 0.1 %
  // as the column test (relaxation to an unbalanced-force ratio of 1e-7).
  const io::Case c = io::load_case(kCase);
  ASSERT_EQ(c.mechanics.boundaries.size(), 1u);
  EXPECT_EQ(c.mechanics.boundaries[0].kind, BoundaryLoadKind::Pressure);
  World w = build_world(c.mechanics.blocks, c.rock, c.mechanics.gravity);
  ContactModelSettings cs;
  cs.detection = c.contact;
  cs.joint = c.joint;
  ContactModel* contacts = install_contacts(w, cs);
  const RunReport rep = run(w, c.mechanics);
  ASSERT_TRUE(rep.converged) << rep.stop_reason;
  ASSERT_EQ(w.boundary_loads().size(), 1u);  // the cube's top face only
  EXPECT_EQ(w.boundary_loads()[0].body, 1);
  const double sigma = 1e5 + 2600.0 * 9.81 * 1.0;
  const auto [force, area] = joint_force_and_area(*contacts, 0, 1);
  std::printf("top pressure: joint stress %.2f Pa, expected %.2f Pa, %lld steps\n", force / area, sigma,
              static_cast<long long>(rep.steps));
  EXPECT_NEAR(area, 1.0, 1e-9);
  EXPECT_NEAR(force / area, sigma, 1e-3 * sigma);
  EXPECT_NEAR(-w.displacement(1).z(), sigma / 1e9, 1e-3 * sigma / 1e9);
  // The boundary work is in the ledger as applied work, which closes.
  EXPECT_LT(std::abs(w.energy().balance_error()), 0.01);
}

TEST(BoundaryLoad, HydrostaticStressOnACubeWithTheSameInSituStressIsInEquilibrium) {
  // A 1 m cube in two halves (joint at z = 0), no gravity, nothing fixed, in-situ stress -p I (p = 1 MPa)
  // in the joint and a boundary stress -p I on the six outer planes. Each half is in equilibrium from the
  // first step (p A from the joint against p A on its outer face; the sides cancel), so an undamped run
  // stays put up to round-off. Bound: 1e-3 of the closure p / kn = 1e-4 m that the same load would cause
  // without the in-situ stress, i.e. 1e-7 m, after 0.05 s (~400 steps).
  const double p = 1e6, kn = 1e10;
  World w(Vec3::Zero());
  for (int k = 0; k < 2; ++k) {
    BodyDefinition d;
    d.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, k == 0 ? -0.5 : 0.0), Vec3(0.5, 0.5, k == 0 ? 0.0 : 0.5));
    w.add_body(d);
  }
  ContactModelSettings cs = contact_settings(kn, kn, 30.0);
  cs.initial_stress = -p * Mat3::Identity();
  install_contacts(w, cs);
  MechanicsSettings m = dynamic_run(0.05);
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0}) {
      BoundarySettings b = plane_load(0.5 * side * Vec3::Unit(axis), side * Vec3::Unit(axis));
      b.kind = BoundaryLoadKind::Stress;
      b.stress = -p * Mat3::Identity();
      m.boundaries.push_back(b);
    }
  const RunReport rep = run(w, m);
  ASSERT_TRUE(rep.time_reached);
  EXPECT_EQ(w.boundary_loads().size(), 10u);  // 5 outer faces per half
  const double d = std::max(w.displacement(0).norm(), w.displacement(1).norm());
  std::printf("hydrostatic cube: largest displacement %.3g m after %lld steps (bound 1e-7 m)\n", d,
              static_cast<long long>(rep.steps));
  EXPECT_LT(d, 1e-7);
  // Without the in-situ stress the same boundary load closes the joint by p / kn: the bound is meaningful.
  World w2(Vec3::Zero());
  for (int k = 0; k < 2; ++k) {
    BodyDefinition d2;
    d2.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, k == 0 ? -0.5 : 0.0), Vec3(0.5, 0.5, k == 0 ? 0.0 : 0.5));
    w2.add_body(d2);
  }
  install_contacts(w2, contact_settings(kn, kn, 30.0));
  MechanicsSettings relax = m;  // relaxed: each half moves by half the closure, 5e-5 m
  relax.mode = RunMode::Relax;
  relax.damping = DampingKind::Local;
  relax.local_damping = 0.8;
  ASSERT_TRUE(run(w2, relax).converged);
  EXPECT_GT(std::min(w2.displacement(0).norm(), w2.displacement(1).norm()), 0.4 * p / kn);
}

TEST(BoundaryLoad, APlaneThatSelectsNoFaceIsAnErrorAtItsLine) {
  const io::Case c = io::load_case(kCase, {"boundary[0].plane.point=[0.0, 0.0, 3.0]"});
  World w = build_world(c.mechanics.blocks, c.rock, c.mechanics.gravity);
  try {
    run(w, c.mechanics);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("boundary_pressure.toml:"), std::string::npos) << what;
    EXPECT_NE(what.find("boundary[0].plane"), std::string::npos) << what;
    EXPECT_NE(what.find("selects no block face"), std::string::npos) << what;
    EXPECT_GT(e.line(), 0) << what;
  }
}

TEST(BoundaryLoad, BadEntriesNameTheirKey) {
  auto error_of = [](const std::string& o) {
    try {
      io::load_case(kCase, {o});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("boundary[0].traction=[1.0, 0.0, 0.0]").find("exactly one of"), std::string::npos);
  EXPECT_NE(error_of("boundary[0].plane.normal=[0.0, 0.0, 0.0]").find("boundary[0].plane.normal"), std::string::npos);
  EXPECT_NE(error_of("boundary[0].plane.tolerance=0").find("boundary[0].plane.tolerance"), std::string::npos);
  EXPECT_NE(error_of("boundary[0].colour=1").find("boundary[0].colour"), std::string::npos);
  EXPECT_NE(error_of("boundary[0]={pressure=1.0}").find("plane"), std::string::npos);
  const std::string asym =
      error_of("boundary[0]={plane={point=[0,0,1],normal=[0,0,1]},stress=[[1,2,0],[0,1,0],[0,0,1]]}");
  EXPECT_NE(asym.find("boundary[0].stress"), std::string::npos) << asym;
  EXPECT_NE(error_of("mechanics.damping=viscous").find("combined"), std::string::npos);  // lists the kinds
  EXPECT_EQ(io::load_case(kCase, {"mechanics.damping=combined"}).mechanics.damping, DampingKind::Combined);
  EXPECT_EQ(error_of("boundary[0].pressure=2e5"), "");
}
