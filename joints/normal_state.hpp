#pragma once
/// The normal state of a rock-joint sub-contact as a hydraulic aperture reads it: the closure that the law's
/// normal stress follows, and the part of it that shear dilation added. The fracture-flow coupling builds the
/// mechanical aperture b = b0 - closure + dilation from it (docs/flow.md, "Coupling").
///
///   const joints::NormalState s = joints::normal_state(law, overlap, history, joints::in_situ_shift(law, s0));
///   double b = b0 - s.closure + s.dilation;
#include "joints/contact_state.hpp"
#include "joints/joint_law.hpp"

namespace talus::joints {

struct NormalState {
  /// Normal displacement the law's normal stress follows, u_n + u_shift [m]: the closure of the joint walls from
  /// their unloaded position (sigma_n = k_n closure for LinearCoulomb, Bandis' hyperbola of it for BartonBandis,
  /// the CY normal law of it), including what dilation added to u_shift; negative when the joint is open.
  double closure = 0.0;
  /// Normal displacement added by shear dilation [m]: LinearCoulomb's tan(psi) d|u_s| while sliding, up to its
  /// dilation limit. Zero for the laws without dilation (Barton-Bandis, continuously yielding), for an intact
  /// bridge, and for a broken one (the shift it was handed at breaking is not recorded apart from dilation).
  double dilation = 0.0;
};

/// The state of one sub-contact of `law` at overlap u_n [m] with history `h`. `in_situ_shift`: the normal_shift the
/// in-situ stress gave it when it was created (in_situ_shift(); 0 without an in-situ stress), the part of
/// normal_shift that is not dilation.
NormalState normal_state(const JointLaw& law, double overlap, const ContactHistory& h, double in_situ_shift = 0.0);

/// The normal_shift that set_initial_stress() gives a sub-contact of `law` at zero overlap under the normal stress
/// sigma_n [Pa] (compression positive): the law's closure at sigma_n [m]. 0 for the sphere laws.
double in_situ_shift(const JointLaw& law, double sigma_n);

}  // namespace talus::joints
