#pragma once
/// What the vector kernel of the law pass (engine/contact_kernel.hpp) reads and writes, as plain pointers and
/// layout constants only: the kernels are compiled in their own units with their instruction set enabled, and
/// such a unit includes only plain headers (core/simd/avx2.hpp says why).
#include <cstddef>
#include <cstdint>

#include "joints/linear_coulomb_lanes.hpp"

namespace talus::engine::detail {

/// The per-slot and per-body arrays of the law pass; the 3-vector arrays are 3 doubles per element.
struct KeptContactArgs {
  const int* a;            ///< body a per slot
  const int* b;            ///< body b per slot
  const double* position;  ///< per body [m]
  const double* velocity;  ///< per body [m/s]
  const double* omega;     ///< per body [rad/s]
  const double* radius;    ///< per body [m]
  double* point;           ///< per slot [m], advanced
  const double* normal;    ///< per slot [-]
  const double* area;      ///< per slot [m^2]
  double* overlap;         ///< per slot [m], advanced
  double* drift;           ///< per slot [m], advanced
  double* history;         ///< per slot, one joints::ContactHistory record each, as doubles
  double* force;           ///< per slot [N]
  double* normal_force;    ///< per slot [N]
  double* elastic;         ///< per slot [J]
  std::uint8_t* events;    ///< per slot
  const int* law_of;       ///< law index per slot
  double h;                ///< the last step [s] (the motion that advances the geometry)
  const double* margin;    ///< per slot: the normal margin [m]
  std::uint8_t* exceeded;  ///< per slot: 1 = 2 drift > margin + tolerance (r_a + r_b), the re-detection test
  double tolerance;        ///< normal_margin_tolerance [-]
};

/// The resultant of one pair's forces (the law pass's pair resultants, read by its gather), 12 doubles: the
/// force sum F [N] and the sum of the force magnitudes [N]; the torque sum about block a's centroid T_a [N m] and
/// the law pass that wrote the record (its stamp); the torque sum about block b's centroid T_b [N m] and a 0.
/// Each sum runs over the pair's slots in slot order, from the first slot's term (not from 0). Written by the run
/// form (kept_coulomb_run_avx2).
inline constexpr int kResultantDoubles = 12;
inline constexpr int kResultantForce = 0, kResultantMagnitude = 3, kResultantTorqueA = 4, kResultantStamp = 7;
inline constexpr int kResultantTorqueB = 8;

/// A kernel: steps the `count` (1 ... its lane width) kept LinearCoulomb sub-contacts `slots`; returns the mask of
/// the lanes it completed (bit i for slots[i]) and in `slip` the slip dissipation of each completed lane [J]. A
/// lane not completed has not been written.
using KeptCoulombKernel = unsigned (*)(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws,
                                       const std::size_t* slots, int count, double* slip);

/// The two widths, each defined in its own translation unit.
unsigned kept_coulomb_avx2(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, const std::size_t* slots,
                           int count, double* slip);
unsigned kept_coulomb_avx512(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, const std::size_t* slots,
                             int count, double* slip);

/// The run form of the 4-lane kernel, without the checks that make a batch one: the four slots from `first`,
/// which the caller guarantees are consecutive slots of one pair (so they share both blocks). As the kernel
/// above; if `resultant` is not null, the slots are all the pair's slots, and the kernel completes all four, it
/// also writes the pair's resultant there (kResultantDoubles), stamped `stamp`, else it leaves it as it is.
/// Call only where kept_coulomb_avx2 may be called.
unsigned kept_coulomb_run_avx2(const KeptContactArgs& g, const joints::LinearCoulombLaws& laws, std::size_t first,
                               double* slip, double* resultant, double stamp);

}  // namespace talus::engine::detail
