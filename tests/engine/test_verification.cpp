// Verification of the engine with contacts against closed forms: a block on an inclined plane (stick and
// slide), a column of blocks under gravity, a corner-first drop, and the
// detection of a time step beyond the stable limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/error.hpp"
#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

TEST(InclinedPlane, SlidesWithTheClosedFormAcceleration) {
  // psi = 30 deg, phi = 20 deg: a = g (sin psi - cos psi tan phi) = 1.813 m/s^2, so 0.906 m in 1 s.
  // Sources of error, all far below 0.5 %: the elastic shear lag tau/ks ~ 1e-5 m before full slip, and
  // the normal spring's response to the friction moment (the block does not tip: b/h = 1 > tan 30).
  const double psi = 30.0, phi = 20.0;
  SlopeScene s = slope_scene(psi, phi, 1.0, 1.0);
  const RunReport rep = run(s.world, dynamic_run(1.0));
  ASSERT_TRUE(rep.time_reached);
  const double t = s.world.time();
  const double a = 9.81 * (std::sin(deg2rad(psi)) - std::cos(deg2rad(psi)) * std::tan(deg2rad(phi)));
  const double expected = 0.5 * a * t * t;
  const double got = s.world.displacement(s.block).dot(s.down_slope);
  std::printf("sliding: %.6f m expected %.6f m (rel. error %.2e), dt %.3g s, %lld steps\n", got, expected,
              (got - expected) / expected, rep.dt, static_cast<long long>(rep.steps));
  EXPECT_NEAR(got, expected, 0.005 * expected);
  // The block stays on the plane: no normal motion beyond the static overlap.
  EXPECT_LT(std::abs(s.world.displacement(s.block).dot(s.slope_normal)), 1e-4);
  EXPECT_LT(s.world.rotation_angle(s.block), 1e-3);
  // Energy: gravity work = kinetic + friction dissipation (+ elastic); the ledger closes within 1 %.
  EXPECT_LT(std::abs(s.world.energy().balance_error()), 0.01);
}

TEST(InclinedPlane, IncrementalContactUpdateGivesTheSameSlide) {
  // With geometry_update_distance = 1 mm the narrow phase runs only when a block has moved 1 mm since
  // its last detection (about every 30 steps here at the start, every step at the end); in between the
  // sub-contacts follow the rigid motion. The sliding result must stay within the same 0.5 %.
  const double psi = 30.0, phi = 20.0;
  SlopeScene s = slope_scene(psi, phi, 1.0, 1.0);
  ContactModelSettings cs = contact_settings(1e9, 1e9, phi);
  cs.contact_damping = 0.2;
  cs.geometry_update_distance = 1e-3;
  ContactModel* c = install_contacts(s.world, cs);
  const RunReport rep = run(s.world, dynamic_run(1.0));
  const double t = s.world.time();
  const double a = 9.81 * (std::sin(deg2rad(psi)) - std::cos(deg2rad(psi)) * std::tan(deg2rad(phi)));
  const double expected = 0.5 * a * t * t;
  const double got = s.world.displacement(s.block).dot(s.down_slope);
  std::printf("incremental sliding: %.6f m expected %.6f m, %llu detections in %lld steps\n", got, expected,
              static_cast<unsigned long long>(c->detections()), static_cast<long long>(rep.steps));
  EXPECT_NEAR(got, expected, 0.005 * expected);
  EXPECT_LT(c->detections(), static_cast<std::uint64_t>(rep.steps));  // the incremental path did run
}

TEST(InclinedPlane, StaysPutWhenFrictionExceedsTheSlope) {
  // psi = 20 deg, phi = 30 deg. The block only deforms the shear spring: static displacement
  // m g sin psi / (ks A) = 8.7e-6 m; undamped, the dynamic response to the sudden load reaches at most
  // twice that. Bound: 3x the static value after 1 s.
  const double psi = 20.0, phi = 30.0;
  SlopeScene s = slope_scene(psi, phi, 1.0, 1.0);
  const RunReport rep = run(s.world, dynamic_run(1.0));
  ASSERT_TRUE(rep.time_reached);
  const double bound = 3.0 * s.mass * 9.81 * std::sin(deg2rad(psi)) / (1e9 * 1.0);
  const double d = s.world.displacement(s.block).norm();
  std::printf("sticking: displacement %.3g m, bound %.3g m\n", d, bound);
  EXPECT_LT(d, bound);
}

