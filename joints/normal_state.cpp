#include "joints/normal_state.hpp"

namespace talus::joints {

NormalState normal_state(const JointLaw& law, double overlap, const ContactHistory& h, double in_situ_shift) {
  NormalState s;
  s.closure = overlap + h.normal_shift;
  // Only LinearCoulomb adds dilation to normal_shift; the other laws' normal_shift is the in-situ (or hand-over)
  // closure alone.
  if (const auto* c = std::get_if<LinearCoulomb>(&law); c && c->tan_dilation() > 0.0)
    s.dilation = h.normal_shift - in_situ_shift;
  return s;
}

double in_situ_shift(const JointLaw& law, double sigma_n) {
  ContactKinematics k;  // a new contact at zero overlap, unit area
  k.area = 1.0;
  ContactHistory h;
  return set_initial_stress(law, k, sigma_n, Vec3::Zero(), h) ? h.normal_shift : 0.0;
}

}  // namespace talus::joints
