// Thread-count independence: the same scene stepped with 1, 2 and 3 OpenMP threads ends in a bitwise
// identical state (positions, orientations, velocities, angular momenta) and energy ledger, and every block's
// contact resultant is the sum of its sub-contacts' forces.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/rng.hpp"
#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

struct Outcome {
  std::uint64_t hash = 0;
  double kinetic = 0.0, elastic = 0.0, friction = 0.0;
  std::size_t contacts = 0;
  std::uint64_t detections = 0;
  /// Largest difference, over the blocks, between the contact force and force magnitude the last step gave a
  /// block and those summed here from the sub-contact list [N], and the largest magnitude [N].
  double resultant_error = 0.0, magnitude_error = 0.0, largest_magnitude = 0.0;
};

/// The per-block resultants of the last step summed directly from the sub-contact list (b receives +F, a -F),
/// against what the engine's gather gave each block: a block gathered twice, or not at all, is off by its
/// whole resultant.
void check_resultants(const World& w, const ContactModel& c, Outcome& o) {
  const SubContactArrays& list = c.sub_contacts();
  std::vector<Vec3> force(static_cast<std::size_t>(w.body_count()), Vec3::Zero());
  std::vector<double> magnitude(static_cast<std::size_t>(w.body_count()), 0.0);
  for (std::size_t s = 0; s < list.size(); ++s) {
    force[static_cast<std::size_t>(list.b[s])] += list.force[s];
    force[static_cast<std::size_t>(list.a[s])] -= list.force[s];
    magnitude[static_cast<std::size_t>(list.a[s])] += list.force[s].norm();
    magnitude[static_cast<std::size_t>(list.b[s])] += list.force[s].norm();
  }
  const WorldState state = w.export_state();
  for (BodyId i = 0; i < w.body_count(); ++i) {
    const std::size_t u = static_cast<std::size_t>(i);
    o.resultant_error = std::max(o.resultant_error, (state.bodies.contact_force[u] - force[u]).norm());
    o.magnitude_error = std::max(o.magnitude_error, std::abs(state.bodies.contact_force_abs[u] - magnitude[u]));
    o.largest_magnitude = std::max(o.largest_magnitude, magnitude[u]);
  }
}

/// 7 x 7 x 6 = 294 cubes of 0.98 m, slightly rotated, about 2 cm apart, settling on a fixed plate. Enough bodies and
/// sub-contacts that every parallel loop of the step (pose, narrow phase, laws, gather, integration)
/// really runs on several threads.
Outcome settle(int threads, double update_distance = 0.0) {
  omp_set_num_threads(threads);
  World w(Vec3(0, 0, -9.81));
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(8, 8, 0));
  base.fixed = true;
  w.add_body(base);
  Rng rng(7);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 7; ++j)
      for (int i = 0; i < 7; ++i) {
        BodyDefinition d;
        const Mat3 R = rotation_xyz_deg(Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
        d.shape = blocks::Polyhedron::box(Vec3::Constant(-0.49), Vec3::Constant(0.49))
                      .transformed(R, Vec3(i + 0.5, j + 0.5, 0.52 + 1.02 * k));
        w.add_body(d);
      }
  ContactModelSettings cs = contact_settings(1e9, 1e9, 30.0);
  // Pairs closer than 5 cm are tracked as (open) sub-contacts, so every loop over sub-contacts is long
  // from the first step, while the stacked cubes close their 2 cm gaps and start to press.
  cs.detection.narrow.interaction_range = 0.05;
  cs.detection.broad.interaction_range = 0.05;
  cs.geometry_update_distance = update_distance;
  ContactModel* c = install_contacts(w, cs);
  MechanicsSettings m;
  m.max_steps = 100;
  run(w, m);
  Outcome o{w.state_hash(),      w.energy().kinetic,       w.energy().elastic,
            w.energy().friction, c->sub_contacts().size(), c->detections()};
  check_resultants(w, *c, o);
  return o;
}

/// settle(threads, update_distance), each run once per test program (the tests compare the same runs).
const Outcome& settled(int threads, double update_distance = 0.0) {
  static std::map<std::pair<int, double>, Outcome> runs;
  const auto key = std::make_pair(threads, update_distance);
  auto it = runs.find(key);
  if (it == runs.end()) it = runs.emplace(key, settle(threads, update_distance)).first;
  return it->second;
}

// The gather (docs/engine.md, "contacts.gather") walks per-block lists of the pairs that carry force, kept
// across steps and updated pair by pair: every block must get the resultant of exactly its sub-contacts, with
// any number of threads. The sums here run in another order than the engine's, so they agree to rounding:
// 1e-12 of the largest magnitude (a few hundred terms of one block, each rounded to 1.1e-16 relative).
void expect_resultants_exact(const Outcome& o, const char* what) {
  ASSERT_GT(o.largest_magnitude, 1e3) << what << ": the cubes did not press on each other";
  EXPECT_LE(o.resultant_error, 1e-12 * o.largest_magnitude) << what;
  EXPECT_LE(o.magnitude_error, 1e-12 * o.largest_magnitude) << what;
}

}  // namespace

TEST(Parallel, OneAndTwoThreadsGiveIdenticalStates) {
  const Outcome& one = settled(1);
  const Outcome& two = settled(2);
  EXPECT_GT(one.contacts, 256u);  // the contact loops did run in parallel
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_EQ(one.kinetic, two.kinetic);
  EXPECT_EQ(one.elastic, two.elastic);
  EXPECT_EQ(one.friction, two.friction);
  EXPECT_EQ(one.contacts, two.contacts);
  expect_resultants_exact(one, "1 thread");
  expect_resultants_exact(two, "2 threads");
}

TEST(Parallel, IncrementalContactUpdateOneAndTwoThreadsGiveIdenticalStates) {
  // With a geometry update distance most steps skip the detection and advance the sub-contacts from the
  // rigid motion, reusing the per-body gather lists of the last detection; that path must be as
  // thread-count independent as the full one.
  const Outcome& one = settled(1, 2e-3);
  const Outcome& two = settled(2, 2e-3);
  EXPECT_GT(one.contacts, 256u);
  EXPECT_LT(one.detections, 100u);  // some of the 100 steps took the kinematic path
  EXPECT_EQ(one.hash, two.hash);
  EXPECT_EQ(one.kinetic, two.kinetic);
  EXPECT_EQ(one.elastic, two.elastic);
  EXPECT_EQ(one.friction, two.friction);
  EXPECT_EQ(one.contacts, two.contacts);
  expect_resultants_exact(one, "1 thread, incremental");
  expect_resultants_exact(two, "2 threads, incremental");
}

// Three threads: two thread boundaries in the chunks, on the full and the incremental path.
TEST(Parallel, ThreeThreadsGiveTheStateOfOneAndEveryBlockItsResultant) {
  for (const double distance : {0.0, 2e-3}) {
    const Outcome &one = settled(1, distance), &three = settled(3, distance);
    EXPECT_EQ(one.hash, three.hash) << "d = " << distance;
    EXPECT_EQ(one.elastic, three.elastic) << "d = " << distance;
    expect_resultants_exact(three, "3 threads");
  }
}
