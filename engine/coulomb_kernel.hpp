#pragma once
/// Vector kernel of the law pass (ContactModel::evaluate_laws) for its common case: a kept sub-contact
/// (advanced by the rigid motion of its blocks, not re-detected this step) following joints::LinearCoulomb
/// whose strength is already residual or that stays elastic in the step, without contact damping or in-situ
/// stress: elastic, open (tension cut-off) or sliding without dilation.
/// Four (AVX2) or eight (AVX-512) such sub-contacts are stepped at once, each lane doing the scalar path's
/// operations in the same order (no FMA), so the results are bitwise those of the scalar path; a lane that
/// leaves the common case (a strength drop from the peak, slip with dilation, a plane spin of 1e-3 rad or more)
/// is left untouched and reported, and the caller steps it with the scalar path. Why: the scalar law pass ran at an IPC near the
/// machine's limit, so its cost was its instruction count, which the lanes divide (docs/performance/engine.md,
/// "Session 4"); with eight lanes it waits on memory instead (there, "Session 9").
/// The body is written once over the lane type (engine/coulomb_kernel_lanes.hpp); each width has its own
/// translation unit compiled for its instruction set.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/coulomb_kernel_args.hpp"
#include "joints/joint_law.hpp"

namespace talus::engine::detail {

/// The LinearCoulomb parameters of the law table, by law index (entries of other laws are unused).
struct CoulombTable {
  std::vector<double> kn, ks;                       ///< [Pa/m]
  std::vector<double> tan_phi, tan_phi_residual;    ///< [-]
  std::vector<double> cohesion, cohesion_residual;  ///< [Pa]
  std::vector<double> tensile, tensile_residual;    ///< [Pa]
  std::vector<double> dilates;                      ///< all bits set if tan(psi) > 0 (a slip mask), else 0
  std::vector<std::uint8_t> is_coulomb;             ///< 1 if laws[i] is a LinearCoulomb
  explicit CoulombTable(const std::vector<joints::JointLaw>& laws);
};

/// The CoulombTable's arrays as the kernels read them (valid while the table lives).
CoulombLaws view(const CoulombTable& table);

/// The widest kernel this CPU runs (8 lanes with AVX-512 F and DQ, else 4 with AVX2), or, for `lanes` 4 or
/// 8, that one if the CPU runs it; nullptr if none. `lanes_out` receives its width (0 for none).
KeptCoulombKernel kept_coulomb_kernel(int lanes, int& lanes_out);

}  // namespace talus::engine::detail
