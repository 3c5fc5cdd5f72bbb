#include "engine/contact_laws.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <string>

#include "contact/manifold.hpp"

namespace talus::engine {

namespace {

/// Safety factor on the opening at which a bonded contact reaches its tensile strength (docs/engine.md).
constexpr double kTensionRangeFactor = 2.0;

/// True for a model whose normal stiffness is the hyperbola's (its initial stiffness enters the time step).
bool uses_hyperbola(const joints::JointSettings& j) {
  return j.model == "barton_bandis" || j.model == "bandis_coulomb";
}

}  // namespace

ContactLaws::ContactLaws(const World& world, const ContactModelSettings& settings) {
  const joints::JointLaw law = joints::make_joint_law(settings.joint);
  laws_.push_back(law);
  for (const joints::JointSettings& j : settings.fracture_joint) {
    laws_.push_back(joints::make_joint_law(j));
    laws_.push_back(joints::make_bridge_law(j));
  }
  coulomb_ = joints::LinearCoulombTable(laws_);
  for (const joints::JointLaw& l : laws_) {
    const joints::LawTraits t = joints::traits(l);
    uses_area_.push_back(t.uses_area ? 1 : 0);
    tension_free_.push_back(t.uses_area && !t.carries_tension ? 1 : 0);
    vector_kernel_.push_back(t.vector_kernel ? 1 : 0);
  }
  const int n = world.body_count();
  const int fractures = static_cast<int>(settings.fracture_joint.size());
  face_law_.resize(static_cast<std::size_t>(n));
  for (BodyId i = 0; i < n; ++i)
    for (const blocks::Face& f : world.local_shape(i).faces())
      face_law_[static_cast<std::size_t>(i)].push_back(
          f.fracture >= 0 && f.fracture < fractures ? 1 + 2 * f.fracture + (f.on_rock_bridge() ? 1 : 0) : 0);
  // Stiffness per unit area at zero overlap and the nominal [joint] stiffnesses: the largest is the scale
  // of the critical time step.
  joints::ContactKinematics unit;
  unit.area = 1.0;
  const joints::ContactStiffness k0 = joints::stiffness(law, unit, joints::ContactHistory{});
  stiffness_scale_ = std::max({k0.normal, k0.shear, settings.joint.normal_stiffness, settings.joint.shear_stiffness});
  for (const joints::JointLaw& l : laws_) {
    const joints::ContactStiffness kl = joints::stiffness(l, unit, joints::ContactHistory{});
    stiffness_scale_ = std::max({stiffness_scale_, kl.normal, kl.shear});
  }
  for (const joints::JointSettings& j : settings.fracture_joint)
    stiffness_scale_ = std::max({stiffness_scale_, j.normal_stiffness, j.shear_stiffness,
                                 uses_hyperbola(j) ? j.bb_initial_normal_stiffness : 0.0});
  if (uses_hyperbola(settings.joint))
    stiffness_scale_ = std::max(stiffness_scale_, settings.joint.bb_initial_normal_stiffness);
}

int ContactLaws::law_of(BodyId a, BodyId b, std::uint64_t feature) const {
  // feature id: a's (kind << 30 | index) in the high 32 bits, b's in the low 32 bits (contact/manifold.hpp).
  const auto face_of = [&](BodyId body, std::uint32_t half) {
    if ((half >> 30) != static_cast<std::uint32_t>(contact::FeatureKind::Face)) return -1;
    const std::vector<int>& laws = face_law_[static_cast<std::size_t>(body)];
    const std::uint32_t f = half & 0x3fffffffu;
    return f < laws.size() ? laws[f] : -1;
  };
  const int la = face_of(a, static_cast<std::uint32_t>(feature >> 32));
  if (la > 0) return la;
  const int lb = face_of(b, static_cast<std::uint32_t>(feature & 0xffffffffu));
  return lb > 0 ? lb : 0;
}

/// kTensionRangeFactor x the largest (T + sigma_0) / kn over the laws in use, T the tensile strength, kn the
/// normal stiffness and sigma_0 the largest compression of the initial stress (which shifts the opening at
/// failure). A contact lost by detection earlier would drop its tension without failing.
void ContactLaws::replace(const joints::JointSettings& joint,
                          const std::vector<joints::JointSettings>& fracture_joint) {
  std::vector<joints::JointLaw> laws{joints::make_joint_law(joint)};
  for (const joints::JointSettings& j : fracture_joint) {
    laws.push_back(joints::make_joint_law(j));
    laws.push_back(joints::make_bridge_law(j));
  }
  if (laws.size() != laws_.size())
    throw InputError("replace_laws: " + std::to_string(laws.size()) + " laws for a table of " +
                     std::to_string(laws_.size()));
  joints::ContactKinematics unit;
  unit.area = 1.0;
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const joints::ContactStiffness a = joints::stiffness(laws[k], unit, joints::ContactHistory{});
    const joints::ContactStiffness b = joints::stiffness(laws_[k], unit, joints::ContactHistory{});
    const joints::LawTraits t = joints::traits(laws[k]);
    if (laws[k].index() != laws_[k].index() || a.normal != b.normal || a.shear != b.shear ||
        (t.uses_area && !t.carries_tension) != (tension_free_[k] != 0))
      throw InputError("replace_laws: law " + std::to_string(k) + " differs in kind, stiffness or tension");
  }
  laws_ = std::move(laws);
  coulomb_ = joints::LinearCoulombTable(laws_);
}

double ContactLaws::tension_range(const World& world, const ContactModelSettings& s) {
  double sigma0 = 0.0;
  if (s.initial_stress)
    sigma0 = std::max(0.0, -Eigen::SelfAdjointEigenSolver<Mat3>(*s.initial_stress).eigenvalues().minCoeff());
  double opening = 0.0;
  const auto joint_opening = [&](const joints::JointSettings& j) {
    if (j.model == "coulomb" && j.tensile_strength > 0)
      opening = std::max(opening, (j.tensile_strength + sigma0) / j.normal_stiffness);
  };
  joint_opening(s.joint);
  for (const joints::JointSettings& j : s.fracture_joint) joint_opening(j);
  // Bridge laws apply only to faces with fracture_fraction < 1.
  for (BodyId i = 0; i < world.body_count(); ++i)
    for (const blocks::Face& f : world.local_shape(i).faces()) {
      if (!f.on_rock_bridge() || f.fracture >= static_cast<int>(s.fracture_joint.size())) continue;
      const joints::JointSettings& j = s.fracture_joint[static_cast<std::size_t>(f.fracture)];
      if (j.bridge_tensile_strength > 0)
        opening = std::max(
            opening, (j.bridge_tensile_strength + sigma0) / j.bridge_normal_stiffness.value_or(j.normal_stiffness));
    }
  return kTensionRangeFactor * opening;
}

}  // namespace talus::engine