TEST(Column, JointStressIsTheWeightAboveAndClosureIsSigmaOverKn) {
  // Three 1 m cubes stacked on a fixed base. After relaxation, joint k carries the weight of the blocks
  // above it, sigma = (number above) rho g a / 1, and closes by sigma / kn. The relaxation stops at an
  // unbalanced-force ratio of 1e-7, so the residual error is ~1e-7 of the weight: 0.1 % is far above it.
  const double kn = 1e9, rho = 2600.0, g = 9.81;
  ColumnScene col = column_scene(kn, rho, g);
  World& w = col.world;
  ContactModel* c = col.contacts;
  MechanicsSettings m;
  m.ratio_max = 1e-7;
  m.ratio_mean = 1e-8;
  const RunReport rep = run(w, m);
  ASSERT_TRUE(rep.converged) << rep.stop_reason;
  std::printf("column relaxed in %lld steps (dt %.3g s)\n", static_cast<long long>(rep.steps), rep.dt);
  const SubContactArrays& sc = c->sub_contacts();
  for (int joint = 0; joint < 3; ++joint) {  // between body `joint` and body `joint + 1`
    double force = 0.0, area = 0.0;
    int points = 0;
    for (std::size_t s = 0; s < sc.size(); ++s) {
      if (sc.a[s] != joint || sc.b[s] != joint + 1) continue;
      force += sc.normal_force[s];
      area += sc.area[s];
      ++points;
    }
    ASSERT_GT(points, 0) << "joint " << joint;
    const double sigma_expected = (3 - joint) * rho * g * 1.0;
    EXPECT_NEAR(area, 1.0, 1e-9) << "joint " << joint;
    EXPECT_NEAR(force / area, sigma_expected, 1e-3 * sigma_expected) << "joint " << joint;
    for (std::size_t s = 0; s < sc.size(); ++s) {
      if (sc.a[s] != joint || sc.b[s] != joint + 1) continue;
      EXPECT_NEAR(sc.overlap[s], sigma_expected / kn, 1e-3 * sigma_expected / kn) << "joint " << joint;
    }
  }
}

