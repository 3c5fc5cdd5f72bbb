// Geometry update distance d > 0 on a freshly cut, regular rock mass (tests/support/rock_mass.hpp):
// the unit cubes start exactly touching, so the contacts of diagonal neighbours (along an edge or at a
// corner) have a tie of axes at gap 0. The ContactModel re-detects a pair as soon as its blocks may have
// moved by half its normal margin (0 for a tie), so with d = 1 mm such a contact must not be frozen with
// the normal picked at the first detection; the relaxed mass must match d = 0 and the closed form, with
// far fewer narrow-phase pair tests.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "support/rock_mass.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "support/engine_scenes.hpp"

namespace talus::engine {
namespace {

struct Relaxed {
  double elastic = 0.0;            ///< [J]
  std::size_t lowest_joints = 0;   ///< horizontal face-face joints found above the fixed layer
  double worst_joint_error = 0.0;  ///< largest |F - weight above| / weight above over them [-]
  std::uint64_t pairs_tested = 0;
  std::int64_t steps = 0;
  bool converged = false;
};

constexpr int kEdge = 3;                   // blocks per edge: 3^3 unit cubes, bottom layer fixed
constexpr double kDensity = 2600.0;        // [kg/m^3]
constexpr double kNormalStiffness = 1e10;  // [Pa/m]

Relaxed relax(double update_distance) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(kEdge, kDensity);
  World& w = scene.world;
  ContactModelSettings cs;
  cs.joint.normal_stiffness = kNormalStiffness;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = 30.0;
  cs.geometry_update_distance = update_distance;
  ContactModel* contacts = install_contacts(w, cs);
  const RunReport rep = run(w, scenes::rock_mass_relaxation(20000));
  Relaxed out;
  out.elastic = contacts->elastic_energy();
  out.pairs_tested = contacts->counters().pairs_tested;
  out.steps = rep.steps;
  out.converged = rep.converged;
  // Horizontal joints above the fixed layer (face-face, normal along z, at z = 1): the vertical force of
  // each, summed over its sub-contacts. Edge and corner contacts taking load would show as a shortfall
  // (the total across z = 1 is the weight above whatever carries it, so only the face-face part tells).
  const auto joint_force = scenes::lowest_joint_forces(contacts->sub_contacts());
  out.lowest_joints = joint_force.size();
  const double expected = (kEdge - 1) * kDensity * 9.81;
  for (const auto& [pair, f] : joint_force)
    out.worst_joint_error = std::max(out.worst_joint_error, std::abs(f - expected) / expected);
  return out;
}

TEST(RockMass, UpdateDistanceGivesTheClosedFormJointStressesWithFewerPairTests) {
  // Closed form: each column of kEdge cubes (mass rho a^3 = 2600 kg) on a fixed cube. The horizontal
  // joint with j free blocks above carries F_j = j m g on A = 1 m^2 and stores F_j^2 / (2 kn A); vertical
  // joints and the edge and corner contacts carry nothing (the columns do not push sideways).
  const double closed_form = scenes::rock_mass_closed_form_energy(kEdge, kDensity, kNormalStiffness);

  const Relaxed exact = relax(0.0);
  const Relaxed incremental = relax(1e-3);
  std::printf("d = 0: E = %.4f J, lowest joints %zu worst error %.2e, %llu pair tests, %lld steps\n", exact.elastic,
              exact.lowest_joints, exact.worst_joint_error, static_cast<unsigned long long>(exact.pairs_tested),
              static_cast<long long>(exact.steps));
  std::printf(
      "d = 1 mm: E = %.4f J, lowest joints %zu worst error %.2e, %llu pair tests, %lld steps; closed form %.4f J\n",
      incremental.elastic, incremental.lowest_joints, incremental.worst_joint_error,
      static_cast<unsigned long long>(incremental.pairs_tested), static_cast<long long>(incremental.steps),
      closed_form);
  ASSERT_TRUE(exact.converged);
  ASSERT_TRUE(incremental.converged);
  // Relaxed to ratio_max 2e-5: the residual out-of-balance force moves the energy by far less than 0.5 %
  // (measured: 1e-4 relative). Without the margin rule d = 1 mm is 21 % low here (1.150 J against
  // 1.464 J, worst lowest joint 38 % short), 35 % low on the 6^3 mass.
  EXPECT_NEAR(exact.elastic, closed_form, 0.005 * closed_form);
  EXPECT_NEAR(incremental.elastic, closed_form, 0.005 * closed_form);
  EXPECT_NEAR(incremental.elastic, exact.elastic, 0.005 * exact.elastic);
  // Stress on the lowest joints = weight above / area (a point/edge contact taking load would show here).
  EXPECT_EQ(exact.lowest_joints, std::size_t(kEdge * kEdge));
  EXPECT_EQ(incremental.lowest_joints, std::size_t(kEdge * kEdge));
  EXPECT_LT(exact.worst_joint_error, 0.005);
  EXPECT_LT(incremental.worst_joint_error, 0.005);
  // The saving is real: per step, d = 1 mm tests at most a fifth of the pairs d = 0 tests (measured: 4.4
  // against 122.6 per step at the default normal_margin_tolerance 1e-7, 11.9 at 1e-9; a tie is re-detected
  // while its blocks move relative to each other, then kept).
  const double per_step_exact = double(exact.pairs_tested) / double(exact.steps);
  const double per_step_incremental = double(incremental.pairs_tested) / double(incremental.steps);
  EXPECT_LT(per_step_incremental, per_step_exact / 5.0);
}

/// The 6^3 mass (180 free blocks), d = 1 mm, relaxed as above at the given normal_margin_tolerance; asserts
/// the closed form (the horizontal joint with j free blocks above carries j m g) within `bound` and the
/// energy balance.
void six_cubed_mass_matches_the_closed_form(double tolerance, double bound) {
  constexpr int n = 6;
  scenes::RockMassScene scene = scenes::rock_mass_scene(n, kDensity);
  ContactModelSettings cs = scenes::rock_mass_contacts(1e-3);
  cs.normal_margin_tolerance = tolerance;
  ContactModel* contacts = install_contacts(scene.world, cs);
  const RunReport rep = run(scene.world, scenes::rock_mass_relaxation(20000));
  EXPECT_TRUE(rep.converged);
  const double mg = kDensity * 9.81;
  const double closed_form = scenes::rock_mass_closed_form_energy(n, kDensity, cs.joint.normal_stiffness);
  EXPECT_NEAR(contacts->elastic_energy(), closed_form, bound * closed_form);
  const auto joint_force = scenes::lowest_joint_forces(contacts->sub_contacts());
  EXPECT_EQ(joint_force.size(), std::size_t(n * n));
  for (const auto& [pair, f] : joint_force) EXPECT_NEAR(f, (n - 1) * mg, bound * (n - 1) * mg);
  // Energy balance. Measured: -2.6e-5 at the default tolerance and -1.1e-6 at 1e-9 (the kept sub-contacts'
  // rigid-motion overlap update is first order in the rotation); bound 1e-4.
  EXPECT_LT(std::abs(scene.world.energy().balance_error()), 1e-4);
}

TEST(RockMass, SixCubedMassRelaxesToTheClosedFormAtTheDefaultMarginTolerance) {
  // Measured with bench/engine/margin_sweep.cpp (docs/performance/engine.md, "Normal-margin tolerance"):
  // worst lowest joint 4.5e-6 at every tolerance from 1e-9 to 1e-3. Bound 1e-3: 200x the measured error.
  ASSERT_EQ(scenes::rock_mass_contacts(1e-3).normal_margin_tolerance, ContactModelSettings{}.normal_margin_tolerance);
  six_cubed_mass_matches_the_closed_form(ContactModelSettings{}.normal_margin_tolerance, 1e-3);
}

TEST(RockMass, SixCubedMassRelaxesToTheClosedFormAtTheSmallestMarginTolerance) {
  // At t = 1e-9 every tie is re-detected at every step while the mass settles, so every detection must
  // keep the common-plane search from taking a rounding-tilted edge axis of two nearly parallel edges
  // (NormalMargin.NearlyParallelEdgesDoNotBringASeparationTheyDoNotHave): such an axis leaves a lowest joint
  // percent-level off. Bound 1e-3 as above.
  six_cubed_mass_matches_the_closed_form(1e-9, 1e-3);
}

/// The 3^3 mass with d = 1 mm, stepped by hand (no run loop) with the relax defaults.
struct SteppedMass {
  scenes::RockMassScene scene;
  ContactModel* contacts = nullptr;
  double dt = 0.0;
  explicit SteppedMass(bool split_layout = true, int edge = kEdge) : scene(scenes::rock_mass_scene(edge, kDensity)) {
    ContactModelSettings cs;
    cs.split_layout = split_layout;
    cs.joint.normal_stiffness = kNormalStiffness;
    cs.joint.shear_stiffness = 1e9;
    cs.joint.friction_angle = 30.0;
    cs.geometry_update_distance = 1e-3;
    contacts = install_contacts(scene.world, cs);
    scene.world.set_damping(DampingKind::Local, 0.8);
    CriticalStep critical;
    dt = choose_time_step(scene.world, MechanicsSettings{}, critical);
  }
  void steps(int n) {
    for (int k = 0; k < n; ++k) scene.world.step(dt);
  }
};

TEST(RockMass, RestartWithTheMarginStateIsBitIdentical) {
  // Restart at step 60 (the mass is settling: ties are being re-detected, other pairs are kept with a
  // drift under way). The per-sub-contact normal margin and drift are part of the checkpoint state; a
  // restart that dropped the drift re-detects different pairs (control).
  SteppedMass straight;
  straight.steps(120);
  SteppedMass first;
  first.steps(60);
  const WorldState world = first.scene.world.export_state();
  const ContactModelState contacts = first.contacts->export_state();
  ASSERT_GT(contacts.current.size(), 0u);
  SteppedMass second;
  second.scene.world.import_state(world);
  second.contacts->import_state(contacts);
  second.steps(60);
  EXPECT_EQ(second.scene.world.state_hash(), straight.scene.world.state_hash());
  EXPECT_EQ(second.contacts->counters().pairs_tested, straight.contacts->counters().pairs_tested);
  EXPECT_EQ(second.contacts->detections(), straight.contacts->detections());

  ContactModelState no_drift = contacts;
  std::fill(no_drift.current.drift.begin(), no_drift.current.drift.end(), 0.0);
  SteppedMass control;
  control.scene.world.import_state(world);
  control.contacts->import_state(no_drift);
  control.steps(60);
  EXPECT_NE(control.contacts->counters().pairs_tested, straight.contacts->counters().pairs_tested);
}

TEST(InertTie, CarriesNothingWhileKeptAndIsRevisitedWhenItCouldHaveAnArea) {
  // Two unit cubes, diagonal neighbours touching along the edge x = 1, z = 1 (coplanar faces side by side:
  // area 0, an inert pair, docs/engine.md), d = 1 mm, no gravity. The upper one moves at v (-1, 0, -1) into
  // the lower one's corner, so the strip in which their faces overlap widens from 0. While the pair is kept
  // its sub-contacts carry exactly nothing and keep their history; the approach rule (an inert pair under a
  // law without tension, docs/engine.md) must re-detect it before it can be t (r_a + r_b) / 2 deep along
  // its normal (x or z: the motion has the component v along either) plus two steps (a step's approach is
  // added in its law pass and checked at the start of the next step), that is after a relative displacement
  // of sqrt(2) times that, and then it has an area and pushes back. Without the drift of inert sub-contacts
  // the pair would keep area 0 for good (the blocks move far less than d).
  const double v = 1e-5;  // [m/s] per axis
  World w = testing::block_on_unit_cube(blocks::Polyhedron::box(Vec3(1, 0, 1), Vec3(2, 1, 2)), Vec3(-v, 0, -v));
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 1e10;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = 30.0;
  cs.geometry_update_distance = 1e-3;
  ContactModel* contacts = install_contacts(w, cs);
  w.set_damping(DampingKind::None, 0.0);
  const double dt = 1e-4, radii = 2.0 * std::sqrt(3.0) / 2.0;
  const double bound = std::sqrt(2.0) * (0.5 * cs.normal_margin_tolerance * radii + 2.0 * v * dt);  // [m]
  std::uint64_t tests0 = 0;
  int kept_steps = 0;
  for (int k = 0; k < 2000; ++k) {
    w.step(dt);
    const SubContactArrays& sc = contacts->sub_contacts();
    ASSERT_GT(sc.size(), 0u) << "step " << k;
    double area = 0.0, force = 0.0;
    for (std::size_t s = 0; s < sc.size(); ++s) {
      area += sc.area[s];
      force += sc.force[s].norm();
      if (sc.area[s] == 0.0) {
        EXPECT_EQ(sc.normal_force[s], 0.0);
        EXPECT_EQ(sc.elastic[s], 0.0);
        EXPECT_EQ(sc.history[s].shear,
                  (std::array<double, 3>{0.0, 0.0, 0.0}));  // a new contact has none, and it is kept
      }
    }
    const double moved = std::sqrt(2.0) * v * dt * (k + 1);  // relative displacement [m]
    if (area == 0.0) {
      EXPECT_EQ(force, 0.0) << "step " << k;
      EXPECT_LE(moved, bound) << "the inert tie was not revisited in time, step " << k;
      if (k > 0 && contacts->counters().pairs_tested == tests0) ++kept_steps;
    } else {
      EXPECT_GT(force, 0.0) << "step " << k;
      std::printf("inert tie: area %.3e m^2 after %d steps (%.3e m moved, bound %.3e m), %d kept steps\n", area, k + 1,
                  moved, bound, kept_steps);
      EXPECT_GT(kept_steps, 10);  // it was kept (not re-detected every step) while inert
      return;
    }
    tests0 = contacts->counters().pairs_tested;
  }
  ADD_FAILURE() << "the pair never had an area";
}

TEST(InertTie, SlidingAlongItsEdgeOrSeparatingIsKeptUnlessTheJointHasTension) {
  // The diagonal neighbours of the test above, the upper one moving at v along their common edge (y) or
  // away from the lower one (+x, +z), 1e-7 m per step: more than the tie's margin allowance t (r_a + r_b) / 2
  // = 8.7e-8 m. Neither motion makes the pair deeper along its normal (x or z), so under a law without
  // tension the approach rule keeps it for all 200 steps (no narrow-phase test after the first), with area 0
  // and no force: the exact answer, as the faces stay side by side or part. A joint with tensile strength
  // could pull on what a re-detection finds, so its inert pairs follow the normal-margin rule: re-detected as
  // soon as the drift passes the allowance, here every other step (a pair's drift restarts at its detection
  // and grows from the next law pass). Parting, the tie is then a bonded edge-edge contact across the gap
  // (point-like, area A_eq) that pulls back: the force the approach rule would have missed.
  const double v = 1e-3, dt = 1e-4;
  for (const Vec3& velocity : {Vec3(0, v, 0), Vec3(Vec3(v, 0, v) / std::sqrt(2.0))}) {
    for (double tensile : {0.0, 1e5}) {
      World w = testing::block_on_unit_cube(blocks::Polyhedron::box(Vec3(1, 0, 1), Vec3(2, 1, 2)), velocity);
      ContactModelSettings cs = testing::contact_settings(1e10, 1e9, 30.0);
      cs.joint.tensile_strength = tensile;
      cs.geometry_update_distance = 1e-3;
      ContactModel* contacts = install_contacts(w, cs);
      w.set_damping(DampingKind::None, 0.0);
      w.step(dt);
      const std::uint64_t tests0 = contacts->counters().pairs_tested;
      ASSERT_GT(tests0, 0u);
      SCOPED_TRACE("velocity " + std::to_string(velocity.x()) + " " + std::to_string(velocity.y()) + ", tensile " +
                   std::to_string(tensile));
      double pull = 0.0;  // largest force seen [N]
      for (int k = 1; k < 200; ++k) {
        w.step(dt);
        const SubContactArrays& sc = contacts->sub_contacts();
        for (std::size_t s = 0; s < sc.size(); ++s) {
          pull = std::max(pull, sc.force[s].norm());
          if (tensile == 0.0) {
            ASSERT_EQ(sc.area[s], 0.0) << "step " << k;
          }
        }
      }
      const std::uint64_t redetections = contacts->counters().pairs_tested - tests0;
      if (tensile == 0.0) {
        EXPECT_EQ(redetections, 0u);
        EXPECT_EQ(pull, 0.0);
        EXPECT_EQ(w.velocity(1), velocity);  // nothing pushed or pulled
      } else {
        if (velocity.x() > 0.0) {
          EXPECT_GT(redetections, 0u);  // then the edge-edge contact's own margin applies
          EXPECT_GT(pull, 0.0);
        } else {
          EXPECT_GE(redetections, 99u);  // every other step of the 199
        }
      }
    }
  }
}

TEST(RockMass, StorageWithHolesStepsAsACompactList) {
  // A margin re-detection that changes a pair's sub-contact count leaves a hole in the storage or moves the
  // pair to its end (docs/engine.md, "Storage"); below 1/32 of the list (always here: the 3^3 mass has a
  // few hundred sub-contacts) the holes stay. A model restored from its own exported state after every
  // step is compact. Both must step bit for bit alike and list the same sub-contacts in key order.
  SteppedMass holes, compact;
  std::size_t count_changes = 0;
  std::map<std::pair<BodyId, BodyId>, std::size_t> last;
  for (int k = 0; k < 120; ++k) {
    holes.steps(1);
    compact.steps(1);
    compact.contacts->import_state(compact.contacts->export_state());
    std::map<std::pair<BodyId, BodyId>, std::size_t> counts;
    const SubContactArrays& sc = holes.contacts->sub_contacts();
    for (std::size_t s = 0; s < sc.size(); ++s) ++counts[{sc.a[s], sc.b[s]}];
    if (k > 0)
      for (const auto& [pair, n] : counts)
        if (last.count(pair) && last.at(pair) != n) ++count_changes;
    last = counts;
  }
  EXPECT_GT(count_changes, 0u);  // the holes were exercised
  EXPECT_EQ(holes.scene.world.state_hash(), compact.scene.world.state_hash());
  const SubContactArrays& x = holes.contacts->sub_contacts();
  const SubContactArrays& y = compact.contacts->sub_contacts();
  ASSERT_EQ(x.size(), y.size());
  for (std::size_t s = 0; s < x.size(); ++s) {
    ASSERT_TRUE(x.a[s] == y.a[s] && x.b[s] == y.b[s] && x.feature[s] == y.feature[s]) << s;
    if (s > 0) {  // keys in order (not strictly: the narrow phase can report an edge-edge feature id twice)
      EXPECT_FALSE(std::make_tuple(x.a[s], x.b[s], x.feature[s]) <
                   std::make_tuple(x.a[s - 1], x.b[s - 1], x.feature[s - 1]));
    }
    EXPECT_EQ(std::memcmp(&x.history[s], &y.history[s], sizeof(joints::ContactHistory)), 0) << s;
    EXPECT_EQ(x.force[s], y.force[s]) << s;
    EXPECT_EQ(x.drift[s], y.drift[s]) << s;
  }
}

TEST(RockMass, SplitStorageStepsAsTheKeyOrder) {
  // The incremental path stores the approach rule's pairs (the inert edge and corner ties of a cut mass) after
  // the others (ContactModelSettings::split_layout, docs/engine.md, "Storage"); the law pass and the gather
  // walk the pairs in pair order whatever the storage. The same 4^3 mass stepped with the split layout and with
  // the list in key order must step bit for bit alike and list the same sub-contacts.
  SteppedMass split(true, 4), ordered(false, 4);
  bool was_split = false;
  for (int k = 0; k < 120; ++k) {
    split.steps(1);
    ordered.steps(1);
    was_split = was_split || split.contacts->storage_split();
    EXPECT_FALSE(ordered.contacts->storage_split());
  }
  EXPECT_TRUE(was_split);  // the split layout was exercised
  EXPECT_EQ(split.scene.world.state_hash(), ordered.scene.world.state_hash());
  EXPECT_EQ(split.contacts->elastic_energy(), ordered.contacts->elastic_energy());
  const ContactModelState x = split.contacts->export_state(), y = ordered.contacts->export_state();
  ASSERT_EQ(x.current.size(), y.current.size());
  ASSERT_GT(x.current.size(), 1000u);
  for (std::size_t s = 0; s < x.current.size(); ++s) {
    ASSERT_TRUE(x.current.a[s] == y.current.a[s] && x.current.b[s] == y.current.b[s] &&
                x.current.feature[s] == y.current.feature[s])
        << s;
    EXPECT_EQ(std::memcmp(&x.current.history[s], &y.current.history[s], sizeof(joints::ContactHistory)), 0) << s;
    EXPECT_EQ(x.current.force[s], y.current.force[s]) << s;
    EXPECT_EQ(x.current.drift[s], y.current.drift[s]) << s;
    EXPECT_EQ(x.slots.keep[s], y.slots.keep[s]) << s;
    EXPECT_EQ(x.slots.fresh[s], y.slots.fresh[s]) << s;
  }
  // And a restart from the split model's state (restored in key order) goes on bit for bit.
  SteppedMass restarted(true, 4);
  restarted.scene.world.import_state(split.scene.world.export_state());
  restarted.contacts->import_state(x);
  split.steps(40);
  restarted.steps(40);
  EXPECT_EQ(split.scene.world.state_hash(), restarted.scene.world.state_hash());
}

}  // namespace
}  // namespace talus::engine
