/// Stage "mechanics": builds the World from the cut model (if the cut stage ran) or from the case's
/// [[block]]s, relaxes it to equilibrium or runs it dynamically, and writes the `mechanics` summary keys
/// (docs/summary/engine.md), the time series mechanics_history.csv with its charts, and (for a cut model)
/// snapshots in results.h5.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "app/stage.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/chart.hpp"
#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "io/summary.hpp"

namespace talus::app {

namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

/// Rotation since the start as three angles about x, then y, then z (fixed axes) [deg] — the convention
/// of [[block]] rotation.
/// R = Rz(c) Ry(b) Rx(a): b = -asin R20 in [-90, 90], a = atan2(R21, R22), c = atan2(R10, R00), so that
/// a small rotation gives small angles.
Vec3 xyz_angles_deg(const Quat& q) {
  const Mat3 R = q.toRotationMatrix();
  const double b = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  return Vec3(rad2deg(std::atan2(R(2, 1), R(2, 2))), rad2deg(b), rad2deg(std::atan2(R(1, 0), R(0, 0))));
}

/// The results.h5 snapshot of the world now: centroids, rotations since the start, velocities.
io::SnapshotRecord snapshot_of(const engine::World& world) {
  io::SnapshotRecord r;
  r.time = world.time();
  for (BodyId i = 0; i < world.body_count(); ++i) {
    const Vec3& p = world.position(i);
    const Quat q = world.rotation_since_start(i);
    r.centroids.insert(r.centroids.end(), {p.x(), p.y(), p.z()});
    r.rotations.insert(r.rotations.end(), {q.w(), q.x(), q.y(), q.z()});
    const Vec3& u = world.velocity(i);
    r.velocity.insert(r.velocity.end(), {u.x(), u.y(), u.z()});
  }
  return r;
}

void write_snapshot(io::ResultsWriter& w, const io::SnapshotRecord& r) {
  w.add_snapshot(r.time, r.centroids, r.rotations, {{"velocity", "m/s", 3, r.velocity}});
}

/// [joint] with the strength overrides of each fracture's joint set, indexed by FractureId (fractures
/// outside a joint set, e.g. DFN or explicit ones, keep [joint]).
std::vector<joints::JointSettings> fracture_joints(const blocks::Model& model, const io::Case& c) {
  FractureId top = -1;
  for (const blocks::Fracture& f : model.fractures) top = std::max(top, f.id);
  std::vector<joints::JointSettings> out(static_cast<std::size_t>(top + 1), c.joint);
  for (const blocks::Fracture& f : model.fractures) {
    if (f.id < 0 || f.joint_set < 0 || f.joint_set >= static_cast<int>(c.model.joint_sets.size())) continue;
    const blocks::JointStrengthOverride& o = c.model.joint_sets[static_cast<std::size_t>(f.joint_set)].strength;
    joints::JointSettings& j = out[static_cast<std::size_t>(f.id)];
    if (o.normal_stiffness) j.normal_stiffness = *o.normal_stiffness;
    if (o.shear_stiffness) j.shear_stiffness = *o.shear_stiffness;
    if (o.friction_angle) j.friction_angle = *o.friction_angle;
    if (o.cohesion) j.cohesion = *o.cohesion;
    if (o.tensile_strength) j.tensile_strength = *o.tensile_strength;
  }
  return out;
}

void write_history(RunContext& ctx, const engine::RunReport& rep) {
  io::CsvTable t({"step", "time_s", "ratio_max", "ratio_mean", "kinetic_J", "elastic_J", "gravity_work_J", "friction_J",
                  "damping_J", "balance_error", "max_speed_m_per_s"});
  for (const engine::HistoryRecord& h : rep.history)
    t.add_row({double(h.step), h.time, h.ratio_max, h.ratio_mean, h.kinetic, h.elastic, h.gravity, h.friction,
               h.damping, h.balance_error, h.max_speed});
  t.write(ctx.out_dir / "mechanics_history.csv");
  const std::vector<double> step = t.column("step");
  auto positive = [](std::vector<double> y) {  // log axes: non-positive values become gaps
    for (double& x : y)
      if (!(x > 0)) x = std::nan("");
    return y;
  };
  io::Chart conv;
  conv.title = "Convergence (unbalanced-force ratios)";
  conv.x_label = "step";
  conv.y_label = "ratio [-]";
  conv.log_y = true;
  conv.series.push_back({"max ratio", step, positive(t.column("ratio_max"))});
  conv.series.push_back({"mean ratio", step, positive(t.column("ratio_mean"))});
  if (auto w = io::write_chart_png(conv, ctx.out_dir / "mechanics_convergence.png")) io::add_warning(ctx.summary, *w);
  io::Chart en;
  en.title = "Energy";
  en.x_label = "time [s]";
  en.y_label = "energy [J]";
  const std::vector<double> time = t.column("time_s");
  for (const char* name : {"kinetic_J", "elastic_J", "gravity_work_J", "friction_J", "damping_J"})
    en.series.push_back({name, time, t.column(name)});
  if (auto w = io::write_chart_png(en, ctx.out_dir / "mechanics_energy.png")) io::add_warning(ctx.summary, *w);
}

}  // namespace