TEST(Column, OpeningOfABandisJointIsTheHyperbolaClosureOfTheWeightAbove) {
  // The column under the Bandis-Coulomb law: joint k carries sigma = (3 - k) rho g [Pa] and closes by the
  // hyperbola's dv = sigma V_m / (K_ni V_m + sigma), e.g. 76,518 Pa -> 7.11e-5 m, 7 % less than sigma / K_ni, so
  // the 0.1 % tolerance (the relaxation's residual, as above) tells the two apart. No sliding: no dilation.
  const double kni = 1e9, vm = 1e-3, rho = 2600.0, g = 9.81;
  ContactModelSettings cs = contact_settings(kni, kni, 30.0);
  cs.joint.model = "bandis_coulomb";
  cs.joint.bb_initial_normal_stiffness = kni;
  cs.joint.bb_max_closure = vm;
  cs.joint.dilation_angle = 10.0;
  ColumnScene col = column_scene(cs, rho, g);
  MechanicsSettings m;
  m.ratio_max = 1e-7;
  m.ratio_mean = 1e-8;
  // No initialisation given: a relaxation's default, elastic_first, lifts Coulomb joints only, so this
  // run starts with gravity at once and says so.
  const RunReport rep = run(col.world, m);
  ASSERT_TRUE(rep.converged) << rep.stop_reason;
  EXPECT_EQ(rep.initialisation, Initialisation::None);
  const SubContactArrays& sc = col.contacts->sub_contacts();
  const std::vector<joints::JointOpening> open = col.contacts->openings();
  ASSERT_EQ(open.size(), sc.size());
  int checked = 0;
  for (std::size_t s = 0; s < sc.size(); ++s) {
    if (sc.b[s] != sc.a[s] + 1) continue;
    const double sigma = (3 - sc.a[s]) * rho * g;
    const double dv = sigma * vm / (kni * vm + sigma);
    EXPECT_NEAR(open[s].closure, dv, 1e-3 * dv) << "joint " << sc.a[s];
    EXPECT_EQ(open[s].dilation, 0.0);
    EXPECT_NEAR(sc.normal_force[s] / sc.area[s], sigma, 1e-3 * sigma) << "joint " << sc.a[s];
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(CornerDrop, StopsOnTheFaceAndSettles) {
  // A 1 m cube, a corner pointing down, dropped from 0.1 m onto a fixed plate. The corner contact has
  // the point stiffness kn * 0.1 m^2 = 1e8 N/m; at the impact speed sqrt(2 g 0.1) = 1.4 m/s its largest
  // overlap is v sqrt(m / k) = 7 mm (less, since the cube also turns). Bound: 2 cm at every step.
  // Afterwards it tips onto a face and settles: 4 vertices at the bottom within 1 mm, at rest.
  World w(Vec3(0, 0, -9.81));
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-3, -3, -1), Vec3(3, 3, 0));
  base.fixed = true;
  w.add_body(base);
  BodyDefinition cube;
  // Rotate so that a corner points down (about x by 45 deg, then about y by 35.26 deg would put a body
  // diagonal exactly on z); a few degrees off every symmetry so that it cannot balance on a corner or
  // an edge.
  const Mat3 R = rotation_xyz_deg(Vec3(40.0, 30.0, 10.0));
  blocks::Polyhedron shape =
      blocks::Polyhedron::box(Vec3::Constant(-0.5), Vec3::Constant(0.5)).transformed(R, Vec3::Zero());
  const double lowest = shape.bounds().min.z();
  cube.shape = shape.transformed(Mat3::Identity(), Vec3(0, 0, 0.1 - lowest));
  cube.density = 2600.0;
  w.add_body(cube);
  ContactModelSettings cs = contact_settings(1e9, 1e9, 35.0);  // point contact: 1e9 * 0.1 m^2
  cs.contact_damping = 0.1;
  install_contacts(w, cs);
  CriticalStep crit;
  MechanicsSettings m = dynamic_run(3.0);
  m.damping = DampingKind::Local;
  m.local_damping = 0.3;
  const double dt = choose_time_step(w, m, crit);
  w.set_damping(m.damping, m.local_damping);
  double min_z = 1e9;
  const int steps = static_cast<int>(3.0 / dt);
  for (int n = 0; n < steps; ++n) {
    w.step(dt);
    min_z = std::min(min_z, w.world_shape(1).bounds().min.z());
  }
  std::printf("corner drop: deepest vertex %.4g m, final speed %.3g m/s\n", min_z, w.velocity(1).norm());
  EXPECT_GT(min_z, -0.02);
  std::vector<double> z;
  const blocks::Polyhedron final_shape = w.world_shape(1);
  for (const Vec3& v : final_shape.vertices()) z.push_back(v.z());
  std::sort(z.begin(), z.end());
  EXPECT_LT(z[3] - z[0], 1e-3);  // resting on a face
  EXPECT_NEAR(z[0], 0.0, 1e-3);
  EXPECT_LT(w.velocity(1).norm(), 1e-3);
}

