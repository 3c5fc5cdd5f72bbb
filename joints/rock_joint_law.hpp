#pragma once
/// The laws a joint set (a rock fracture) can follow, as one value type with no virtual call:
/// std::variant over the law classes, dispatched with std::visit (a jump on the index).
#include <variant>

#include "joints/bandis_coulomb.hpp"
#include "joints/barton_bandis.hpp"
#include "joints/continuously_yielding.hpp"
#include "joints/linear_coulomb.hpp"

namespace talus::joints {

using RockJointLaw = std::variant<LinearCoulomb, BartonBandis, ContinuouslyYielding, BandisCoulomb>;

inline ContactResult evaluate(const RockJointLaw& law, const ContactKinematics& k, ContactHistory& h) {
  return std::visit([&](const auto& l) { return l.evaluate(k, h); }, law);
}
inline ContactStiffness stiffness(const RockJointLaw& law, const ContactKinematics& k, const ContactHistory& h) {
  return std::visit([&](const auto& l) { return l.stiffness(k, h); }, law);
}
inline void set_initial_stress(const RockJointLaw& law, const ContactKinematics& k, double sigma_n, const Vec3& tau,
                               ContactHistory& h) {
  std::visit([&](const auto& l) { l.set_initial_stress(k, sigma_n, tau, h); }, law);
}

}  // namespace talus::joints
