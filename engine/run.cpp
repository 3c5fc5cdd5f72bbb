#include "engine/run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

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

/// Deepest sub-contact of every pair deeper than `fraction` of the smaller block's bounding radius.
std::vector<InitialOverlap> deep_pairs(const World& w, double fraction) {
  std::vector<InitialOverlap> out;
  const ContactModel* cm = dynamic_cast<const ContactModel*>(w.interactions());
  if (!cm || !(fraction > 0)) return out;
  const SubContactArrays& s = cm->sub_contacts();
  std::map<std::pair<BodyId, BodyId>, double> deepest;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const BodyId a = s.a[k], b = s.b[k];
    if (s.overlap[k] > fraction * std::min(w.radius(a), w.radius(b))) {
      double& d = deepest[{a, b}];
      d = std::max(d, s.overlap[k]);
    }
  }
  for (const auto& [ab, d] : deepest) out.push_back({ab.first, ab.second, d});
  return out;
}

/// Time step of AddedMass mass scaling [s]: the largest T (critical step after scaling, dt = safety T) for
/// which the mass added to the blocks whose own critical step is below T is at most `limit` x their real
/// mass; `dt` if the case gives one.
double added_mass_step(const World& w, double k, const MechanicsSettings& s) {
  if (s.dt > 0) return s.dt;
  std::vector<std::pair<double, double>> blocks;  // own critical step [s], gravity mass [kg]
  double free_mass = 0.0;
  for (BodyId i = 0; i < w.body_count(); ++i) {
    if (w.fixed(i)) continue;
    blocks.push_back({w.own_critical_step(i, k), w.gravity_mass(i)});
    free_mass += w.gravity_mass(i);
  }
  if (blocks.empty()) return 1e-3;
  std::sort(blocks.begin(), blocks.end());
  // added(T) = T^2 sum_{dt_i < T} m_i / dt_i^2 - sum_{dt_i < T} m_i, increasing in T: solve added = L on
  // each interval between consecutive critical steps.
  const double budget = s.mass_scaling_limit * free_mass;
  double inv_sum = 0.0, m_sum = 0.0, T = blocks.front().first;
  for (std::size_t j = 0; j < blocks.size(); ++j) {
    inv_sum += blocks[j].second / (blocks[j].first * blocks[j].first);
    m_sum += blocks[j].second;
    const double t = std::sqrt((budget + m_sum) / inv_sum);
    const double next = j + 1 < blocks.size() ? blocks[j + 1].first : std::numeric_limits<double>::infinity();
    T = std::max(T, std::min(t, next));
    if (t < next) break;
  }
  return s.dt_safety * T;
}

}  // namespace

const char* initialisation_name(Initialisation i) {
  switch (i) {
    case Initialisation::None: return "none";
    case Initialisation::ElasticFirst: return "elastic_first";
    case Initialisation::GravityRamp: return "gravity_ramp";
  }
  return "none";
}

Initialisation resolved_initialisation(const MechanicsSettings& s) {
  if (s.initialisation) return *s.initialisation;
  return s.mode == RunMode::Relax ? Initialisation::ElasticFirst : Initialisation::None;
}

bool only_coulomb_joints(const ContactModelSettings& s) {
  if (s.joint.model != "coulomb") return false;
  for (const joints::JointSettings& j : s.fracture_joint)
    if (j.model != "coulomb") return false;
  return true;
}

