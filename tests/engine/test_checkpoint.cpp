// Checkpoint and restart at the engine level: a run interrupted after N steps, exported, imported into a
// freshly built world and contact model and continued, must end bit for bit where the uninterrupted run
// ends (World::state_hash, every sub-contact history byte, energies, history records, counters).
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <optional>

#include "core/error.hpp"
#include "support/engine_scenes.hpp"

namespace talus::engine {
namespace {

using testing::slope_scene;
using testing::SlopeScene;

/// A block on a 35 deg slope with a 30 deg friction angle: it slides, so the shear history (stored shear
/// traction, slip) carries the state; viscous damping makes the contact dissipate too.
SlopeScene sliding_block(double update_distance) {
  SlopeScene s = slope_scene(35.0, 30.0, 1.0, 0.5);
  ContactModelSettings cs = testing::contact_settings(1e9, 1e9, 30.0);
  cs.contact_damping = 0.2;
  cs.geometry_update_distance = update_distance;
  s.contacts = install_contacts(s.world, cs);
  return s;
}

MechanicsSettings settings() {
  MechanicsSettings m = testing::dynamic_run(0.04);
  m.history_interval = 10;
  return m;
}

struct Saved {
  WorldState world;
  ContactModelState contacts;
  RunReport report;
};

/// Runs until the history record of step `stop_at`, raising the stop flag there; returns the checkpoint.
Saved run_until(SlopeScene& s, std::int64_t stop_at) {
  std::atomic<bool> stop{false};
  std::optional<Saved> saved;
  RunControl control;
  control.stop = &stop;
  control.checkpoint = [&](const RunReport& so_far) {
    saved = Saved{s.world.export_state(), s.contacts->export_state(), so_far};
  };
  const RunReport rep = run(
      s.world, settings(),
      [&](std::int64_t done, std::int64_t) {
        if (done == stop_at) stop = true;
      },
      control);
  EXPECT_EQ(rep.stop_reason, "interrupted");
  EXPECT_EQ(s.world.steps(), stop_at);
  EXPECT_TRUE(saved.has_value());
  return *saved;
}

bool same_bytes(const HugePageVector<joints::ContactHistory>& x, const HugePageVector<joints::ContactHistory>& y) {
  return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
}

class CheckpointRestart : public ::testing::TestWithParam<double> {};

TEST_P(CheckpointRestart, RestartedRunIsBitIdenticalToStraightRun) {
  const double d = GetParam();
  SlopeScene straight = sliding_block(d);
  const RunReport full = run(straight.world, settings());
  ASSERT_EQ(full.stop_reason, "time reached");
  // History matters here: the block slid (friction work) and the contact carried shear.
  ASSERT_GT(straight.world.energy().friction, 0.0);
  ASSERT_GT(straight.contacts->sub_contacts().size(), 0u);
  // With an update distance the kinematic contact update between detections is exercised too.
  if (d > 0) {
    ASSERT_LT(straight.contacts->detections(), static_cast<std::uint64_t>(full.steps) / 2);
  }

  SlopeScene first = sliding_block(d);
  const Saved cp = run_until(first, 200);
  ASSERT_LT(200, full.steps);

  SlopeScene second = sliding_block(d);
  second.world.import_state(cp.world);
  second.contacts->import_state(cp.contacts);
  RunControl resume;
  resume.resume = &cp.report;
  const RunReport rest = run(second.world, settings(), {}, resume);

  EXPECT_EQ(rest.stop_reason, full.stop_reason);
  EXPECT_EQ(rest.steps, full.steps);
  EXPECT_EQ(second.world.state_hash(), straight.world.state_hash());
  EXPECT_EQ(std::memcmp(&second.world.energy(), &straight.world.energy(), sizeof(EnergyLedger)), 0);
  const SubContactArrays& x = second.contacts->sub_contacts();
  const SubContactArrays& y = straight.contacts->sub_contacts();
  EXPECT_TRUE(same_bytes(x.history, y.history));
  EXPECT_EQ(x.feature, y.feature);
  EXPECT_EQ(x.events, y.events);
  EXPECT_EQ(second.contacts->detections(), straight.contacts->detections());
  EXPECT_EQ(second.contacts->broad_phase_rebuilds(), straight.contacts->broad_phase_rebuilds());
  EXPECT_EQ(second.contacts->counters().pairs_tested, straight.contacts->counters().pairs_tested);
  ASSERT_EQ(rest.history.size(), full.history.size());
  for (std::size_t k = 0; k < full.history.size(); ++k) {
    EXPECT_EQ(rest.history[k].step, full.history[k].step);
    EXPECT_EQ(std::memcmp(&rest.history[k].time, &full.history[k].time, sizeof(HistoryRecord) - sizeof(std::int64_t)),
              0)
        << "history record " << k;
  }
}

// The control experiment: restoring the blocks but not the contact histories changes the result, so the
// test above does detect a checkpoint that forgets the contact state.
TEST_P(CheckpointRestart, ForgettingTheContactStateChangesTheResult) {
  const double d = GetParam();
  SlopeScene straight = sliding_block(d);
  (void)run(straight.world, settings());
  SlopeScene first = sliding_block(d);
  const Saved cp = run_until(first, 200);
  SlopeScene second = sliding_block(d);
  second.world.import_state(cp.world);
  RunControl resume;
  resume.resume = &cp.report;
  (void)run(second.world, settings(), {}, resume);
  EXPECT_NE(second.world.state_hash(), straight.world.state_hash());
}

INSTANTIATE_TEST_SUITE_P(UpdateDistance, CheckpointRestart, ::testing::Values(0.0, 1e-4));

TEST(Determinism, TwoSeparateRunsGiveTheSameStateHash) {
  SlopeScene a = sliding_block(0.0), b = sliding_block(0.0);
  (void)run(a.world, settings());
  (void)run(b.world, settings());
  EXPECT_EQ(a.world.state_hash(), b.world.state_hash());
}

TEST(Checkpoint, ImportRejectsAStateOfAnotherWorld) {
  SlopeScene a = sliding_block(0.0);
  WorldState s = a.world.export_state();
  s.bodies.position.pop_back();
  EXPECT_THROW(a.world.import_state(s), InputError);
  ContactModelState c = a.contacts->export_state();
  c.detected.position.emplace_back(Vec3::Zero());
  EXPECT_THROW(a.contacts->import_state(c), InputError);
}

TEST(Checkpoint, GeometryHashNamesTheModel) {
  SlopeScene a = sliding_block(0.0), b = sliding_block(0.0);
  SlopeScene c = slope_scene(35.0, 30.0, 1.0, 0.6);
  EXPECT_EQ(a.world.geometry_hash(), b.world.geometry_hash());
  EXPECT_NE(a.world.geometry_hash(), c.world.geometry_hash());
}

}  // namespace
}  // namespace talus::engine
