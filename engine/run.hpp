#pragma once
/// Run driver: chooses the time step, applies damping and density scaling, and steps the World either to
/// equilibrium (mode Relax) or for a given time (mode Dynamic), recording a history.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/settings.hpp"
#include "engine/world.hpp"

namespace talus::engine {

/// One row of the time series (every history_interval steps, and the last step).
struct HistoryRecord {
  std::int64_t step = 0;
  double time = 0.0;           ///< [s]
  double ratio_max = 0.0;      ///< max unbalanced-force ratio [-]
  double ratio_mean = 0.0;     ///< mean unbalanced-force ratio [-]
  double kinetic = 0.0;        ///< [J]
  double elastic = 0.0;        ///< [J]
  double gravity = 0.0;        ///< cumulative work of gravity [J]
  double friction = 0.0;       ///< cumulative [J]
  double damping = 0.0;        ///< cumulative [J]
  double balance_error = 0.0;  ///< [-]
  double max_speed = 0.0;      ///< largest block speed [m/s]
};

/// A pair of blocks that overlapped at the start by more than MechanicsSettings::initial_overlap_limit.
struct InitialOverlap {
  BodyId a = -1, b = -1;
  double overlap = 0.0;  ///< deepest sub-contact [m]
};

struct RunReport {
  std::int64_t steps = 0;
  double time = 0.0;                         ///< simulated time [s]
  double dt = 0.0;                           ///< time step used [s]
  CriticalStep critical;                     ///< critical step estimate (real masses)
  bool converged = false;                    ///< Relax: both ratios below their limits (never set by a dynamic run)
  bool time_reached = false;                 ///< Dynamic: the run reached `time`
  double ratio_max = 0.0, ratio_mean = 0.0;  ///< at the end
  std::string stop_reason;                   ///< "converged", "time reached", "step limit", "interrupted"
  std::vector<HistoryRecord> history;
  Initialisation initialisation = Initialisation::None;  ///< how the run started (resolved default)
  /// ElasticFirst: the step at which the joints got their strength (-1: still in the elastic phase).
  std::int64_t elastic_steps = -1;
  bool elastic_converged = false;  ///< ElasticFirst: the elastic phase reached equilibrium (else its step limit)
  std::vector<InitialOverlap> initial_overlaps;  ///< after the first step of a fresh run
};

/// The initialisation a run of `s` uses: the case's, else ElasticFirst for a relaxation, None for dynamics.
/// (run() takes None instead of a defaulted ElasticFirst where a joint law is not Coulomb.)
Initialisation resolved_initialisation(const MechanicsSettings& s);

/// True if every joint law of `s` (the [joint] law and the per-set overrides) is "coulomb", the laws whose
/// strength elastic_phase_settings() can lift.
bool only_coulomb_joints(const ContactModelSettings& s);

/// Contact settings for the elastic phase of ElasticFirst: every Coulomb joint and bridge law of `s` with
/// a cohesion (peak and residual) of 1e20 Pa, so that no contact slips; tensile strengths, stiffnesses and
/// friction unchanged. Throws InputError naming `mechanics.initialisation` for a joint model other than
/// "coulomb" (whose strength is not a parameter that can be lifted without changing its history).
ContactModelSettings elastic_phase_settings(const ContactModelSettings& s);

/// Time step for `world` under `s` [s]: s.dt if set, else s.dt_safety x the critical estimate for the
/// world's contact stiffness (and 1e-3 s when nothing limits it). Fills `critical`.
double choose_time_step(const World& world, const MechanicsSettings& s, CriticalStep& critical);

/// Checkpoint and restart of run() (docs/reliability.md).
struct RunControl {
  /// Continue this run instead of starting one: its dt, critical step and history are taken over, and the
  /// World (with its interactions) must already hold the state after `resume->steps` steps (import_state).
  /// Damping is set again; density scaling is not applied twice (the imported masses carry it). The
  /// run's step count starts at its first history record, as in the run that was saved.
  const RunReport* resume = nullptr;
  /// `checkpoint(report so far)` is called after every step that is a multiple of this (0 = never),
  /// after the step's history record and progress call.
  std::int64_t checkpoint_every = 0;
  /// Raised asynchronously (signal handler): run() calls `checkpoint` once more and returns with
  /// stop_reason "interrupted". Tested before the first step and after every step.
  const std::atomic<bool>* stop = nullptr;
  std::function<void(const RunReport& so_far)> checkpoint;
};

/// Runs `world` as `s` says. The faces of `s.boundaries` are selected (engine::select_boundary_faces)
/// unless the world already has boundary loads. The initialisation (resolved_initialisation) is applied:
/// ElasticFirst relaxes with elastic_phase_settings() of the world's ContactModel until equilibrium (or
/// `elastic_max_steps`), then continues with its own; GravityRamp raises World::set_load_factor from 0 to 1
/// over `ramp_steps` and judges convergence only after. Mass scaling (dynamic runs) chooses the step by
/// added mass (World::add_mass_for_step). After the first step, pairs overlapping by more than
/// `initial_overlap_limit` of the smaller block's radius are listed; at every history record a sub-contact
/// deeper than `penetration_limit` of it throws NumericalError naming the pair. `progress(done, total)` is called every history record (total = max steps
/// for Relax, steps to `time` for Dynamic). Throws NumericalError from World::step on instability.
RunReport run(World& world, const MechanicsSettings& s,
              const std::function<void(std::int64_t done, std::int64_t total)>& progress = {},
              const RunControl& control = {});

}  // namespace talus::engine