TEST(PointContact, AreaVanishesWithACoplanarStripAndPointContactsKeepTheEquivalentArea) {
  // A unit cube on a fixed unit cube, (a) touching its top face (gap 0) on a strip of width w (x in
  // [1 - w, 1]), down to the segment of w = 0 (an edge of each, side by side) and the slivers below the
  // polygon's area threshold (1e-12 of the squared size); (b) pressed by delta = 0.1 um on such strips
  // (w >= 10 delta, so that z stays the axis of least penetration); (c) turned 45 deg about y, a ridge
  // pressed into the face (EdgeFace, two ends); (d) a corner pressed into it (VertexFace). A contact of two
  // coplanar faces carries its polygon's area, w, and nothing once it is a segment: the limit of the strip.
  // Giving the slivers and the segment the point-contact area A_eq = 0.1 V^(2/3) = 0.1 m^2 at each vertex would
  // be a stiffness jump of 11 orders of magnitude at the threshold. The ridge and the corner are
  // point-like by nature and keep A_eq per sub-contact, so a corner cannot pass through a face.
  // Tolerances: areas 1e-12 relative (sums of 2-4 weights) plus 2e-11 m^2 (the strip's width is 1 - (1 - w)
  // in doubles, 1e-16 m, and polygons below the area threshold or within the common plane's tie tolerance
  // report 0); forces 1e-7 relative (rounding of unit coordinates, 1e-16 m, against delta).
  const double kn = 1e10, delta = 1e-7, a_eq = 0.1;
  const auto contact = [&](const blocks::Polyhedron& shape, double overlap) {
    World w = block_on_unit_cube(shape.transformed(Mat3::Identity(), Vec3(0, 0, 1 - overlap - shape.bounds().min.z())));
    ContactModel* contacts = install_contacts(w, contact_settings(kn, kn, 30.0));
    contacts->compute(w, 1e-4);
    const SubContactArrays& sc = contacts->sub_contacts();
    std::pair<double, double> area_force{0.0, 0.0};
    for (std::size_t s = 0; s < sc.size(); ++s) area_force.first += sc.area[s], area_force.second += sc.normal_force[s];
    EXPECT_GT(sc.size(), 0u);
    return area_force;
  };
  const auto strip = [](double w) { return blocks::Polyhedron::box(Vec3(1 - w, 0, 0), Vec3(2 - w, 1, 1)); };
  for (const double w : {0.5, 1e-3, 1e-6, 1e-9, 1e-11, 1e-13, 0.0}) {
    const auto [area, force] = contact(strip(w), 0.0);
    EXPECT_NEAR(area, w, 1e-12 * w + 2e-11) << "touching strip " << w;
    EXPECT_NEAR(force, 0.0, kn * 1e-15 * w) << "touching strip " << w;  // overlap: rounding, < 1e-15 m
  }
  for (const double w : {0.5, 0.05, 1e-3, 1e-5, 1e-6}) {
    const auto [area, force] = contact(strip(w), delta);
    EXPECT_NEAR(area, w, 1e-12 * w + 2e-11) << "pressed strip " << w;
    EXPECT_NEAR(force, kn * delta * w, 1e-7 * kn * delta * w) << "pressed strip " << w;
  }
  const blocks::Polyhedron cube = blocks::Polyhedron::box(Vec3::Constant(-0.5), Vec3::Constant(0.5));
  const auto [ridge_area, ridge_force] =
      contact(cube.transformed(rotation_xyz_deg(Vec3(0, 45, 0)), Vec3(0.5, 0.5, 0)), delta);
  EXPECT_NEAR(ridge_area, 2 * a_eq, 1e-12);
  EXPECT_NEAR(ridge_force, kn * delta * 2 * a_eq, 1e-7 * kn * delta * 2 * a_eq);
  const auto [corner_area, corner_force] =
      contact(cube.transformed(rotation_xyz_deg(Vec3(40, 30, 10)), Vec3(0.5, 0.5, 0)), delta);
  EXPECT_NEAR(corner_area, a_eq, 1e-12);
  EXPECT_NEAR(corner_force, kn * delta * a_eq, 1e-7 * kn * delta * a_eq);
}

TEST(Stability, StepBeyondTheLimitIsDetectedAndNamed) {
  // Block on a plate: the normal mode has omega^2 = kn A / m, so the central-difference limit is
  // dt_c = 2 sqrt(m / (kn A)) = 3.2e-3 s. At 2 dt_c the run must stop with a NumericalError naming the
  // block and a smaller step; at the automatic step it must not.
  SlopeScene s = slope_scene(0.0, 30.0, 1.0, 1.0);
  const double dt_c = 2.0 * std::sqrt(s.mass / (1e9 * 1.0));
  MechanicsSettings m = dynamic_run(0.5);
  m.dt = 2.0 * dt_c;
  // Perturb so the unstable mode has something to amplify beyond round-off.
  s.world.set_velocity(s.block, Vec3(0, 0, -1e-3));
  try {
    run(s.world, m);
    FAIL() << "no instability detected";
  } catch (const NumericalError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'block'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("suggested time step"), std::string::npos) << msg;
  }
  SlopeScene ok = slope_scene(0.0, 30.0, 1.0, 1.0);
  ok.world.set_velocity(ok.block, Vec3(0, 0, -1e-3));
  EXPECT_NO_THROW(run(ok.world, dynamic_run(0.5)));
}

