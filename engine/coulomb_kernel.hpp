#pragma once
/// Vector kernel of the law pass (ContactModel::evaluate_laws) for its common case: a kept sub-contact
/// (advanced by the rigid motion of its blocks, not re-detected this step) following joints::LinearCoulomb
/// whose strength is already residual or that stays elastic in the step, without contact damping or in-situ
/// stress: elastic, open (tension cut-off) or sliding without dilation.
/// Four such sub-contacts are stepped at once with AVX2, each lane doing the scalar path's operations in the
/// same order (no FMA), so the results are bitwise those of the scalar path; a lane that leaves the common
/// case (a strength drop from the peak, slip with dilation, a plane spin of 1e-3 rad or more) is left untouched
/// and reported, and the caller steps it with the scalar path. Why: the scalar law pass runs at an IPC near the machine's limit, so its
/// cost is its instruction count, which four lanes divide (docs/performance/engine.md, "Session 4").
#include <cstddef>
#include <cstdint>
#include <vector>

#include "joints/contact_state.hpp"
#include "joints/joint_law.hpp"

namespace talus::engine::detail {

/// The LinearCoulomb parameters of the law table, by law index (entries of other laws are unused).
struct CoulombTable {
  std::vector<double> kn, ks;                    ///< [Pa/m]
  std::vector<double> tan_phi, tan_phi_residual; ///< [-]
  std::vector<double> cohesion, cohesion_residual;  ///< [Pa]
  std::vector<double> tensile, tensile_residual;    ///< [Pa]
  std::vector<double> dilates;                   ///< all bits set if tan(psi) > 0 (a slip mask), else 0
  std::vector<std::uint8_t> is_coulomb;          ///< 1 if laws[i] is a LinearCoulomb
  explicit CoulombTable(const std::vector<joints::JointLaw>& laws);
};

/// Everything the kernel reads and writes; the Vec3 arrays are read as 3 doubles per element.
struct KeptCoulombArgs {
  const int* a;                ///< body a per slot
  const int* b;                ///< body b per slot
  const double* position;      ///< per body [m]
  const double* velocity;      ///< per body [m/s]
  const double* omega;         ///< per body [rad/s]
  const double* radius;        ///< per body [m]
  double* point;               ///< per slot [m], advanced
  const double* normal;        ///< per slot [-]
  const double* area;          ///< per slot [m^2]
  double* overlap;             ///< per slot [m], advanced
  double* drift;               ///< per slot [m], advanced
  joints::ContactHistory* history;  ///< per slot
  double* force;               ///< per slot [N]
  double* normal_force;        ///< per slot [N]
  double* elastic;             ///< per slot [J]
  std::uint8_t* events;        ///< per slot
  const int* law_of;           ///< law index per slot
  const CoulombTable* table;
  double h;                    ///< the last step [s] (the motion that advances the geometry)
};

/// True if this CPU runs the AVX2 kernel.
bool kept_coulomb_kernel_available();

/// Steps the four sub-contacts `slots` (kept, LinearCoulomb); returns the mask of the lanes it completed
/// (bit i for slots[i]) and in `slip` the slip dissipation of each completed lane [J]. A lane not completed has
/// not been written.
unsigned kept_coulomb_avx2(const KeptCoulombArgs& g, const std::size_t slots[4], double slip[4]);

}  // namespace talus::engine::detail