ContactModelSettings elastic_phase_settings(const ContactModelSettings& s) {
  constexpr double kUnlimited = 1e20;  // [Pa]: no contact stress comes near it
  ContactModelSettings e = s;
  const auto lift = [&](joints::JointSettings& j) {
    if (j.model != "coulomb")
      throw InputError("", 0, "mechanics.initialisation",
                       "\"elastic_first\" lifts the strength of Coulomb joints only; the joint model is \"" + j.model +
                           "\": use initialisation = \"gravity_ramp\"");
    j.cohesion = j.residual_cohesion = kUnlimited;
    j.bridge_cohesion = kUnlimited;
  };
  lift(e.joint);
  for (joints::JointSettings& j : e.fracture_joint) lift(j);
  return e;
}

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
  if (s.ramp_steps < 1) throw InputError("ramp_steps must be >= 1");
  RunReport rep;
  rep.initialisation = resolved_initialisation(s);
  if (rep.initialisation == Initialisation::ElasticFirst && s.mode != RunMode::Relax)
    throw InputError("", 0, "mechanics.initialisation",
                     "\"elastic_first\" starts a relaxation; a dynamic run starts with \"none\" or \"gravity_ramp\"");
  ContactModel* contacts = dynamic_cast<ContactModel*>(world.interactions());
  // Elastic-first needs a ContactModel whose laws it can lift; without contacts there is nothing to hold.
  if (rep.initialisation == Initialisation::ElasticFirst && !contacts) rep.initialisation = Initialisation::None;
  const ContactModelSettings joints = contacts ? contacts->settings() : ContactModelSettings{};
  // The default (no initialisation in the case) is elastic-first only where it can lift every law's strength.
  if (!s.initialisation && rep.initialisation == Initialisation::ElasticFirst && !only_coulomb_joints(joints))
    rep.initialisation = Initialisation::None;
  world.set_step_motion_limit(s.step_motion_limit);
  if (control.resume) {
    rep.dt = control.resume->dt;
    rep.critical = control.resume->critical;
    rep.history = control.resume->history;
    rep.elastic_steps = control.resume->elastic_steps;
    rep.elastic_converged = control.resume->elastic_converged;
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
    if (s.mass_scaling == MassScaling::AddedMass && s.mode == RunMode::Dynamic && world.interactions()) {
      const double k = world.interactions()->stiffness_scale();
      rep.dt = added_mass_step(world, k, s);
      world.add_mass_for_step(k, rep.dt, s.dt_safety);
    }
  }
  bool elastic_phase = rep.initialisation == Initialisation::ElasticFirst && rep.elastic_steps < 0;
  const auto set_laws = [&](const ContactModelSettings& c) { contacts->replace_laws(c.joint, c.fracture_joint); };
  if (elastic_phase) set_laws(elastic_phase_settings(joints));
  // However the run ends (also by an exception), the joints keep their own strength afterwards; a report that
  // ends inside the elastic phase says so (elastic_steps -1), and a resumed run lifts them again.
  struct RestoreLaws {
    const bool& elastic;
    std::function<void()> restore;
    ~RestoreLaws() {
      if (elastic) restore();
    }
  } restore_laws{elastic_phase, [&] { set_laws(joints); }};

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
  const bool ramp = rep.initialisation == Initialisation::GravityRamp;
  const auto end_elastic_phase = [&](bool converged) {
    rep.elastic_steps = world.steps() - start_step;
    rep.elastic_converged = converged;
    set_laws(joints);
    elastic_phase = false;
  };
  bool interrupted = stopped();
  for (std::int64_t n = world.steps() - start_step + 1; n <= total && !interrupted; ++n) {
    if (ramp) world.set_load_factor(std::min(1.0, double(n) / double(s.ramp_steps)));
    world.step(rep.dt);
    if (n == 1 && !control.resume) rep.initial_overlaps = deep_pairs(world, s.initial_overlap_limit);
    const bool last = n == total;
    const bool record_step = n % s.history_interval == 0 || last;
    if (record_step) {
      rep.history.push_back(record(world));
      if (progress) progress(n, total);
    }
    // A block inside another (checked after the first step and at every history record).
    if (record_step || n == 1)
      for (const InitialOverlap& p : deep_pairs(world, s.penetration_limit)) {
        std::ostringstream msg;
        msg << "block '" << world.name(p.b) << "' (id " << p.b << ") is inside block '" << world.name(p.a) << "' (id "
            << p.a << ") at step " << world.steps() << " (t = " << world.time() << " s): a sub-contact " << p.overlap
            << " m deep, more than " << s.penetration_limit << " of the smaller block's size";
        for (const InitialOverlap& o : rep.initial_overlaps)
          if (o.a == p.a && o.b == p.b)
            msg << "; they overlapped by " << o.overlap << " m at the start: check their coordinates";
        throw NumericalError(msg.str());
      }
    if (record_step) {
      const HistoryRecord& h = rep.history.back();
      const bool loaded = !ramp || n >= s.ramp_steps;
      if (s.mode == RunMode::Relax && loaded && h.ratio_max <= s.ratio_max && h.ratio_mean <= s.ratio_mean) {
        if (elastic_phase) {
          end_elastic_phase(true);  // equilibrium with elastic joints: now their strength, and relax on
        } else {
          rep.converged = true;
          rep.stop_reason = "converged";
          break;
        }
      }
    }
    if (elastic_phase && n >= s.elastic_max_steps) end_elastic_phase(false);
    interrupted = stopped();
    if (!interrupted && control.checkpoint_every > 0 && n % control.checkpoint_every == 0) checkpoint();
  }
  if (interrupted) {
    checkpoint();
    rep.stop_reason = "interrupted";
  }
  if (!interrupted && s.mode == RunMode::Dynamic && world.steps() * rep.dt >= s.time * (1 - 1e-12)) {
    rep.time_reached = true;
    rep.stop_reason = "time reached";
  }
  rep.steps = world.steps();
  rep.time = world.time();
  rep.ratio_max = rep.history.back().ratio_max;
  rep.ratio_mean = rep.history.back().ratio_mean;
  return rep;
}

}  // namespace talus::engine
