// The law kernels (engine/contact_kernel.hpp with joints/linear_coulomb_lanes.hpp: 4 lanes with AVX2, 8 with AVX-512) against the scalar law path:
// the same scene stepped under each SIMD setting that runs a kernel (World::set_simd_lanes 4, 8, and 0: the
// widest with the 4-lane run form for face-face pairs beside it) and under the scalar setting 1 must end in a
// bitwise identical world and contact state. The scenes are cut rock masses relaxing with the geometry update
// distance d = 1 mm (so most sub-contacts are kept, the kernel's case) and joints that stay elastic, open, slide
// at the residual strength, lose a peak strength (scalar fallback) or dilate (scalar fallback). Each scene also
// asserts that both paths were taken, so that a kernel that silently handed every lane back to the scalar path
// would fail. A setting whose width this CPU lacks is skipped, and says so.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "support/rock_mass.hpp"
#include "core/error.hpp"
#include "core/simd/dispatch.hpp"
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

/// The scene relaxed `steps` steps under SIMD setting `simd_lanes` (World::set_simd_lanes).
Outcome relax(const joints::JointSettings& joint, int simd_lanes, int steps) {
  scenes::RockMassScene scene = scenes::rock_mass_scene(4, 2600.0);
  World& w = scene.world;
  w.set_simd_lanes(simd_lanes);
  ContactModelSettings cs = scenes::rock_mass_contacts(1e-3);
  cs.joint = joint;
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

/// Why a setting runs no law kernel on this CPU ("" if it runs one).
std::string missing_width(int lanes) {
  if (simd::widest(lanes) != 0) return "";
  if (lanes == simd::kWidest) return "this CPU has neither AVX2 nor AVX-512: no law kernel to compare";
  return "this CPU has no " + std::to_string(lanes) + "-lane law kernel (" +
      (lanes == 8 ? "AVX-512 F and DQ" : "AVX2") + ")";
}

/// One SIMD setting that runs a law kernel: 0 (the widest, with the run form), 4 or 8.
class CoulombKernel : public ::testing::TestWithParam<int> {};

TEST_P(CoulombKernel, FrictionalMassIsBitwiseTheScalarPath) {
  const int lanes = GetParam();
  if (const std::string why = missing_width(lanes); !why.empty()) GTEST_SKIP() << why;
  const Outcome s = relax(coulomb(), simd::kScalar, kSteps);
  EXPECT_EQ(s.vector_lanes, 0u);
  const Outcome v = relax(coulomb(), lanes, kSteps);
  expect_identical(v, s);
  // Most law evaluations of a relaxing mass at d = 1 mm are kept sub-contacts: the kernel must do them.
  EXPECT_GT(v.vector_lanes, v.law_steps / 2);
  // The vertical joints and the edge and corner contacts of the cut mass open or slide at zero strength.
  EXPECT_GT(v.separated, 0u);
  EXPECT_GT(v.slipping, 0u);
}

TEST_P(CoulombKernel, PeakToResidualAndDilationAreBitwiseTheScalarPath) {
  const int lanes = GetParam();
  if (const std::string why = missing_width(lanes); !why.empty()) GTEST_SKIP() << why;
  // Cohesion and tensile strength drop to residual on failure (the scalar path's step), then sliding at the
  // residual strength (the kernel's); with dilation every sliding lane goes back to the scalar path.
  for (double dilation : {0.0, 5.0}) {
    SCOPED_TRACE("dilation " + std::to_string(dilation));
    joints::JointSettings j = coulomb();
    j.cohesion = 2e3;
    j.tensile_strength = 1e3;
    j.residual_cohesion = 0.0;
    j.residual_tensile_strength = 0.0;
    j.dilation_angle = dilation;
    const Outcome s = relax(j, simd::kScalar, kSteps);
    EXPECT_GT(s.residual, 0u);  // some joints lost their peak strength
    EXPECT_GT(s.slipping + s.separated, 0u);
    const Outcome v = relax(j, lanes, kSteps);
    expect_identical(v, s);
    EXPECT_GT(v.vector_lanes, 0u);
    EXPECT_LT(v.vector_lanes, v.law_steps);
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, CoulombKernel, ::testing::Values(simd::kWidest, 4, 8),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return p.param == simd::kWidest ? std::string("widest") : std::to_string(p.param) + "_lanes";
                         });

TEST(CoulombKernelSetting, ScalarSettingRunsNoKernel) {
  const Outcome s = relax(coulomb(), simd::kScalar, 5);
  EXPECT_EQ(s.vector_lanes, 0u);
  EXPECT_GT(s.law_steps, 0u);
}

}  // namespace
}  // namespace talus::engine