TEST(InSituStress, JointStartsWithTheTractionOfTheTensor) {
  // A 1 m cube pressed 1 um into a fixed base along the plane z = 0 (normal n = +z from the base a to the
  // cube b), no gravity. With the tension-positive tensor S the traction on the cube is -S n, so the
  // closed form is sigma_n = -S_zz (compression positive) and tau = -(S_xz, S_yz, 0). The law sets the
  // normal shift so that the spring carries sigma_n whatever the geometric overlap, and the stored shear
  // traction to tau; friction 30 deg allows 3e6 tan 30 = 1.73 MPa > |tau| = 0.45 MPa, so nothing slips.
  // Summed over the sub-contacts (total area 1 m^2) the force on the cube after the first step equals
  // (tau_x, tau_y, sigma_n) x 1 m^2 to round-off: 1e-9 relative.
  World w(Vec3::Zero());
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0));
  base.fixed = true;
  w.add_body(base);
  BodyDefinition cube;
  cube.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, -1e-6), Vec3(0.5, 0.5, 1.0 - 1e-6));
  cube.density = 2600.0;
  w.add_body(cube);
  Mat3 S;
  S << -2e6, 0.3e6, 0.4e6,  //
      0.3e6, -1e6, -0.2e6,  //
      0.4e6, -0.2e6, -3e6;
  ContactModelSettings cs = contact_settings(1e10, 1e10, 30.0);
  cs.initial_stress = S;
  ContactModel* c = install_contacts(w, cs);
  w.step(1e-6);
  const SubContactArrays& sc = c->sub_contacts();
  ASSERT_GT(sc.size(), 0u);
  Vec3 force = Vec3::Zero();
  double area = 0.0;
  for (std::size_t s = 0; s < sc.size(); ++s) {
    ASSERT_EQ(sc.a[s], 0);
    ASSERT_NEAR(sc.normal[s].z(), 1.0, 1e-12);
    force += sc.force[s];
    area += sc.area[s];
  }
  ASSERT_NEAR(area, 1.0, 1e-9);
  const Vec3 expected(-0.4e6, 0.2e6, 3e6);
  EXPECT_NEAR(force.x(), expected.x(), 1e-9 * 3e6);
  EXPECT_NEAR(force.y(), expected.y(), 1e-9 * 3e6);
  EXPECT_NEAR(force.z(), expected.z(), 1e-9 * 3e6);
  // Without the tensor the same contact carries only kn x overlap x A = 1e4 N and no shear.
  World w2(Vec3::Zero());
  w2.add_body(base);
  w2.add_body(cube);
  ContactModel* c2 = install_contacts(w2, contact_settings(1e10, 1e10, 30.0));
  w2.step(1e-6);
  Vec3 f2 = Vec3::Zero();
  for (const Vec3& f : c2->sub_contacts().force) f2 += f;
  EXPECT_NEAR(f2.z(), 1e4, 1e-6 * 1e4);
  EXPECT_NEAR(f2.head<2>().norm(), 0.0, 1e-6);
}

namespace {

/// Marks the faces of `shape` whose outward normal is within 1e-9 of `normal` as faces of fracture 0.
blocks::Polyhedron on_fracture(blocks::Polyhedron shape, const Vec3& normal, double fraction) {
  for (blocks::Face& f : shape.faces())
    if ((f.plane.normal - normal).norm() < 1e-9) f.fracture = 0, f.fracture_fraction = fraction;
  return shape;
}

/// Displacement after 1 s of a 1 m cube released on a plate inclined at 30 deg whose top face belongs
/// to fracture 0 with friction `set_phi`, while [joint] says 20 deg.
double slide_on_set(double set_phi, bool mark) {
  const double psi = deg2rad(30.0), kn = 1e9;
  const Mat3 R = Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix();
  World w(Vec3(0, 0, -9.81));
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-4, -1.5, -1), Vec3(4, 1.5, 0)).transformed(R, Vec3::Zero());
  if (mark) base.shape = on_fracture(base.shape, R * Vec3::UnitZ(), 1.0);
  base.fixed = true;
  w.add_body(base);
  const double overlap = 2600.0 * 9.81 * std::cos(psi) / kn;
  BodyDefinition blk;
  blk.shape =
      blocks::Polyhedron::box(Vec3(-2.5, -0.5, -overlap), Vec3(-1.5, 0.5, 1.0 - overlap)).transformed(R, Vec3::Zero());
  blk.density = 2600.0;
  const BodyId b = w.add_body(blk);
  ContactModelSettings cs = contact_settings(kn, kn, 20.0);
  cs.contact_damping = 0.2;
  joints::JointSettings set = cs.joint;
  set.friction_angle = set_phi;
  cs.fracture_joint = {set};
  install_contacts(w, cs);
  const RunReport rep = run(w, dynamic_run(1.0));
  EXPECT_TRUE(rep.time_reached);
  return w.displacement(b).norm();
}

}  // namespace

