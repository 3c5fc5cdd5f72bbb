// io/checkpoint: what write_checkpoint stores, read_checkpoint returns bit for bit (every member of the
// engine state structs, infinite bounds, empty arrays), and a damaged file is an InputError naming it.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.hpp"
#include "core/version.hpp"
#include "support/engine_scenes.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"
#include "support/run_talus.hpp"

namespace fs = std::filesystem;

namespace talus::io {
namespace {

template <class T, class Alloc>
bool same(const std::vector<T, Alloc>& x, const std::vector<T, Alloc>& y) {
  return x.size() == y.size() &&
      (x.empty() ||
       std::memcmp(static_cast<const void*>(x.data()), static_cast<const void*>(y.data()), x.size() * sizeof(T)) == 0);
}

/// A checkpoint of a block that has slid for 150 steps on a slope (contacts with shear history), with
/// hand-set values where a run leaves defaults (infinite bounds, snapshots, large counters).
Checkpoint sample() {
  engine::testing::SlopeScene s = engine::testing::slope_scene(35.0, 30.0, 1.0, 0.5);
  engine::MechanicsSettings m = engine::testing::dynamic_run(1.0);
  m.max_steps = 150;
  const engine::RunReport rep = engine::run(s.world, m);
  Checkpoint cp;
  cp.talus_version = kVersion;
  cp.case_json = R"({"case":{"name":"x"},"seed":3})";
  cp.case_hash = text_hash(cp.case_json);
  cp.seed = 0xfedcba9876543210ULL;  // beyond int64: stored as bits
  cp.body_count = s.world.body_count();
  cp.geometry_hash = s.world.geometry_hash();
  cp.world = s.world.export_state();
  // Boundary face loads of every kind (the slope scene has none of its own).
  engine::BoundaryFaceLoad pressure, stress;
  pressure.body = 0;
  pressure.face = 1;
  pressure.pressure = 2.5e5;
  stress.body = 0;
  stress.face = 2;
  stress.kind = engine::BoundaryLoadKind::Stress;
  stress.stress << -1e6, 2e3, 0, 2e3, -2e6, 1e-300, 0, 1e-300, -3e6;
  stress.traction = Vec3(1, -2, 3);
  cp.world.boundary_loads = {pressure, stress};
  cp.contacts = s.contacts->export_state();
  cp.contacts.broad_phase_bounds.front().min.x() = -std::numeric_limits<double>::infinity();
  cp.contacts.counters.by_type[3] = 0xffffffffffffffffULL;
  cp.run = rep;
  cp.next_snapshot = 200;
  cp.snapshots.push_back({0.25, {1, 2, 3, 4, 5, 6}, {1, 0, 0, 0, 0.5, 0.5, 0.5, 0.5}, {0, 0, 0, -1e-300, 7, 8}});
  return cp;
}

TEST(CheckpointFile, RoundTripIsBitExact) {
  const fs::path dir = talus::testing::fresh_dir("checkpoint_file");
  const Checkpoint a = sample();
  ASSERT_GT(a.contacts.current.size(), 0u);
  ASSERT_GT(a.world.energy.friction, 0.0);
  write_checkpoint(dir / "c.h5", a);
  EXPECT_FALSE(fs::exists(dir / "c.h5.tmp"));
  const Checkpoint b = read_checkpoint(dir / "c.h5");

  EXPECT_EQ(b.talus_version, a.talus_version);
  EXPECT_EQ(b.case_json, a.case_json);
  EXPECT_EQ(b.case_hash, a.case_hash);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.body_count, a.body_count);
  EXPECT_EQ(b.geometry_hash, a.geometry_hash);
  const engine::WorldState &x = a.world, &y = b.world;
  for (auto member :
       {&engine::WorldState::position, &engine::WorldState::velocity, &engine::WorldState::angular_momentum,
        &engine::WorldState::omega, &engine::WorldState::force, &engine::WorldState::torque,
        &engine::WorldState::contact_force, &engine::WorldState::contact_torque, &engine::WorldState::inertia,
        &engine::WorldState::applied_force, &engine::WorldState::applied_torque,
        &engine::WorldState::prescribed_velocity, &engine::WorldState::prescribed_omega,
        &engine::WorldState::initial_position})
    EXPECT_TRUE(same(x.*member, y.*member));
  EXPECT_TRUE(same(x.orientation, y.orientation));
  EXPECT_TRUE(same(x.initial_orientation, y.initial_orientation));
  EXPECT_TRUE(same(x.contact_force_abs, y.contact_force_abs));
  EXPECT_TRUE(same(x.inv_mass, y.inv_mass));
  EXPECT_EQ(std::memcmp(x.gravity.data(), y.gravity.data(), sizeof(Vec3)), 0);
  EXPECT_EQ(x.damping, y.damping);
  EXPECT_EQ(x.alpha, y.alpha);
  EXPECT_EQ(x.time, y.time);
  EXPECT_EQ(x.steps, y.steps);
  EXPECT_EQ(std::memcmp(&x.energy, &y.energy, sizeof(engine::EnergyLedger)), 0);
  EXPECT_EQ(x.local_dissipation, y.local_dissipation);
  EXPECT_EQ(x.energy_floor, y.energy_floor);
  ASSERT_EQ(y.boundary_loads.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const engine::BoundaryFaceLoad &l = x.boundary_loads[i], &r = y.boundary_loads[i];
    EXPECT_EQ(r.body, l.body);
    EXPECT_EQ(r.face, l.face);
    EXPECT_EQ(r.kind, l.kind);
    EXPECT_EQ(r.pressure, l.pressure);
    EXPECT_EQ(std::memcmp(r.traction.data(), l.traction.data(), sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(r.stress.data(), l.stress.data(), sizeof(Mat3)), 0);
  }

  const engine::ContactModelState &c = a.contacts, &d = b.contacts;
  EXPECT_EQ(c.current.a, d.current.a);
  EXPECT_EQ(c.current.b, d.current.b);
  EXPECT_EQ(c.current.feature, d.current.feature);
  EXPECT_TRUE(same(c.current.type, d.current.type));
  EXPECT_TRUE(same(c.current.point, d.current.point));
  EXPECT_TRUE(same(c.current.normal, d.current.normal));
  EXPECT_TRUE(same(c.current.area, d.current.area));
  EXPECT_TRUE(same(c.current.overlap, d.current.overlap));
  EXPECT_TRUE(same(c.current.history, d.current.history));
  EXPECT_TRUE(same(c.current.force, d.current.force));
  EXPECT_TRUE(same(c.current.normal_force, d.current.normal_force));
  EXPECT_TRUE(same(c.current.elastic, d.current.elastic));
  EXPECT_EQ(c.current.events, d.current.events);
  EXPECT_TRUE(same(c.normal_old, d.normal_old));
  EXPECT_EQ(c.fresh, d.fresh);
  EXPECT_EQ(c.keep, d.keep);
  EXPECT_TRUE(same(c.detected_position, d.detected_position));
  EXPECT_TRUE(same(c.detected_orientation, d.detected_orientation));
  EXPECT_TRUE(same(c.broad_phase_bounds, d.broad_phase_bounds));
  EXPECT_EQ(std::memcmp(&c.counters, &d.counters, sizeof(c.counters)), 0);
  EXPECT_EQ(c.broad_phase_rebuilds, d.broad_phase_rebuilds);
  EXPECT_EQ(c.need_detection, d.need_detection);
  EXPECT_EQ(c.first_evaluation, d.first_evaluation);
  EXPECT_EQ(c.detections, d.detections);
  EXPECT_EQ(c.last_dt, d.last_dt);
  EXPECT_EQ(c.elastic, d.elastic);
  EXPECT_EQ(c.friction, d.friction);
  EXPECT_EQ(c.viscous, d.viscous);

  EXPECT_EQ(b.run.steps, a.run.steps);
  EXPECT_EQ(b.run.time, a.run.time);
  EXPECT_EQ(b.run.dt, a.run.dt);
  EXPECT_EQ(b.run.critical.dt, a.run.critical.dt);
  EXPECT_EQ(b.run.critical.body, a.run.critical.body);
  EXPECT_EQ(b.run.critical.rotational, a.run.critical.rotational);
  EXPECT_TRUE(same(b.run.history, a.run.history));
  EXPECT_EQ(b.next_snapshot, a.next_snapshot);
  ASSERT_EQ(b.snapshots.size(), 1u);
  EXPECT_EQ(b.snapshots[0].time, a.snapshots[0].time);
  EXPECT_EQ(b.snapshots[0].centroids, a.snapshots[0].centroids);
  EXPECT_EQ(b.snapshots[0].rotations, a.snapshots[0].rotations);
  EXPECT_EQ(b.snapshots[0].velocity, a.snapshots[0].velocity);
  fs::remove_all(dir);
}

TEST(CheckpointFile, DamagedFilesAreInputErrorsNamingTheFile) {
  const fs::path dir = talus::testing::fresh_dir("checkpoint_damaged");
  write_checkpoint(dir / "c.h5", sample());
  const std::string bytes = talus::testing::slurp(dir / "c.h5");
  auto refused = [&](const fs::path& p, const std::string& what) {
    try {
      (void)read_checkpoint(p);
      ADD_FAILURE() << p << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), p.string());
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  for (std::size_t cut : {std::size_t{0}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    std::ofstream(dir / "t.h5", std::ios::binary) << bytes.substr(0, cut);
    refused(dir / "t.h5", "not a readable Talus checkpoint");
  }
  fs::copy_file(dir / "c.h5", dir / "m.h5");
  {
    auto f = h5::File::open(dir / "m.h5", true);
    f.remove("contacts/history");
    f.set_attribute("format_version", kCheckpointFormatVersion + 1, "/");
    f.close();
  }
  refused(dir / "m.h5", "format version " + std::to_string(kCheckpointFormatVersion + 1));
  {
    auto f = h5::File::open(dir / "m.h5", true);
    f.set_attribute("format_version", kCheckpointFormatVersion, "/");
    f.close();
  }
  refused(dir / "m.h5", "history");
  refused(dir / "absent.h5", "no such checkpoint file");
  fs::remove_all(dir);
}

TEST(CheckpointFile, MismatchedCaseSeedOrModelIsRefused) {
  const Checkpoint cp = sample();
  engine::testing::SlopeScene same_model = engine::testing::slope_scene(35.0, 30.0, 1.0, 0.5);
  engine::testing::SlopeScene other_model = engine::testing::slope_scene(35.0, 30.0, 1.0, 0.6);
  EXPECT_NO_THROW(check_checkpoint_matches(cp, "c.h5", cp.case_json, cp.seed, same_model.world));
  EXPECT_THROW(check_checkpoint_matches(cp, "c.h5", R"({"case":{"name":"y"},"seed":3})", cp.seed, same_model.world),
               InputError);
  EXPECT_THROW(check_checkpoint_matches(cp, "c.h5", cp.case_json, 4, same_model.world), InputError);
  EXPECT_THROW(check_checkpoint_matches(cp, "c.h5", cp.case_json, cp.seed, other_model.world), InputError);
  try {
    check_checkpoint_matches(cp, "c.h5", R"({"case":{"name":"y"},"seed":3})", cp.seed, same_model.world);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'/case/name'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace talus::io
