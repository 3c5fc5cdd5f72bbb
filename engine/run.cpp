#include "engine/run.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "engine/scene.hpp"

namespace talus::engine {

namespace {

HistoryRecord record(const World& w) {
  HistoryRecord r;
  r.step = w.steps();
  r.time = w.time();
  const World::UnbalancedRatios u = w.unbalanced_ratios();
  r.ratio_max = u.max;
  r.ratio_mean = u.mean;
  const EnergyLedger& e = w.energy();
  r.kinetic = e.kinetic;
  r.elastic = e.elastic;
  r.gravity = e.gravity;
  r.friction = e.friction;
  r.damping = e.damping;
  r.balance_error = e.balance_error();
  for (BodyId i = 0; i < w.body_count(); ++i)
    if (!w.fixed(i)) r.max_speed = std::max(r.max_speed, w.velocity(i).norm());
  return r;
}

}  // namespace

double choose_time_step(const World& world, const MechanicsSettings& s, CriticalStep& critical) {
  const Interactions* in = world.interactions();
  critical = world.critical_step(in ? in->stiffness_scale() : 0.0);
  if (s.dt > 0) return s.dt;
  if (!std::isfinite(critical.dt)) return 1e-3;  // no contacts: any step integrates gravity exactly
  return s.dt_safety * critical.dt;
}

RunReport run(World& world, const MechanicsSettings& s, const std::function<void(std::int64_t, std::int64_t)>& progress,
              const RunControl& control) {
  if (!(s.dt_safety > 0 && s.dt_safety <= 1)) throw InputError("dt_safety must be in (0, 1]");
  if (s.max_steps < 1) throw InputError("max_steps must be >= 1");
  if (s.history_interval < 1) throw InputError("history_interval must be >= 1");
  RunReport rep;
  if (control.resume) {
    rep.dt = control.resume->dt;
    rep.critical = control.resume->critical;
    rep.history = control.resume->history;
    world.set_damping(s.damping, s.local_damping);
    // The boundary loads come with the imported state (World::import_state): the faces are not picked
    // again, since a moved face may have left its plane.
  } else {
    rep.dt = choose_time_step(world, s, rep.critical);
    world.set_damping(s.damping, s.local_damping);
    // Boundary faces are selected once, in the configuration of the first run; a world that already has
    // its loads (a continued run, whose faces may have left the plane) keeps them.
    if (!s.boundaries.empty() && world.boundary_loads().empty())
      world.set_boundary_loads(select_boundary_faces(world, s.boundaries));
    if (s.density_scaling && s.mode == RunMode::Relax && world.interactions())
      world.scale_density(world.interactions()->stiffness_scale(), rep.dt, s.dt_safety);
  }

  std::int64_t total = s.max_steps;
  if (s.mode == RunMode::Dynamic) {
    if (!(s.time > 0)) throw InputError("dynamic run: time must be > 0");
    total = static_cast<std::int64_t>(std::ceil(s.time / rep.dt - 1e-9));
    if (total > s.max_steps) total = s.max_steps;
  }
  if (!control.resume) rep.history.push_back(record(world));
  rep.stop_reason = "step limit";
  const auto stopped = [&] { return control.stop && control.stop->load(std::memory_order_relaxed); };
  const auto checkpoint = [&] {
    rep.steps = world.steps();
    rep.time = world.time();
    if (control.checkpoint) control.checkpoint(rep);
  };
  // Steps are counted from the start of this run (the world may have stepped before it); a resumed run
  // started at the step of its first history record.
  const std::int64_t start_step =
      control.resume ? (control.resume->history.empty() ? 0 : control.resume->history.front().step) : world.steps();
  bool interrupted = stopped();
  for (std::int64_t n = world.steps() - start_step + 1; n <= total && !interrupted; ++n) {
    world.step(rep.dt);
    const bool last = n == total;
    if (n % s.history_interval == 0 || last) {
      rep.history.push_back(record(world));
      if (progress) progress(n, total);
      const HistoryRecord& h = rep.history.back();
      if (s.mode == RunMode::Relax && h.ratio_max <= s.ratio_max && h.ratio_mean <= s.ratio_mean) {
        rep.converged = true;
        rep.stop_reason = "converged";
        break;
      }
    }
    interrupted = stopped();
    if (!interrupted && control.checkpoint_every > 0 && n % control.checkpoint_every == 0) checkpoint();
  }
  if (interrupted) {
    checkpoint();
    rep.stop_reason = "interrupted";
  }
  if (!interrupted && s.mode == RunMode::Dynamic && world.steps() * rep.dt >= s.time * (1 - 1e-12)) {
    rep.converged = true;
    rep.stop_reason = "time reached";
  }
  rep.steps = world.steps();
  rep.time = world.time();
  rep.ratio_max = rep.history.back().ratio_max;
  rep.ratio_mean = rep.history.back().ratio_mean;
  return rep;
}

}  // namespace talus::engine
