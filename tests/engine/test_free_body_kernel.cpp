// The free-body kernel of World::integrate (engine/free_body_kernel.hpp: 4 lanes with AVX2, 8 with AVX-512)
// against the scalar path: the same scene stepped with World::set_simd_lanes 1 (scalar) and 4 and 8 (a width
// the CPU lacks is skipped, and says so) must end in a bitwise identical state, with the same ledger after every step and the same angular
// velocities and unbalanced forces. The scene has perturbed cubes falling and tumbling in a walled box (fixed walls
// in the first batch of lanes, contacts), a fixed block with a prescribed velocity and angular velocity in the
// middle of a batch, and 1 x 2 x 3 m blocks in free fall spinning slowly (the kernel's Taylor range), fast (a
// sub-rotation of 1e-3 rad or more: scalar fallback), about a principal axis or not at all (sub-rotations by
// exactly 0, on orientations with -0 coefficients), some under applied loads; the body count leaves a partial
// batch at the end. It runs undamped and with both kinds of local damping. Each run also asserts that both paths
// were taken, so that a kernel that silently handed every lane back to the scalar path would fail. Mutants that
// this test catches: the squared norm of `normalize` summed in another order, the theta == 0 blend left out,
// two energy contributions added in swapped order.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>

#include "support/cube_bed.hpp"
#include "core/error.hpp"
#include "core/simd/dispatch.hpp"
#include "engine/contacts.hpp"

