#pragma once
/// What the vector law kernels (engine/coulomb_kernel.hpp) read and write, as plain pointers and layout
/// constants only: the kernels are compiled in their own translation units with their instruction set
/// enabled (-mavx2, -mavx512f), and such a unit must not emit any inline function of another header (the
/// linker could keep that copy for every caller, and a CPU without the instructions would fault in it).
/// engine/coulomb_kernel.cpp checks the constants against joints::ContactHistory and the event bits.
#include <cstddef>
#include <cstdint>

namespace talus::engine::detail {

/// joints::ContactHistory as doubles: one record is 16 doubles; its first cache line is the LinearCoulomb part.
inline constexpr long long kHistoryDoubles = 16;
inline constexpr int kHistoryShear = 0;              ///< shear traction [Pa], 3 doubles
inline constexpr int kHistoryShearDisplacement = 3;  ///< u_s [m], 3 doubles
inline constexpr int kHistoryNormalShift = 6;        ///< [m]
inline constexpr int kHistoryState = 7;              ///< the 32-bit state and 32 zero bits of padding
inline constexpr int kHistoryPlasticShear = 10;      ///< [m]
inline constexpr long long kStateResidual = 1;       ///< joints::kResidual
inline constexpr std::uint8_t kEventSlipping = 1;    ///< joints::kSlipping
inline constexpr std::uint8_t kEventSeparated = 16;  ///< joints::kSeparated

/// The LinearCoulomb parameters of the law table, by law index (CoulombTable's arrays).
struct CoulombLaws {
  const double *kn, *ks;                       ///< [Pa/m]
  const double *tan_phi, *tan_phi_residual;    ///< [-]
  const double *cohesion, *cohesion_residual;  ///< [Pa]
  const double *tensile, *tensile_residual;    ///< [Pa]
  const double* dilates;                       ///< all bits set if tan(psi) > 0, else 0
};

/// Everything a kernel reads and writes; the 3-vector arrays are 3 doubles per element.
struct KeptCoulombArgs {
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
  double* history;         ///< per slot, kHistoryDoubles each (joints::ContactHistory)
  double* force;           ///< per slot [N]
  double* normal_force;    ///< per slot [N]
  double* elastic;         ///< per slot [J]
  std::uint8_t* events;    ///< per slot
  const int* law_of;       ///< law index per slot
  CoulombLaws laws;
  double h;                ///< the last step [s] (the motion that advances the geometry)
  const double* margin;    ///< per slot: the normal margin [m]
  std::uint8_t* exceeded;  ///< per slot: 1 = 2 drift > margin + tolerance (r_a + r_b), the re-detection test
  double tolerance;        ///< normal_margin_tolerance [-]
};

/// The resultant of one pair's forces (ContactModel's pair resultants, read by its gather), 12 doubles: the
/// force sum F [N] and the sum of the force magnitudes [N]; the torque sum about block a's centroid T_a [N m] and
/// the law pass that wrote the record (its stamp); the torque sum about block b's centroid T_b [N m] and a 0.
/// Each sum runs over the pair's slots in slot order, from the first slot's term (not from 0). Written by the run
/// form (kept_coulomb_run_avx2).
inline constexpr int kResultantDoubles = 12;
inline constexpr int kResultantForce = 0, kResultantMagnitude = 3, kResultantTorqueA = 4, kResultantStamp = 7;
inline constexpr int kResultantTorqueB = 8;

/// A kernel: steps the `count` (1 ... its lane width) sub-contacts `slots`; returns the mask of the lanes it
/// completed (bit i for slots[i]) and in `slip` the slip dissipation of each completed lane [J]. A lane not
/// completed has not been written.
using KeptCoulombKernel = unsigned (*)(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip);

/// The two widths, each defined in its own translation unit.
unsigned kept_coulomb_avx2(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip);
unsigned kept_coulomb_avx512(const KeptCoulombArgs& g, const std::size_t* slots, int count, double* slip);

/// The run form of the 4-lane kernel, without the checks that make a batch one: the four slots from `first`,
/// which the caller guarantees are consecutive slots of one pair (so they share both blocks). As the kernel
/// above; if `resultant` is not null, the slots are all the pair's slots, and the kernel completes all four, it
/// also writes the pair's resultant there (kResultantDoubles), stamped `stamp`, else it leaves it as it is.
/// Call only where kept_coulomb_avx2 may be called.
unsigned kept_coulomb_run_avx2(const KeptCoulombArgs& g, std::size_t first, double* slip, double* resultant,
                               double stamp);

}  // namespace talus::engine::detail
