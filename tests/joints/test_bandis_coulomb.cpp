// Bandis-Coulomb joint (joints/bandis_coulomb.hpp) against closed forms: the normal closure path (the Bandis
// hyperbola), the shear path at constant normal stress (Coulomb strength, dilation tan(psi) per unit of plastic
// shear up to its limit, the energy balance), the tension-free opening, and the opening every law reports
// (joints::opening) for the aperture of a flow model.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "joints/joint_law.hpp"
#include "kinematics.hpp"

namespace talus::joints {
namespace {

using test::kin;

constexpr double kRel = 1e-12;  // closed forms a few operations deep: round-off only

BandisCoulomb::Params base() {
  BandisCoulomb::Params p;
  p.initial_normal_stiffness = 1e10;  // K_ni [Pa/m]
  p.max_closure = 1e-3;               // V_m [m]
  p.shear_stiffness = 1e9;            // k_s [Pa/m]
  p.friction_angle = deg2rad(35.0);
  p.dilation_angle = deg2rad(10.0);
  p.dilation_limit = 2e-3;  // [m] of plastic shear
  return p;
}

TEST(BandisCoulomb, NormalClosureFollowsTheHyperbola) {
  const BandisCoulomb law(base());
  // The closure under sigma: dv = sigma V_m / (K_ni V_m + sigma) (Bandis et al. 1983), e.g. 1e7 Pa: 1e4 / 2e7
  // = 5e-4 m; 9e7 Pa: 9e4 / 1e8 = 9e-4 m. A block pressed to that closure carries sigma A.
  for (double sigma : {1e5, 1e6, 1e7, 9e7}) {
    const double dv = sigma * 1e-3 / (1e10 * 1e-3 + sigma);
    ContactHistory h;
    const ContactResult r = law.evaluate(kin(dv, Vec3::Zero(), 2.0), h);
    EXPECT_NEAR(r.normal_force, 2.0 * sigma, 2.0 * sigma * 1e-11) << sigma;
    EXPECT_EQ(r.shear_force, Vec3::Zero());
    // Elastic energy: A K_ni V_m^2 (-x - ln(1 - x)), x = dv / V_m.
    const double x = dv / 1e-3;
    EXPECT_NEAR(r.elastic_energy, 2.0 * 1e10 * 1e-6 * (-x - std::log1p(-x)), r.elastic_energy * 1e-10);
    // The opening reports that closure, with no dilation.
    const JointOpening o = opening(JointLaw(law), dv, h);
    EXPECT_EQ(o.closure, dv);
    EXPECT_EQ(o.dilation, 0.0);
  }
  // The closure can never reach V_m: the aperture b0 - closure stays above the residual b0 - V_m.
  EXPECT_LT(law.closure().closure(1e9), 1e-3);
}

// Shear at constant normal stress sigma (the overlap follows the dilation between steps, as under a boundary
// stress): the shear traction rises at k_s to sigma tan(phi) and stays there; once sliding, the normal shift grows
// by tan(psi) per unit of plastic shear U - sigma tan(phi) / k_s until the plastic shear reaches the limit. Within a
// dilating step the closure is dv + d (the law applies its dilation d at once, as LinearCoulomb does), so the normal
// force is A sigma_n(dv + d). Energy: the shear work A tau_p (U - u_y) + A k_s u_y^2 / 2 plus the normal work of
// the opening between steps, -A (E(dv + d) - E(dv)) each, equals the final shear energy plus the dissipation.
TEST(BandisCoulomb, ShearAtConstantNormalStressDilatesUpToTheLimit) {
  const BandisCoulomb::Params p = base();
  const BandisCoulomb law(p);
  const double sigma = 2e6, A = 1.5, du = 2e-5;  // [Pa], [m^2], [m] per step
  const double kni = p.initial_normal_stiffness, vm = p.max_closure, ks = p.shear_stiffness;
  // The Bandis hyperbola in closed form: stress and energy per area at closure x [m].
  const auto stress = [&](double x) { return kni * x / (1.0 - x / vm); };
  const auto energy = [&](double x) { return kni * vm * vm * (-x / vm - std::log1p(-x / vm)); };
  const double dv = sigma * vm / (kni * vm + sigma);
  ASSERT_NEAR(stress(dv), sigma, sigma * kRel);
  const double tan_psi = std::tan(p.dilation_angle), cap = sigma * std::tan(p.friction_angle);  // tau_p [Pa]
  const double yield = cap / ks;  // elastic shear at the strength [m]
  ContactHistory h;
  double normal_work = 0.0, dissipated = 0.0, elastic = 0.0, u = 0.0, plastic_before = 0.0;
  const int steps = 400;
  for (int step = 1; step <= steps; ++step) {
    const double overlap = dv - h.normal_shift;  // the geometry has followed the dilation of the steps before
    const ContactResult r = law.evaluate(kin(overlap, Vec3(du, 0, 0), A), h);
    u += du;
    const double plastic = std::max(0.0, u - yield);
    const double d = tan_psi * (std::min(plastic, p.dilation_limit) - std::min(plastic_before, p.dilation_limit));
    plastic_before = plastic;
    EXPECT_NEAR(h.plastic_shear, plastic, 1e-12) << step;
    EXPECT_NEAR(h.dilation, tan_psi * std::min(plastic, p.dilation_limit), 1e-15) << step;
    EXPECT_EQ(h.dilation, h.normal_shift);  // nothing else shifted the normal spring
    if (u > yield + du) {
      EXPECT_NEAR(-r.shear_force.x(), A * cap, A * cap * kRel * 10) << step;
      EXPECT_TRUE(r.events & kSlipping);
    }
    EXPECT_NEAR(r.normal_force, A * stress(dv + d), A * stress(dv + d) * 1e-11) << step;
    EXPECT_GE(r.slip_dissipation, 0.0) << step;  // tan(psi) <= tan(phi): dilation never makes energy
    normal_work -= A * (energy(dv + d) - energy(dv));
    dissipated += r.slip_dissipation;
    elastic = r.elastic_energy;
  }
  ASSERT_GT(u, yield + p.dilation_limit);  // the path reached the limit
  EXPECT_NEAR(h.dilation, tan_psi * p.dilation_limit, 1e-15);
  // The last steps did not dilate: the normal spring holds A E(dv), as at the start.
  EXPECT_NEAR(elastic, A * (energy(dv) + 0.5 * cap * cap / ks), elastic * 1e-10);
  const double shear_work = A * (cap * (u - yield) + 0.5 * ks * yield * yield);
  const double work = shear_work + normal_work;
  EXPECT_NEAR(work, elastic - A * energy(dv) + dissipated, 1e-9 * shear_work);
  EXPECT_LT(normal_work, 0.0);  // the dilation pushed the walls apart
}

TEST(BandisCoulomb, OpensWithoutTensionAndReleasesTheShearEnergy) {
  const BandisCoulomb law(base());
  ContactHistory h;
  law.evaluate(kin(1e-4, Vec3(1e-5, 0, 0)), h);
  const double tau = h.shear[0];
  ASSERT_NE(tau, 0.0);
  const ContactResult r = law.evaluate(kin(-1e-6, Vec3::Zero()), h);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_TRUE(r.events & kSeparated);
  EXPECT_NEAR(r.slip_dissipation, 0.5 * tau * tau / 1e9, 1e-12 * tau * tau / 1e9);
  EXPECT_EQ(h.shear[0], 0.0);
  EXPECT_LT(opening(JointLaw(law), -1e-6, h).closure, 0.0);  // open
}

TEST(BandisCoulomb, InSituStressStartsAtItsClosure) {
  const BandisCoulomb law(base());
  ContactHistory h;
  ContactKinematics k = kin(0.0, Vec3::Zero());
  law.set_initial_stress(k, 5e6, Vec3(1e5, 0, 0), h);
  const ContactResult r = law.evaluate(k, h);
  EXPECT_NEAR(r.normal_force, 5e6, 5e6 * 1e-12);
  EXPECT_NEAR(r.shear_force.x(), 1e5, 1e5 * kRel);
  EXPECT_NEAR(opening(JointLaw(law), 0.0, h).closure, law.closure().closure(5e6), 1e-18);
}

TEST(BandisCoulomb, BadParametersNameTheirKey) {
  const auto key_of = [](BandisCoulomb::Params p) {
    try {
      BandisCoulomb law(p);
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string();
  };
  BandisCoulomb::Params p = base();
  p.max_closure = 0.0;
  EXPECT_EQ(key_of(p), "bb_max_closure");
  p = base();
  p.dilation_angle = deg2rad(40.0);  // above phi
  EXPECT_EQ(key_of(p), "dilation_angle");
  p = base();
  p.dilation_limit = -1.0;
  EXPECT_EQ(key_of(p), "dilation_limit");
  EXPECT_EQ(key_of(base()), "");
  // Built from [joint] by name.
  JointSettings s;
  s.model = "bandis_coulomb";
  s.dilation_angle = 5.0;
  EXPECT_TRUE(std::holds_alternative<BandisCoulomb>(make_joint_law(s)));
}

// Every law reports the closure that carries its normal stress and the dilation it added: LinearCoulomb's closure
// is sigma / k_n, BartonBandis's the hyperbola's, and a dilating LinearCoulomb's dilation is the normal shift that
// sliding added (tan(psi) d|u_s| per sliding step).
TEST(JointOpening, EveryLawReportsClosureAndDilation) {
  LinearCoulomb::Params lc;
  lc.normal_stiffness = 1e10;
  lc.shear_stiffness = 1e9;
  lc.friction_angle = deg2rad(30.0);
  lc.residual_friction_angle = lc.friction_angle;
  lc.dilation_angle = deg2rad(8.0);
  const LinearCoulomb coulomb(lc);
  ContactHistory h;
  ContactKinematics k = kin(0.0, Vec3::Zero());
  coulomb.set_initial_stress(k, 3e6, Vec3::Zero(), h);  // sigma = 3e6 Pa at overlap 0
  EXPECT_NEAR(opening(JointLaw(coulomb), 0.0, h).closure, 3e6 / 1e10, 1e-20);
  const double shift0 = h.normal_shift;
  // Shear at fixed overlap: elastic to 3e6 tan 30 / 1e9 = 1.73e-3 m, then sliding; each sliding step adds tan(8)
  // times its |u_s| increment to the normal shift, and the opening's dilation follows.
  double expected = 0.0;
  for (int step = 0; step < 300; ++step) {
    const ContactResult r = coulomb.evaluate(kin(0.0, Vec3(1e-5, 0, 0)), h);
    if (r.events & kSlipping) expected += std::tan(lc.dilation_angle) * 1e-5;
  }
  ASSERT_GT(expected, 0.0);
  const JointOpening o = opening(JointLaw(coulomb), 0.0, h);
  EXPECT_NEAR(o.dilation, expected, 1e-12 * expected);
  EXPECT_NEAR(o.closure, shift0 + o.dilation, 1e-14 * o.closure);  // sums in another order
  // Barton-Bandis: the hyperbola's closure at the stress it carries, no dilation.
  BartonBandis::Params bb;
  const BartonBandis barton(bb);
  ContactHistory g;
  barton.set_initial_stress(k, 4e6, Vec3::Zero(), g);
  const JointOpening ob = opening(JointLaw(barton), 0.0, g);
  EXPECT_NEAR(ob.closure, 4e6 * bb.max_closure / (bb.initial_normal_stiffness * bb.max_closure + 4e6), 1e-18);
  EXPECT_EQ(ob.dilation, 0.0);
}

}  // namespace
}  // namespace talus::joints