namespace talus::engine {
namespace {

struct Outcome {
  std::uint64_t state_hash = 0;
  std::uint64_t derived_hash = 0;  ///< the ledger of every step; angular velocities, unbalanced forces and torques
  std::uint64_t vector_lanes = 0;
  std::uint64_t free_block_steps = 0;
};

constexpr int kSteps = 300;
constexpr double kDt = 1.5e-3;  // [s]

/// The scene stepped kSteps times under SIMD setting `lanes` (World::set_simd_lanes) and damping `kind`.
Outcome tumble(int lanes, DampingKind kind) {
  scenes::CubeScene scene = scenes::cube_scene(3, 3, 3);  // 5 fixed walls, then 27 cubes
  World& w = scene.world;
  const auto box = [](const Vec3& size, const Vec3& centre) {
    BodyDefinition d;
    d.shape = blocks::Polyhedron::box(centre - 0.5 * size, centre + 0.5 * size);
    return d;
  };
  BodyDefinition prescribed = box(Vec3(1, 1, 1), Vec3(-20, 0, 2));
  prescribed.fixed = true;
  prescribed.velocity = Vec3(0.1, 0, 0.05);
  prescribed.angular_velocity = Vec3(0.2, -0.1, 0.3);
  w.add_body(prescribed);
  // theta = 0.5 dt w_k per sub-rotation (dt w_k for the middle one): above 1e-3 rad for the fast ones, below
  // 4e-4 for the slow ones. The block spinning about its principal axis z turns about it only (the other
  // sub-rotations are skipped); the one at rest has no torque, so all of its sub-rotations are skipped.
  const Vec3 spins[] = {{3, 9, 2},       {0.2, -0.5, 0.3}, {-4, 1, 8}, {0.1, 0.3, -0.4}, {0, 0, 0.5},
                        {0.3, 0.1, 0.2}, {0, 0, 0},        {5, -7, 3}, {-0.2, 0.1, 0.3}, {0.4, 0, 0.1}};
  for (int k = 0; k < 10; ++k) {
    BodyDefinition d = box(Vec3(1, 2, 3), Vec3(-10, 6.0 * k, 5));
    d.angular_velocity = spins[k];
    d.velocity = Vec3(0.01 * k, 0, 0);
    if (k % 2 == 1) {  // applied work, so that the order of the energy sums matters
      d.applied_force = Vec3(100.0 * k, -50, 30);
      d.applied_torque = Vec3(10, -20, 5.0 * k);
    }
    w.add_body(d);
  }
  EXPECT_EQ(w.body_count() % 4, 3);  // a partial batch at the end for both widths
  // The zero coefficients of the orientations (of the axis-aligned blocks) made -0: the same rotations, whose bits
  // a sub-rotation by theta = 0 must keep (the scalar path returns early; cos 1, sin 0 would give +0).
  WorldState state = w.export_state();
  for (Quat& q : state.bodies.orientation)
    for (int k = 0; k < 4; ++k)
      if (q.coeffs()[k] == 0.0) q.coeffs()[k] = -0.0;
  w.import_state(state);
  ContactModelSettings cs;
  cs.joint.normal_stiffness = 5e7;
  cs.joint.shear_stiffness = 1.25e7;
  cs.joint.friction_angle = 27.0;
  cs.contact_damping = 0.2;
  install_contacts(w, cs);
  w.set_damping(kind, kind == DampingKind::None ? 0.0 : 0.3);
  w.set_simd_lanes(lanes);
  Outcome out;
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a of the bits
  const auto mix = [&h](double x) {
    const auto bits = std::bit_cast<std::uint64_t>(x);
    for (int b = 0; b < 64; b += 8) h = (h ^ ((bits >> b) & 0xffu)) * 1099511628211ULL;
  };
  for (int k = 0; k < kSteps; ++k) {
    w.step(kDt);
    // The ledger after every step: a later step's larger sums could round a difference away.
    const EnergyLedger& e = w.energy();
    for (double x : {e.kinetic, e.gravity, e.applied, e.damping, e.contact_work}) mix(x);
  }
  out.state_hash = w.state_hash();
  for (BodyId i = 0; i < w.body_count(); ++i)
    for (const Vec3* v : {&w.angular_velocity(i), &w.unbalanced_force(i), &w.unbalanced_torque(i)})
      for (int k = 0; k < 3; ++k) mix((*v)[k]);
  out.derived_hash = h;
  out.vector_lanes = w.integrate_vector_lanes();
  for (BodyId i = 0; i < w.body_count(); ++i) out.free_block_steps += w.fixed(i) ? 0 : kSteps;
  return out;
}

/// One width of the kernel: 4 or 8 lanes.
class FreeBodyKernel : public ::testing::TestWithParam<int> {};

TEST_P(FreeBodyKernel, TumblingBlocksAreBitwiseTheScalarPath) {
  const int lanes = GetParam();
  if (!simd::runs(lanes, lanes))
    GTEST_SKIP() << "this CPU has no " << lanes << "-lane free-body kernel ("
                 << (lanes == 8 ? "AVX-512 F and DQ" : "AVX2") << ")";
  for (DampingKind kind : {DampingKind::None, DampingKind::Local, DampingKind::Combined}) {
    SCOPED_TRACE("damping kind " + std::to_string(static_cast<int>(kind)));
    const Outcome s = tumble(simd::kScalar, kind);
    EXPECT_EQ(s.vector_lanes, 0u);
    const Outcome v = tumble(lanes, kind);
    EXPECT_EQ(v.state_hash, s.state_hash);
    EXPECT_EQ(v.derived_hash, s.derived_hash);
    // Most free blocks are in full batches and turn slowly; the fast spinners and the last batch do not.
    EXPECT_GT(v.vector_lanes, v.free_block_steps / 2);
    EXPECT_LT(v.vector_lanes, v.free_block_steps);
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, FreeBodyKernel, ::testing::Values(4, 8),
                         [](const ::testing::TestParamInfo<int>& p) { return std::to_string(p.param) + "_lanes"; });

TEST(WorldSimdSetting, AcceptsZeroOneFourAndEightOnly) {
  World w;
  for (int lanes : {0, 1, 4, 8}) {
    EXPECT_NO_THROW(w.set_simd_lanes(lanes));
    EXPECT_EQ(w.simd_lanes(), lanes);
  }
  for (int lanes : {-1, 2, 3, 16}) {
    try {
      w.set_simd_lanes(lanes);
      FAIL() << "simd lanes = " << lanes << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("simd lanes must be 0 (the widest the CPU runs), 1 (the scalar path), 4 "
                                           "or 8, got " +
                                           std::to_string(lanes)),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(w.simd_lanes(), 8);  // a rejected value leaves the setting as it was
}

}  // namespace
}  // namespace talus::engine