TEST(JointSetLaw, FrictionOfTheFaceSetDecidesSliding) {
  // The contact takes the friction of the joint set of the touching face (40 deg) rather than [joint]
  // (20 deg). On a 30 deg slope: with 40 deg the block only loads its shear spring (static
  // m g sin psi / (ks A) = 1.3e-5 m; the sudden load and the rocking it excites add a dynamic overshoot,
  // measured 3.9e-5 m), bound 1e-4 m (8x static), four orders below a slide; with [joint] (face not on
  // the set) it slides
  // 0.5 g (sin 30 - cos 30 tan 20) t^2 = 0.9067 m in 1 s (0.5 % as InclinedPlane.Slides...).
  const double bound = 1e-4;
  const double held = slide_on_set(40.0, true);
  EXPECT_LT(held, bound);
  const double slid = slide_on_set(40.0, false);
  const double closed = 0.5 * 9.81 * (0.5 - std::cos(deg2rad(30.0)) * std::tan(deg2rad(20.0)));
  EXPECT_NEAR(slid, closed, 0.005 * closed);
  std::printf("set 40 deg: %.3g m (bound %.3g); [joint] 20 deg: %.5f m (closed form %.5f)\n", held, bound, slid,
              closed);
}

TEST(JointSetLaw, RockBridgeHoldsInTensionUntilItsStrength) {
  // A 1 m cube bonded to a fixed base by a bridge face (fracture_fraction 0.5 < 1), no gravity, pulled
  // up by F. The bridge carries tension up to T_b A = 1e5 Pa x 1 m^2 = 1e5 N ([joint] bridge_tensile_strength;
  // the joint itself has no tensile strength). F = 0.5e5 N: the bridge stretches F / (kn A) = 5e-6 m
  // (static; at most 2x dynamically, bound 3x); F = 1.5e5 N: it breaks and the cube accelerates freely,
  // so after 0.1 s it has moved about F t^2 / (2 m) = 0.29 m (bound: more than 0.1 m).
  auto lift = [](double F) {
    World w(Vec3::Zero());
    BodyDefinition base;
    base.shape = on_fracture(blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0)), Vec3::UnitZ(), 0.5);
    base.fixed = true;
    w.add_body(base);
    BodyDefinition cube;
    cube.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, 0), Vec3(0.5, 0.5, 1));
    cube.density = 2600.0;
    cube.applied_force = Vec3(0, 0, F);
    const BodyId b = w.add_body(cube);
    ContactModelSettings cs = contact_settings(1e10, 1e10, 30.0);
    cs.joint.tensile_strength = 0.0;
    cs.joint.bridge_tensile_strength = 1e5;
    cs.contact_damping = 0.2;
    cs.fracture_joint = {cs.joint};
    // Tension needs the contact to persist across a small opening: detect pairs up to 1 mm apart.
    cs.detection.narrow.interaction_range = cs.detection.broad.interaction_range = 1e-3;
    install_contacts(w, cs);
    const RunReport rep = run(w, dynamic_run(0.1));
    EXPECT_TRUE(rep.time_reached);
    return w.displacement(b).z();
  };
  const double held = lift(0.5e5), broken = lift(1.5e5);
  std::printf("bridge: F 0.5e5 N -> %.3g m, F 1.5e5 N -> %.3g m\n", held, broken);
  EXPECT_LT(std::abs(held), 3.0 * 0.5e5 / 1e10);
  // Closer: the static stretch 5e-6 m within 20 % (residual damped ringing at 0.1 s; measured 5.17e-6),
  // and the free flight F t^2 / (2 m) = 0.2885 m within 2 % (the bridge's stretch before breaking and
  // the elastic energy it releases; measured 0.288 m).
  EXPECT_NEAR(held, 5e-6, 1e-6);
  EXPECT_NEAR(broken, 1.5e5 * 0.01 / (2.0 * 2600.0), 0.02 * 0.2885);
}

