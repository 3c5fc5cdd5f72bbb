#pragma once
/// Energy bookkeeping of a mechanical run [J].
///
/// Work terms are accumulated per step as F_n . vbar_n dt, with vbar_n the mean of the half-step velocities
/// before and after the kick: with that choice the leapfrog kinetic-energy change equals the work of all
/// forces exactly, so the balance error measures only what the contact laws do not account for (elastic
/// energy and dissipation computed by the laws against the work of their forces) and the rotation
/// splitting error.
#include <algorithm>
#include <cmath>

namespace talus::engine {

struct EnergyLedger {
  double kinetic = 0.0;          ///< current kinetic energy (translation + rotation) [J]
  double kinetic_initial = 0.0;  ///< kinetic energy at the start [J]
  double elastic = 0.0;          ///< current elastic energy stored in the joint springs [J]
  double elastic_initial = 0.0;  ///< elastic energy of the initial configuration (pre-stressed contacts) [J]
  double gravity = 0.0;          ///< cumulative work done by gravity [J]
  double applied = 0.0;          ///< cumulative work of applied forces and prescribed (moving) blocks [J]
  double friction = 0.0;         ///< cumulative frictional (plastic slip) dissipation, >= 0 [J]
  double damping = 0.0;          ///< cumulative dissipation by local and contact viscous damping, >= 0 [J]
  double contact_work = 0.0;     ///< cumulative work of contact forces on the free blocks [J]
  /// Cumulative elastic energy the contact geometry put into the springs without work (Interactions::
  /// geometry_energy(); negative when it took energy out) [J].
  double contact_geometry = 0.0;

  /// Energy put in: initial kinetic and elastic energy, the work of gravity and of applied loads, and the
  /// energy the contact geometry put into the springs [J].
  double input() const { return kinetic_initial + elastic_initial + gravity + applied + contact_geometry; }
  /// Energy accounted for: kinetic + elastic + dissipated [J].
  double accounted() const { return kinetic + elastic + friction + damping; }
  /// (accounted - input) / max(|input|, |accounted|, tiny) [-].
  double balance_error() const {
    const double scale = std::max({std::abs(input()), std::abs(accounted()), 1e-300});
    return (accounted() - input()) / scale;
  }
};

}  // namespace talus::engine
