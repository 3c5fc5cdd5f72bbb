// The law kernels (engine/coulomb_kernel.hpp: 4 lanes with AVX2, 8 with AVX-512) against the scalar law path:
// the same scene stepped with ContactModelSettings::simd on (each width the CPU runs, and the widest with the
// 4-lane run form for face-face pairs beside it) and off must end in a bitwise identical world and contact
// state. The scenes
// are cut rock masses relaxing with the geometry update distance d = 1 mm (so most sub-contacts are kept,
// the kernel's case) and joints that stay elastic, open, slide at the residual strength, lose a peak
// strength (scalar fallback) or dilate (scalar fallback). Each scene also asserts that both paths were
// taken, so that a kernel that silently handed every lane back to the scalar path would fail. On a CPU
// without a width the same runs check that the setting leaves the scalar path alone.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "support/rock_mass.hpp"
#include "core/error.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"

namespace talus::engine {
namespace {

struct Outcome {
  std::uint64_t world_hash = 0;
  ContactModelState state;
  std::uint64_t vector_lanes = 0;
  std::uint64_t law_steps = 0;  ///< sub-contact law evaluations over the run
  std::size_t separated = 0, slipping = 0, residual = 0;
};

/// The scalar law path (simd off), for relax()'s simd_lanes.
constexpr int kScalar = -1;

/// simd_lanes: kScalar, else ContactModelSettings::simd_lanes (0: the widest kernel, and the run form beside it).
Outcome relax(const joints::JointSettings& joint, int simd_lanes, int steps) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(4, 2600.0);
  World& w = scene.world;
  ContactModelSettings cs = scenes::rock_mass_contacts(1e-3);
  cs.joint = joint;
  cs.simd = simd_lanes != kScalar;
  cs.simd_lanes = simd_lanes == kScalar ? 0 : simd_lanes;
  ContactModel* c = install_contacts(w, cs);
  MechanicsSettings m;  // relax, local damping 0.8, gravity at once (the joints must slip)
  m.initialisation = Initialisation::None;
  m.max_steps = 1;
  Outcome out;
  for (int k = 0; k < steps; ++k) {
    run(w, m);
    out.law_steps += c->sub_contacts().size();
  }
  out.world_hash = w.state_hash();
  out.state = c->export_state();
  out.vector_lanes = c->vector_lanes();
  const SubContactArrays& sc = c->sub_contacts();
  for (std::size_t s = 0; s < sc.size(); ++s) {
    if (sc.events[s] & joints::kSeparated) ++out.separated;
    if (sc.events[s] & joints::kSlipping) ++out.slipping;
    if (sc.history[s].state & joints::kResidual) ++out.residual;
  }
  return out;
}

template <class T, class Alloc>
bool same_bytes(const std::vector<T, Alloc>& x, const std::vector<T, Alloc>& y) {
  return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0);
}

void expect_identical(const Outcome& v, const Outcome& s) {
  EXPECT_EQ(v.world_hash, s.world_hash);
  const SubContactArrays& x = v.state.current;
  const SubContactArrays& y = s.state.current;
  ASSERT_EQ(x.size(), y.size());
  EXPECT_TRUE(same_bytes(x.point, y.point));
  EXPECT_TRUE(same_bytes(x.overlap, y.overlap));
  EXPECT_TRUE(same_bytes(x.drift, y.drift));
  EXPECT_TRUE(same_bytes(x.history, y.history));
  EXPECT_TRUE(same_bytes(x.force, y.force));
  EXPECT_TRUE(same_bytes(x.normal_force, y.normal_force));
  EXPECT_TRUE(same_bytes(x.elastic, y.elastic));
  EXPECT_TRUE(same_bytes(x.events, y.events));
  EXPECT_EQ(v.state.elastic, s.state.elastic);
  EXPECT_EQ(v.state.friction, s.state.friction);
}

/// The rock mass's joints (LinearCoulomb kn 1e10, ks 1e9 Pa/m, phi 30 deg, no cohesion).
joints::JointSettings coulomb() { return scenes::rock_mass_contacts(1e-3).joint; }

// The steps of the runs: 60 steps of a 4^3 mass (48 free blocks, about 1,100 sub-contacts).
constexpr int kSteps = 60;

/// Whether this CPU runs the kernel of `lanes` lanes.
bool runs(int lanes) {
  int width = 0;
  return detail::kept_coulomb_kernel(lanes, width) != nullptr;
}

TEST(CoulombKernel, FrictionalMassIsBitwiseTheScalarPath) {
  const Outcome s = relax(coulomb(), kScalar, kSteps);
  EXPECT_EQ(s.vector_lanes, 0u);
  for (int lanes : {0, 4, 8}) {
    SCOPED_TRACE(lanes);
    const Outcome v = relax(coulomb(), lanes, kSteps);
    expect_identical(v, s);
    if (!runs(lanes)) {
      // Without that width the setting must leave the scalar path alone: nothing done by the kernel.
      EXPECT_EQ(v.vector_lanes, 0u);
      continue;
    }
    // Most law evaluations of a relaxing mass at d = 1 mm are kept sub-contacts: the kernel must do them.
    EXPECT_GT(v.vector_lanes, v.law_steps / 2);
    // The vertical joints and the edge and corner contacts of the cut mass open or slide at zero strength.
    EXPECT_GT(v.separated, 0u);
    EXPECT_GT(v.slipping, 0u);
  }
}

TEST(CoulombKernel, PeakToResidualAndDilationAreBitwiseTheScalarPath) {
  // Cohesion and tensile strength drop to residual on failure (the scalar path's step), then sliding at the
  // residual strength (the kernel's); with dilation every sliding lane goes back to the scalar path.
  for (double dilation : {0.0, 5.0}) {
    joints::JointSettings j = coulomb();
    j.cohesion = 2e3;
    j.tensile_strength = 1e3;
    j.residual_cohesion = 0.0;
    j.residual_tensile_strength = 0.0;
    j.dilation_angle = dilation;
    const Outcome s = relax(j, kScalar, kSteps);
    EXPECT_GT(s.residual, 0u);  // some joints lost their peak strength
    EXPECT_GT(s.slipping + s.separated, 0u);
    for (int lanes : {0, 4, 8}) {
      SCOPED_TRACE(std::to_string(lanes) + " lanes, dilation " + std::to_string(dilation));
      const Outcome v = relax(j, lanes, kSteps);
      expect_identical(v, s);
      if (runs(lanes)) {
        EXPECT_GT(v.vector_lanes, 0u);
        EXPECT_LT(v.vector_lanes, v.law_steps);
      } else {
        EXPECT_EQ(v.vector_lanes, 0u);  // without that width: the scalar path only
      }
    }
  }
}

TEST(CoulombKernel, LaneWidthOtherThanZeroFourOrEightIsRejected) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(2, 2600.0);
  ContactModelSettings cs = scenes::rock_mass_contacts(1e-3);
  cs.simd_lanes = 2;
  try {
    ContactModel model(scene.world, cs);
    FAIL() << "simd_lanes = 2 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simd lanes must be 0 (the widest), 4 or 8, got 2"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace talus::engine