namespace {

/// Area of the intersection of two squares centred at the origin, half-sides h1 (axis-aligned) and h2
/// (turned by phi about z) [m^2]: Sutherland-Hodgman clipping of the second by the first.
double square_intersection_area(double h1, double h2, double phi) {
  std::vector<Eigen::Vector2d> poly;
  for (const Eigen::Vector2d& c :
       {Eigen::Vector2d(h2, h2), Eigen::Vector2d(-h2, h2), Eigen::Vector2d(-h2, -h2), Eigen::Vector2d(h2, -h2)})
    poly.push_back(Eigen::Rotation2Dd(phi) * c);
  for (int axis = 0; axis < 2; ++axis)
    for (double sign : {1.0, -1.0}) {
      std::vector<Eigen::Vector2d> out;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const Eigen::Vector2d &p = poly[i], &q = poly[(i + 1) % poly.size()];
        const double dp = h1 - sign * p[axis], dq = h1 - sign * q[axis];  // >= 0 inside
        if (dp >= 0) out.push_back(p);
        if ((dp >= 0) != (dq >= 0)) out.push_back(p + (q - p) * (dp / (dp - dq)));
      }
      poly = out;
    }
  double area = 0.0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d &p = poly[i], &q = poly[(i + 1) % poly.size()];
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  return area;
}

}  // namespace

TEST(EnergyLedger, AreaChangeOfASpinningBlockIsBookedAsContactGeometry) {
  // A frictionless 1 m cube spins at 0.05 rad/s about the vertical on a fixed 0.8 m square pedestal, both
  // centred on one axis. After 17.1 deg the pedestal's corners leave the cube's base and the contact
  // polygon becomes an octagon whose area falls from 0.64 to 0.6227 m^2 at 45 deg. Area-weighted springs
  // (force = stress x area) have no force for a change of area: the springs on the area that is lost take
  // their energy away without any work, and new polygon vertices start loaded. The ledger books both as
  // contact_geometry; without it the balance does not close. By symmetry the pressure stays uniform and the
  // base level, so quasi-statically (the vertical period, 0.04 s, is far below the 16 s of the run)
  //   E = W^2 / (2 kn A),  the weight W does work W du = W^2/kn d(1/A),  so  G = -W^2 / (2 kn) (1/A_end - 1/A_0).
  // Tolerances: G within 0.1 % (the damped vertical response to the area change lags the quasi-static
  // state by about 2 zeta / omega_n = 6 ms of a 16 s change, 4e-4); the remaining imbalance (time
  // integration) below 0.1 % of |G|. Measured: 1.2e-4 and 1e-5 of |G|.
  // Both contact updates: every step (d = 0) and kept between detections (d = 1 mm, areas frozen in between).
  const double kn = 1e8, rho = 2600.0, g = 9.81, omega = 0.05, t_end = 16.0;
  for (double d : {0.0, 1e-3}) {
    SCOPED_TRACE(d);
    World w(Vec3(0, 0, -g));
    BodyDefinition pedestal;
    pedestal.shape = blocks::Polyhedron::box(Vec3(-0.4, -0.4, -1), Vec3(0.4, 0.4, 0));
    pedestal.fixed = true;
    w.add_body(pedestal);
    const double weight = rho * g, a0 = 0.64;
    const double u0 = weight / (kn * a0);
    BodyDefinition cube;
    cube.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, -u0), Vec3(0.5, 0.5, 1 - u0));
    cube.density = rho;
    cube.angular_velocity = Vec3(0, 0, omega);
    const BodyId b = w.add_body(cube);
    ContactModelSettings cs = contact_settings(kn, kn, 0.0);
    cs.contact_damping = 0.5;
    cs.geometry_update_distance = d;
    ContactModel* c = install_contacts(w, cs);
    const RunReport rep = run(w, dynamic_run(t_end));
    ASSERT_TRUE(rep.time_reached);
    const double phi = w.rotation_angle(b);
    ASSERT_NEAR(phi, omega * t_end, 1e-3 * omega * t_end);  // frictionless and centred: no torque about z
    const double a_end = square_intersection_area(0.5, 0.4, phi);
    const double G = -weight * weight / (2.0 * kn) * (1.0 / a_end - 1.0 / a0);
    const EnergyLedger& e = w.energy();
    const double imbalance = e.accounted() - e.input();
    std::printf(
        "spinning block, d = %g m: area %.5f -> %.5f m^2, contact_geometry %.6e J, closed form %.6e J; imbalance %.3e "
        "J "
        "(without the term %.3e J)\n",
        d, a0, a_end, e.contact_geometry, G, imbalance, imbalance + e.contact_geometry);
    EXPECT_NEAR(e.contact_geometry, G, 1e-3 * std::abs(G));
    EXPECT_LT(std::abs(imbalance), 1e-3 * std::abs(G));
    EXPECT_NEAR(c->geometry_energy(), e.contact_geometry, 1e-12 * std::abs(G));
  }
}
