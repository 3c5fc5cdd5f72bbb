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
#include "engine/boundary_conditions.hpp"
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

/// Added mass (fraction of the free blocks' mass) above which mass scaling gets a warning: on a cut slope
/// 1 % moves the blocks that matter by at most 2 %, 3 % by 13 % (docs/performance/engine.md, "Mass scaling").
constexpr double kMassScalingWarning = 0.02;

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

void write_history(RunContext& ctx, const engine::RunReport& rep, const engine::World& world) {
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
  int free_blocks = 0;
  for (BodyId i = 0; i < world.body_count(); ++i) free_blocks += world.fixed(i) ? 0 : 1;
  conv.empty_reason = free_blocks == 0 ? "no block is free, so there is no unbalanced force: every ratio is 0"
                                       : "every unbalanced-force ratio recorded is 0 (the free blocks carry no force)";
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

namespace {

/// summary mechanics.boundary_conditions: per rule the faces and blocks it took, and the totals.
void write_conditions(json& s, const engine::BlockConditions& conditions, const engine::World& world) {
  json rules = json::array();
  for (const engine::BlockConditions::RuleCount& r : conditions.rules)
    rules.push_back({{"rule", r.rule}, {"action", r.action}, {"faces", r.faces}, {"blocks", r.blocks}});
  const int fixed = conditions.count_fixed(), rollers = conditions.count_rollers();
  s["boundary_conditions"] = {{"rules", rules},
                              {"fixed_blocks", fixed},
                              {"roller_blocks", rollers},
                              {"free_blocks", world.body_count() - fixed - rollers}};
}

/// summary mechanics.initialisation, and a warning when the elastic phase stopped at its step limit.
void write_initialisation(RunContext& ctx, json& s, const engine::RunReport& rep) {
  const engine::MechanicsSettings& m = ctx.kase.mechanics;
  json j = {{"method", engine::initialisation_name(rep.initialisation)}};
  if (rep.initialisation == engine::Initialisation::ElasticFirst) {
    j["elastic_steps"] = rep.elastic_steps >= 0 ? json(rep.elastic_steps) : json(nullptr);
    j["elastic_converged"] = rep.elastic_converged;
    if (rep.elastic_steps >= 0 && !rep.elastic_converged)
      io::add_warning(ctx.summary,
                      "the elastic phase of initialisation = \"elastic_first\" did not reach equilibrium in " +
                          std::to_string(m.elastic_max_steps) +
                          " steps (mechanics.elastic_max_steps): some blocks were moving without any "
                          "joint slipping (falling, or unsupported), and the joints got their strength "
                          "while they moved");
  }
  if (rep.initialisation == engine::Initialisation::GravityRamp) j["ramp_steps"] = m.ramp_steps;
  s["initialisation"] = j;
}

/// summary mechanics.mass_scaling (the added mass is read from the world, so a restart reports it too).
void write_mass_scaling(RunContext& ctx, json& s, const engine::World& world, const engine::RunReport& rep) {
  const engine::MechanicsSettings& m = ctx.kase.mechanics;
  if (m.mass_scaling == engine::MassScaling::None) {
    s["mass_scaling"] = {{"method", "none"}};
    return;
  }
  double added = 0.0, free_mass = 0.0, largest = 1.0;
  int scaled = 0;
  for (BodyId i = 0; i < world.body_count(); ++i) {
    if (world.fixed(i)) continue;
    free_mass += world.mass(i);
    const double f = world.mass_scale(i);
    if (f > 1.0) ++scaled, added += world.gravity_mass(i) - world.mass(i), largest = std::max(largest, f);
  }
  const double fraction = free_mass > 0 ? added / free_mass : 0.0;
  const double dt_unscaled = m.dt > 0 ? m.dt : m.dt_safety * rep.critical.dt;
  s["mass_scaling"] = {
      {"method", "added_mass"},
      {"limit", m.mass_scaling_limit},
      {"blocks_scaled", scaled},
      {"added_mass", added},
      {"added_fraction", fraction},
      {"largest_factor", largest},
      {"dt_unscaled", std::isfinite(dt_unscaled) ? json(dt_unscaled) : json(nullptr)},
      {"step_gain", std::isfinite(dt_unscaled) && dt_unscaled > 0 ? json(rep.dt / dt_unscaled) : json(nullptr)}};
  if (fraction > kMassScalingWarning)
    io::add_warning(ctx.summary,
                    "mass scaling added " + number(100.0 * fraction) + " % of the free blocks' mass (" +
                        std::to_string(scaled) + " blocks, up to " + number(largest) + " times their own): above " +
                        number(100.0 * kMassScalingWarning) +
                        " % the motion of the blocks next to the scaled ones is not that of the real rock "
                        "(docs/engine.md, \"Mass scaling\"); lower mechanics.mass_scaling_limit");
}

/// The world of the run: the cut model with its boundary conditions, or the [[block]]s with their own
/// `fixed` flags; the block rules of [boundary_conditions] apply to both. Fills `conditions`.
engine::World build_run_world(const RunContext& ctx, engine::BlockConditions& conditions) {
  const io::Case& c = ctx.kase;
  const engine::MechanicsSettings& m = c.mechanics;
  try {
    if (ctx.model) {
      conditions = engine::assign_boundary_conditions(*ctx.model, c.model.domain, m.boundary_conditions);
      return engine::build_world(*ctx.model, c.rock, m.gravity, conditions);
    }
    std::vector<std::uint8_t> fixed;
    std::vector<Vec3> centroids;
    for (const engine::BlockSettings& b : m.blocks) {
      fixed.push_back(b.fixed ? 1 : 0);
      centroids.push_back(b.position);
    }
    conditions = engine::assign_block_rules(fixed, centroids, m.boundary_conditions);
    std::vector<engine::BlockSettings> blocks = m.blocks;
    for (std::size_t i = 0; i < blocks.size(); ++i) blocks[i].fixed = conditions.fixed[i] != 0;
    return engine::build_world(blocks, c.rock, m.gravity);
  } catch (const InputError& e) {
    if (!e.file().empty()) throw;
    throw InputError(c.file, 0, e.key(), e.what());
  }
}

/// The [[boundary]] loads: entries with `surface` load the block faces of a cut model on that face of the
/// intact volume, the others the faces in their plane (engine::select_boundary_faces).
std::vector<engine::BoundaryFaceLoad> boundary_loads(const RunContext& ctx, const engine::World& world,
                                                     const engine::BlockConditions& conditions) {
  std::vector<engine::BoundaryFaceLoad> loads;
  for (const engine::BoundarySettings& b : ctx.kase.mechanics.boundaries) {
    if (!b.surface) {
      const std::vector<engine::BoundaryFaceLoad> l = engine::select_boundary_faces(world, {b});
      loads.insert(loads.end(), l.begin(), l.end());
      continue;
    }
    if (!ctx.model)
      throw InputError(b.file, b.line, b.key, "`surface` names a face of the intact volume: it needs a cut model");
    std::size_t selected = 0;
    for (BodyId i = 0; i < world.body_count(); ++i)
      for (std::size_t f = 0; f < conditions.surface_of_face[static_cast<std::size_t>(i)].size(); ++f) {
        if (conditions.surface_of_face[static_cast<std::size_t>(i)][f] != static_cast<int>(*b.surface)) continue;
        loads.push_back(engine::face_load(b, i, static_cast<int>(f)));
        ++selected;
      }
    if (selected == 0)
      throw InputError(b.file, b.line, b.key,
                       std::string("no block has a face on '") + blocks::surface_name(*b.surface) + "'");
  }
  return loads;
}

/// Warnings about boundary conditions that leave nothing to compute or hold what should move.
void warn_about_conditions(RunContext& ctx, const engine::World& world, const engine::BlockConditions& conditions) {
  const io::Case& c = ctx.kase;
  const int fixed = conditions.count_fixed();
  if (world.body_count() > 0 && fixed == world.body_count()) {
    std::string rules;
    for (const engine::BlockConditions::RuleCount& r : conditions.rules)
      if ((r.action == "fixed" || r.action == "fix") && r.blocks > 0)
        rules += (rules.empty() ? "" : ", ") + r.rule + " (" + std::to_string(r.blocks) +
            (r.blocks == 1 ? " block)" : " blocks)");
    warn_now(ctx,
             "no block can move: all " + std::to_string(fixed) + " blocks are fixed, by " +
                 (rules.empty() ? std::string("their own `fixed`") : rules) +
                 "; free the faces that are free surfaces in [boundary_conditions]");
  }
  if (ctx.keyblock_flagged)
    for (int b : *ctx.keyblock_flagged)
      if (b >= 0 && b < world.body_count() && world.fixed(b))
        warn_now(ctx,
                 "block " + std::to_string(b) +
                     " is one the key-block screen flags for a dynamic check (it can move), but it is fixed by " +
                     conditions.fixed_by[static_cast<std::size_t>(b)] +
                     ": its motion is not computed; change that rule in [boundary_conditions]");
  if (fixed == 0 && world.boundary_loads().empty() && c.mechanics.gravity.norm() > 0 && world.body_count() > 0) {
    bool rollers = false;
    for (BodyId i = 0; i < world.body_count(); ++i) rollers = rollers || world.roller(i);
    if (!rollers)
      warn_now(ctx,
               "nothing supports the blocks: no block is fixed, none is held by a roller and no [[boundary]] "
               "loads a face, so under gravity the whole assembly falls" +
                   std::string(c.mechanics.mode == engine::RunMode::Relax
                                   ? "; the relaxation cannot converge and will run to max_steps"
                                   : "") +
                   " (fix a block: `fixed = true` or [boundary_conditions])");
  }
}

}  // namespace

void run_mechanics(RunContext& ctx) {
  const io::Case& c = ctx.kase;
  if (!ctx.model && c.mechanics.blocks.empty())
    throw InputError(c.file, 0, "block",
                     "stage 'mechanics' needs blocks: run the 'cut' stage first or give [[block]] tables");
  engine::BlockConditions conditions;
  engine::World world = build_run_world(ctx, conditions);
  world.set_simd_lanes(c.mechanics.simd_lanes);
  engine::install_contacts(world, contact_settings(c, ctx.model ? &*ctx.model : nullptr));
  const auto contact_model = [&world] { return dynamic_cast<engine::ContactModel*>(world.interactions()); };
  // The faces to load are chosen here, once (a restart keeps those of its checkpoint).
  engine::MechanicsSettings m = c.mechanics;
  world.set_boundary_loads(boundary_loads(ctx, world, conditions));
  m.boundaries.clear();
  warn_about_conditions(ctx, world, conditions);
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
      contact_model()->import_state(restart->contacts);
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
    cp.contacts = contact_model()->export_state();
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
  const engine::ContactModel* contacts = contact_model();
  json& s = ctx.summary["mechanics"];
  s["mode"] = m.mode == engine::RunMode::Relax ? "relax" : "dynamic";
  s["bodies_total"] = world.body_count();
  s["steps"] = rep.steps;
  s["time"] = rep.time;
  s["dt"] = rep.dt;
  s["dt_critical"] = std::isfinite(rep.critical.dt) ? json(rep.critical.dt) : json(nullptr);
  if (m.mode == engine::RunMode::Relax) s["converged"] = rep.converged;
  else s["time_reached"] = rep.time_reached;
  s["in_equilibrium"] = rep.ratio_max <= m.ratio_max && rep.ratio_mean <= m.ratio_mean;
  s["stop_reason"] = rep.stop_reason;
  write_conditions(s, conditions, world);
  write_initialisation(ctx, s, rep);
  write_mass_scaling(ctx, s, world, rep);
  for (const engine::InitialOverlap& o : rep.initial_overlaps)
    io::add_warning(ctx.summary,
                    "blocks '" + world.name(o.a) + "' (id " + std::to_string(o.a) + ") and '" + world.name(o.b) +
                        "' (id " + std::to_string(o.b) + ") overlap by " + number(o.overlap) +
                        " m at the start, more than " + number(m.initial_overlap_limit) +
                        " of the smaller one's size: a coordinate may be wrong; the contact springs push "
                        "them apart with kn x area x overlap");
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
  if (ctx.keyblock_flagged) {
    // The blocks the key-block screen flags, whatever the model's size: what the run says about them.
    json flagged = json::array();
    for (int b : *ctx.keyblock_flagged)
      if (b >= 0 && b < world.body_count())
        flagged.push_back({{"id", b},
                           {"fixed", world.fixed(b)},
                           {"displacement", vec(world.displacement(b))},
                           {"speed", world.velocity(b).norm()},
                           {"rotation_deg", rad2deg(world.rotation_angle(b))},
                           {"mass_scale", world.mass_scale(b)}});
    s["keyblock_flagged"] = flagged;
  }
  write_history(ctx, rep, world);
  ctx.mechanics_report = std::move(rep);
  ctx.world = std::move(world);  // the contact model moves with it (owned through a unique_ptr)
}

}  // namespace talus::app