engine::ContactModelSettings contact_settings(const io::Case& c, const blocks::Model* model) {
  engine::ContactModelSettings cs;
  cs.detection = c.contact;
  cs.joint = c.joint;
  cs.contact_damping = c.mechanics.contact_damping;
  cs.geometry_update_distance = c.mechanics.geometry_update_distance;
  cs.normal_margin_tolerance = c.mechanics.normal_margin_tolerance;
  cs.initial_stress = c.mechanics.initial_stress;
  if (model) cs.fracture_joint = fracture_joints(*model, c);
  return cs;
}

void run_mechanics(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  const engine::MechanicsSettings& m = c.mechanics;
  if (!ctx.model && m.blocks.empty())
    throw InputError(c.file, 0, "block",
                     "stage 'mechanics' needs blocks: run the 'cut' stage first or give [[block]] tables");
  engine::World world =
      ctx.model ? engine::build_world(*ctx.model, c.rock, m.gravity) : engine::build_world(m.blocks, c.rock, m.gravity);
  world.set_simd_lanes(m.simd_lanes);
  engine::ContactModel* contacts =
      engine::install_contacts(world, contact_settings(c, ctx.model ? &*ctx.model : nullptr));
  if (m.geometry_update_distance > 0.0 && ctx.model) {
    std::size_t bridges = 0;
    for (const blocks::Polyhedron& b : ctx.model->blocks)
      for (const blocks::Face& f : b.faces()) bridges += f.on_rock_bridge() ? 1 : 0;
    if (bridges > 0)
      io::add_warning(ctx.summary,
                      "[mechanics] geometry_update_distance = " + number(m.geometry_update_distance) + " m with " +
                          std::to_string(bridges) +
                          " block faces on bonded rock bridges: the incremental contact update is not verified there "
                          "(the default case ends 21 % below d = 0 in elastic energy with d = 1e-4 m or more); use 0 "
                          "(docs/engine.md, \"Limitation: masses with rock bridges\")");
  }

  const bool snapshots = ctx.results.has_value() && ctx.model && world.body_count() == int(ctx.model->blocks.size());
  std::vector<io::SnapshotRecord> snapshot_log;  // every snapshot written, kept for checkpoints
  const auto take_snapshot = [&] {
    snapshot_log.push_back(snapshot_of(world));
    write_snapshot(*ctx.results, snapshot_log.back());
  };
  std::int64_t next_snapshot = m.snapshot_interval > 0 ? m.snapshot_interval : -1;
  const std::string case_json = io::toml_to_json(c.resolved).dump();
  const std::uint64_t geometry_hash = world.geometry_hash();
  std::optional<io::Checkpoint> restart;
  if (!ctx.restart_from.empty()) {
    const std::string file = ctx.restart_from.string();
    restart = io::read_checkpoint(ctx.restart_from);
    io::check_checkpoint_matches(*restart, ctx.restart_from, case_json, c.seed, world);
    try {
      world.import_state(restart->world);
      contacts->import_state(restart->contacts);
    } catch (const InputError& e) {
      throw InputError(file, 0, "", e.what());
    }
    next_snapshot = restart->next_snapshot;
    if (snapshots) {
      snapshot_log = restart->snapshots;
      for (const io::SnapshotRecord& r : snapshot_log) write_snapshot(*ctx.results, r);
    }
    ctx.summary["restart"] = {{"file", file}, {"step", world.steps()}};
  } else if (snapshots) {
    take_snapshot();
  }

  std::int64_t checkpoints_written = 0;
  engine::RunControl control;
  control.resume = restart ? &restart->run : nullptr;
  control.checkpoint_every = ctx.checkpoint_every;
  control.stop = ctx.stop;
  control.checkpoint = [&](const engine::RunReport& so_far) {
    if (ctx.checkpoint_path.empty()) return;
    io::Checkpoint cp;
    cp.talus_version = kVersion;
    cp.case_json = case_json;
    cp.case_hash = io::text_hash(case_json);
    cp.seed = c.seed;
    cp.body_count = world.body_count();
    cp.geometry_hash = geometry_hash;
    cp.world = world.export_state();
    cp.contacts = contacts->export_state();
    cp.run = so_far;
    cp.next_snapshot = next_snapshot;
    cp.snapshots = snapshot_log;
    try {
      io::write_checkpoint(ctx.checkpoint_path, cp);
    } catch (const std::exception& e) {
      throw std::runtime_error("cannot write checkpoint " + ctx.checkpoint_path.string() + ": " + e.what());
    }
    ++checkpoints_written;
    ctx.summary["checkpoint"] = {
        {"file", ctx.checkpoint_path.string()}, {"written", checkpoints_written}, {"last_step", world.steps()}};
  };
  ctx.progress.begin("mechanics", 0);
  bool progress_total = false;
  engine::RunReport rep;
  try {
    rep = engine::run(
        world, m,
        [&](std::int64_t done, std::int64_t total) {
          if (!progress_total) ctx.progress.begin("mechanics", double(total)), progress_total = true;
          ctx.progress.update(double(done));
          if (snapshots && next_snapshot > 0 && done >= next_snapshot) {
            take_snapshot();
            next_snapshot += m.snapshot_interval;
          }
        },
        control);
  } catch (...) {
    ctx.progress.end();
    throw;
  }
  ctx.progress.end();
  ctx.interrupted = rep.stop_reason == "interrupted";
  // An interrupted run keeps the snapshots of its checkpoint, so that a restart writes the same series.
  if (snapshots && !ctx.interrupted) take_snapshot();

  double max_disp = 0.0, max_rot = 0.0;
  int moving = 0;
  for (BodyId i = 0; i < world.body_count(); ++i) {
    max_disp = std::max(max_disp, world.displacement(i).norm());
    max_rot = std::max(max_rot, world.rotation_angle(i));
    if (!world.fixed(i) && world.velocity(i).norm() > m.moving_velocity) ++moving;
  }
  json& s = ctx.summary["mechanics"];
  s["mode"] = m.mode == engine::RunMode::Relax ? "relax" : "dynamic";
  s["bodies_total"] = world.body_count();
  s["steps"] = rep.steps;
  s["time"] = rep.time;
  s["dt"] = rep.dt;
  s["dt_critical"] = std::isfinite(rep.critical.dt) ? json(rep.critical.dt) : json(nullptr);
  s["converged"] = rep.converged;
  s["stop_reason"] = rep.stop_reason;
  s["unbalanced_ratio_max"] = rep.ratio_max;
  s["unbalanced_ratio_mean"] = rep.ratio_mean;
  s["max_displacement"] = max_disp;
  s["max_rotation_deg"] = rad2deg(max_rot);
  s["blocks_moving"] = moving;
  s["damping"] = m.damping == engine::DampingKind::Local ? "local"
      : m.damping == engine::DampingKind::Combined       ? "combined"
                                                         : "none";
  s["boundary_faces"] = world.boundary_loads().size();
  const engine::EnergyLedger& e = world.energy();
  s["energy"] = {{"kinetic", e.kinetic},
                 {"elastic", e.elastic},
                 {"friction", e.friction},
                 {"damping", e.damping},
                 {"gravity", e.gravity},
                 {"applied", e.applied},
                 {"contact_geometry", e.contact_geometry},
                 {"balance_error", e.balance_error()}};
  s["contacts"] = {{"sub_contacts", contacts->sub_contacts().size()},
                   {"slipping", contacts->slipping_count()},
                   {"detections", contacts->detections()},
                   {"broad_phase_rebuilds", contacts->broad_phase_rebuilds()}};
  // Contact detection keys (docs/summary/contact.md).
  const contact::NarrowPhaseCounters counters = contacts->counters();
  json& cj = ctx.summary["contact"];
  cj["method"] = contact::to_string(c.contact.narrow.method);
  cj["broad_phase"] = contact::to_string(c.contact.broad.kind);
  cj["pairs_tested"] = counters.pairs_tested;
  cj["contacts"] = counters.contacts;
  cj["fallbacks"] = counters.fallbacks;
  cj["failures"] = counters.failures;
  json by_type = json::object();
  for (std::size_t t = 0; t < counters.by_type.size(); ++t)
    by_type[contact::to_string(static_cast<contact::ContactType>(t))] = counters.by_type[t];
  cj["by_type"] = by_type;
  cj["broad_phase_rebuilds"] = contacts->broad_phase_rebuilds();
  json stages = json::object();
  for (const auto& [name, sec] : world.stage_times().seconds()) stages[name + "_s"] = sec;
  s["stage_times"] = stages;
  if (world.body_count() <= 100) {
    json bodies = json::array();
    for (BodyId i = 0; i < world.body_count(); ++i)
      bodies.push_back({{"id", i},
                        {"name", world.name(i)},
                        {"fixed", world.fixed(i)},
                        {"position", vec(world.position(i))},
                        {"displacement", vec(world.displacement(i))},
                        {"velocity", vec(world.velocity(i))},
                        {"angular_velocity", vec(world.angular_velocity(i))},
                        {"rotation_deg", vec(xyz_angles_deg(world.rotation_since_start(i)))}});
    s["bodies"] = bodies;
  }
  write_history(ctx, rep);
  ctx.mechanics_report = std::move(rep);
  ctx.world = std::move(world);  // the contact model moves with it (owned through a unique_ptr)
}

}  // namespace talus::app
