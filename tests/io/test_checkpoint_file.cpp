// io/checkpoint: what write_checkpoint stores, read_checkpoint returns bit for bit (every member of the
// engine state structs, infinite bounds, empty arrays), and a damaged file is an InputError naming it. The
// per-body and per-sub-contact arrays and the history record are walked through their field lists
// (engine/body_state.hpp, engine/sub_contact_store.hpp, joints/contact_history.hpp), so a field added there is
// checked here without a change to this test.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>

#include "core/error.hpp"
#include "core/fields.hpp"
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

/// Every field of a field-listed struct (core/fields.hpp) is bitwise the same in x and y.
template <class S>
void expect_same_fields(const S& x, const S& y) {
  for_each_field_pair(x, y, [](const char* name, const auto& u, const auto& v) { EXPECT_TRUE(same(u, v)) << name; });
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
  expect_same_fields(x.bodies, y.bodies);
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
  expect_same_fields(c.current, d.current);
  expect_same_fields(c.slots, d.slots);
  expect_same_fields(c.detected, d.detected);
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

/// Fills every element of `v` (n of them) with values that differ between elements and from the default of the
/// type, `seed` making the arrays differ from one another.
template <class T>
T value(std::size_t k, int seed) {
  const double x = 1.25 + static_cast<double>(seed) * 1000.0 + static_cast<double>(k);
  if constexpr (std::is_same_v<T, double>) {
    return k == 1 ? -0.0 : k == 2 ? std::numeric_limits<double>::infinity() : x;
  } else if constexpr (std::is_same_v<T, Vec3>) {
    return Vec3(x, -x, k == 0 ? -0.0 : 1e-300 * x);
  } else if constexpr (std::is_same_v<T, Quat>) {
    return Quat(x, 0.5, -x, k == 0 ? -0.0 : 2.0 * x);
  } else if constexpr (std::is_same_v<T, joints::ContactHistory>) {
    // every stored field of the record (the padding stays 0, as the engine keeps it)
    joints::ContactHistory h;
    int field = 0;
    for (const joints::HistoryField& f : joints::kHistoryFields) {
      auto* base = reinterpret_cast<unsigned char*>(&h) + f.offset;
      for (std::size_t c = 0; c < f.count; ++c, ++field) {
        if (f.kind == joints::HistoryField::kDouble) {
          const double y = x + 0.125 * field;
          std::memcpy(base + c * sizeof(double), &y, sizeof y);
        } else if (f.kind == joints::HistoryField::kUint32) {
          const std::uint32_t y = 0x80000000u | static_cast<std::uint32_t>(seed * 64 + static_cast<int>(k) + field);
          std::memcpy(base + c * sizeof y, &y, sizeof y);
        }
      }
    }
    return h;
  } else if constexpr (std::is_same_v<T, contact::ContactType>) {
    return static_cast<T>(1 + (k + static_cast<std::size_t>(seed)) % (contact::kContactTypeCount - 1));
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    return 0xf000000000000000ULL + static_cast<std::uint64_t>(seed) * 4096 + k;
  } else {  // small integers: ids, flags, event bits
    return static_cast<T>(1 + (k * 7 + static_cast<std::size_t>(seed)) % 100);
  }
}

/// Fills `v` with n values that differ between elements and from the default of the type, `seed` making the
/// arrays differ from one another.
template <class T, class Alloc>
void fill(std::vector<T, Alloc>& v, std::size_t n, int seed) {
  std::vector<T> values;
  for (std::size_t k = 0; k < n; ++k) values.push_back(value<T>(k, seed));
  v.assign(values.begin(), values.end());
}

template <class S>
void fill_fields(S& s, std::size_t n, int& seed) {
  for_each_field(s, [&](const char*, auto& array) { fill(array, n, ++seed); });
}

// Every declared per-body and per-sub-contact field (and every field of the history record) round-trips: each is
// filled with values of its own, unlike any default, so a field the writer or the reader skipped would come back
// empty or different and fail here.
TEST(CheckpointFile, EveryDeclaredFieldRoundTrips) {
  const fs::path dir = talus::testing::fresh_dir("checkpoint_fields");
  Checkpoint a;
  a.talus_version = kVersion;
  a.case_json = "{}";
  int seed = 0;
  fill_fields(a.world.bodies, 5, seed);
  fill_fields(a.contacts.current, 7, seed);
  fill_fields(a.contacts.slots, 7, seed);
  fill_fields(a.contacts.detected, 5, seed);
  a.run.dt = 1e-3;
  write_checkpoint(dir / "c.h5", a);
  const Checkpoint b = read_checkpoint(dir / "c.h5");
  expect_same_fields(a.world.bodies, b.world.bodies);
  expect_same_fields(a.contacts.current, b.contacts.current);
  expect_same_fields(a.contacts.slots, b.contacts.slots);
  expect_same_fields(a.contacts.detected, b.contacts.detected);
  // The history field by field, by name (the record compare above covers the bytes).
  ASSERT_EQ(b.contacts.current.history.size(), 7u);
  for (const joints::HistoryField& f : joints::kHistoryFields)
    for (std::size_t k = 0; k < 7; ++k)
      EXPECT_EQ(
          std::memcmp(reinterpret_cast<const unsigned char*>(&a.contacts.current.history[k]) + f.offset,
                      reinterpret_cast<const unsigned char*>(&b.contacts.current.history[k]) + f.offset, f.bytes()),
          0)
          << f.name;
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
