// Linear Coulomb joint: force-displacement paths against values derived by hand in each test.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "joints/linear_coulomb.hpp"
#include "kinematics.hpp"

namespace talus::joints {
namespace {

// Relative tolerance for closed-form checks: every value is a handful of floating-point operations
// away from the hand result, so 1e-12 relative covers round-off with margin.
constexpr double kRel = 1e-12;

using test::kin;

LinearCoulomb::Params base() {
  LinearCoulomb::Params p;
  p.normal_stiffness = 1e9;  // [Pa/m]
  p.shear_stiffness = 1e8;   // [Pa/m]
  p.friction_angle = deg2rad(30.0);
  p.residual_friction_angle = deg2rad(30.0);
  return p;
}

TEST(LinearCoulomb, NormalLoadingAndUnloadingIsLinearAndElastic) {
  const LinearCoulomb law(base());
  ContactHistory h;
  // kn = 1e9 Pa/m, A = 2 m^2, u_n = 1e-4 m -> Fn = 1e9 * 2 * 1e-4 = 2e5 N;
  // stored energy 0.5 kn A u^2 = 0.5 * 1e9 * 2 * 1e-8 = 10 J.
  ContactResult r = law.evaluate(kin(1e-4, Vec3::Zero(), 2.0), h);
  EXPECT_NEAR(r.normal_force, 2e5, 2e5 * kRel);
  EXPECT_NEAR(r.elastic_energy, 10.0, 10.0 * kRel);
  EXPECT_EQ(r.events, 0);
  // Unloading to 5e-5 m -> 1e5 N and 2.5 J, nothing dissipated.
  r = law.evaluate(kin(5e-5, Vec3::Zero(), 2.0), h);
  EXPECT_NEAR(r.normal_force, 1e5, 1e5 * kRel);
  EXPECT_NEAR(r.elastic_energy, 2.5, 2.5 * kRel);
  EXPECT_EQ(r.slip_dissipation, 0.0);
  // Back to zero overlap: no force (cohesionless joint without tension: touching, not separated).
  r = law.evaluate(kin(0.0, Vec3::Zero(), 2.0), h);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(r.elastic_energy, 0.0);
}

TEST(LinearCoulomb, ShearForceIsCappedAtMuFnPlusCA) {
  LinearCoulomb::Params p = base();
  p.cohesion = 1e4;           // [Pa]
  p.residual_cohesion = 1e4;  // no peak/residual distinction in this test
  const LinearCoulomb law(p);
  ContactHistory h;
  const double A = 2.0, un = 1e-4;
  // sigma_n = 1e9 * 1e-4 = 1e5 Pa, Fn = 2e5 N; cap = mu Fn + c A = tan(30) * 2e5 + 1e4 * 2
  //         = 115470.0538 + 20000 = 135470.0538 N.
  const double cap = std::tan(deg2rad(30.0)) * 2e5 + 1e4 * 2.0;
  // Elastic: each 1e-4 m step adds ks A du = 1e8 * 2 * 1e-4 = 2e4 N opposing the motion.
  for (int i = 1; i <= 6; ++i) {
    const ContactResult r = law.evaluate(kin(un, Vec3(1e-4, 0, 0), A), h);
    EXPECT_NEAR(r.shear_force.x(), -2e4 * i, 2e4 * i * kRel) << "step " << i;
    EXPECT_EQ(r.events & kSlipping, 0);
  }
  // Step 7 would reach 1.4e5 N > cap: slip at the cap, opposing +x, and no failure event.
  ContactResult r = law.evaluate(kin(un, Vec3(1e-4, 0, 0), A), h);
  EXPECT_NEAR(r.shear_force.x(), -cap, cap * kRel);
  EXPECT_NEAR(r.shear_force.norm(), cap, cap * kRel);
  EXPECT_TRUE(r.events & kSlipping);
  EXPECT_EQ(r.events & kShearFailure, 0);
  // Friction work of that step: cap * plastic slip; plastic slip = (1.4e5 - cap) / (ks A).
  EXPECT_NEAR(r.slip_dissipation, cap * (1.4e5 - cap) / (1e8 * A), 1e-9);
  // Turning the motion to +y by 1e-3 m: trial = (-cap, -ks A 1e-3) = (-cap, -2e5) N, returned
  // radially to the cap: (-cap, -2e5) * cap / sqrt(cap^2 + 4e10).
  r = law.evaluate(kin(un, Vec3(0, 1e-3, 0), A), h);
  const double len = std::sqrt(cap * cap + 4e10);
  EXPECT_NEAR(r.shear_force.x(), -cap * cap / len, cap * kRel);
  EXPECT_NEAR(r.shear_force.y(), -2e5 * cap / len, cap * kRel);
  EXPECT_NEAR(r.shear_force.norm(), cap, cap * kRel);
  EXPECT_NEAR(r.normal_force, 2e5, 2e5 * kRel);
}

TEST(LinearCoulomb, ShearFailureDropsToResidualStrength) {
  LinearCoulomb::Params p = base();
  p.cohesion = 1e4;
  p.tensile_strength = 5e3;
  p.residual_friction_angle = deg2rad(25.0);
  p.residual_cohesion = 0.0;
  p.residual_tensile_strength = 0.0;
  const LinearCoulomb law(p);
  ContactHistory h;
  const double A = 1.0, un = 1e-4;  // sigma_n = 1e5 Pa
  // Peak = 1e4 + 1e5 tan 30 = 67735.0269 Pa; residual = 1e5 tan 25 = 46630.7658 Pa.
  const double peak = 1e4 + 1e5 * std::tan(deg2rad(30.0));
  const double res = 1e5 * std::tan(deg2rad(25.0));
  // Load elastically to 6e4 Pa (6e-4 m at ks = 1e8): below the peak.
  ContactResult r = law.evaluate(kin(un, Vec3(6e-4, 0, 0), A), h);
  EXPECT_NEAR(r.shear_force.x(), -6e4, 6e4 * kRel);
  EXPECT_EQ(r.events, 0);
  // Another 2e-4 m: trial 8e4 Pa > peak -> shear failure, drop to the residual envelope.
  r = law.evaluate(kin(un, Vec3(2e-4, 0, 0), A), h);
  EXPECT_TRUE(r.events & kShearFailure);
  EXPECT_TRUE(r.events & kSlipping);
  EXPECT_NEAR(r.shear_force.x(), -res, res * kRel);
  // Dissipation: slip at the residual over (trial - peak)/ks plus the elastic energy of the drop:
  // A [res (8e4 - peak) + (peak^2 - res^2)/2] / ks.
  EXPECT_NEAR(r.slip_dissipation, (res * (8e4 - peak) + 0.5 * (peak * peak - res * res)) / 1e8, 1e-9);
  // Unload by 1e-4 m: elastic, 1e4 Pa less.
  r = law.evaluate(kin(un, Vec3(-1e-4, 0, 0), A), h);
  EXPECT_NEAR(r.shear_force.x(), -(res - 1e4), res * kRel);
  EXPECT_EQ(r.events, 0);
  // Reload well past: stays at the residual, no second failure event.
  r = law.evaluate(kin(un, Vec3(5e-4, 0, 0), A), h);
  EXPECT_NEAR(r.shear_force.x(), -res, res * kRel);
  EXPECT_EQ(r.events, kSlipping);
  // The tensile strength is residual too (T_r = 0): any opening separates.
  r = law.evaluate(kin(-1e-6, Vec3::Zero(), A), h);
  EXPECT_EQ(r.events, kSeparated);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_EQ(r.shear_force.norm(), 0.0);
}

TEST(LinearCoulomb, TensionCutOffAndTensileFailure) {
  LinearCoulomb::Params p = base();
  p.tensile_strength = 5e4;  // [Pa]
  p.cohesion = 2e4;
  p.residual_cohesion = 0.0;
  p.residual_tensile_strength = 0.0;
  const LinearCoulomb law(p);
  ContactHistory h;
  // u_n = -4e-5 m -> sigma = -4e4 Pa, within T = 5e4 Pa: tension carried, Fn = -4e4 N at A = 1.
  ContactResult r = law.evaluate(kin(-4e-5, Vec3::Zero(), 1.0), h);
  EXPECT_NEAR(r.normal_force, -4e4, 4e4 * kRel);
  EXPECT_EQ(r.events, 0);
  // Under that tension the shear strength is c + sigma tan(phi) = 2e4 - 4e4 tan30 = -3094 < 0 ->
  // clamped at zero: any shear slips, and as the peak is lost this is a shear failure.
  // (Checked on a copy so the tension test continues from the intact state.)
  {
    ContactHistory h2 = h;
    const ContactResult s = law.evaluate(kin(-4e-5, Vec3(1e-6, 0, 0), 1.0), h2);
    EXPECT_EQ(s.shear_force.norm(), 0.0);
    EXPECT_TRUE(s.events & kShearFailure);
  }
  // u_n = -6e-5 m -> sigma = -6e4 < -T: tensile failure, no force, energy at the limit released:
  // 0.5 T^2 / kn = 0.5 * 2.5e9 / 1e9 = 1.25 J.
  r = law.evaluate(kin(-6e-5, Vec3::Zero(), 1.0), h);
  EXPECT_EQ(r.events, kSeparated | kTensileFailure);
  EXPECT_EQ(r.normal_force, 0.0);
  EXPECT_NEAR(r.slip_dissipation, 1.25, 1.25 * kRel);
  // Residual T_r = 0: the same -4e-5 m that carried tension before is now open.
  r = law.evaluate(kin(-4e-5, Vec3::Zero(), 1.0), h);
  EXPECT_EQ(r.events, kSeparated);
  // Closing again: compression as before, but the cohesion is gone: cap = sigma tan 30.
  r = law.evaluate(kin(1e-4, Vec3(1e-2, 0, 0), 1.0), h);
  EXPECT_NEAR(r.normal_force, 1e5, 1e5 * kRel);
  EXPECT_NEAR(r.shear_force.norm(), 1e5 * std::tan(deg2rad(30.0)), 1e-6);
}

TEST(LinearCoulomb, DilationUpToTheLimitAndContractionOnReversal) {
  LinearCoulomb::Params p = base();
  p.shear_stiffness = 1e10;  // elastic range 5.8e-6 m << 1e-4 m step: every step below slips
  p.dilation_angle = deg2rad(10.0);
  p.dilation_limit = 5e-4;
  const LinearCoulomb law(p);
  ContactHistory h;
  const double un = 1e-4, t = std::tan(deg2rad(10.0));
  ContactResult r;
  // Slip 3 steps of 1e-4 m: |u_s| = 3e-4 < limit -> shift = tan(10) * 3e-4 = 5.2898e-5 m and
  // sigma_n = kn (u_n + shift) = 1e9 * (1e-4 + 5.2898e-5) Pa.
  for (int i = 0; i < 3; ++i) {
    r = law.evaluate(kin(un, Vec3(1e-4, 0, 0), 1.0), h);
    EXPECT_TRUE(r.events & kSlipping);
  }
  EXPECT_NEAR(h.normal_shift, t * 3e-4, 1e-18);
  EXPECT_NEAR(r.normal_force, 1e9 * (un + t * 3e-4), 1e-6);
  // 7 more steps to |u_s| = 1e-3 m: dilation stops at the limit, shift = tan(10) * 5e-4.
  for (int i = 0; i < 7; ++i) r = law.evaluate(kin(un, Vec3(1e-4, 0, 0), 1.0), h);
  EXPECT_NEAR(h.normal_shift, t * 5e-4, 1e-18);
  EXPECT_NEAR(r.normal_force, 1e9 * (un + t * 5e-4), 1e-6);
  // The shear strength follows the dilated normal stress (cap from the previous step's sigma_n,
  // which is the same once dilation has stopped).
  EXPECT_NEAR(r.shear_force.norm(), 1e9 * (un + t * 5e-4) * std::tan(deg2rad(30.0)), 1e-6);
  // Reverse by 6e-4 m to |u_s| = 4e-4 m: no change while |u_s| > limit, then contraction by
  // tan(10) * (5e-4 - 4e-4).
  for (int i = 0; i < 6; ++i) r = law.evaluate(kin(un, Vec3(-1e-4, 0, 0), 1.0), h);
  EXPECT_NEAR(h.normal_shift, t * 4e-4, 1e-18);
  EXPECT_NEAR(to_vec(h.shear_displacement).x(), 4e-4, 1e-18);
}

TEST(LinearCoulomb, ShearForceRotatesWithTheContactPlane) {
  const LinearCoulomb law(base());
  ContactHistory h;
  // Shear 5e-4 m along x: tau = -5e4 Pa, elastic (cap 1e5 tan30 = 5.77e4 Pa).
  ContactResult r = law.evaluate(kin(1e-4, Vec3(5e-4, 0, 0), 1.0), h);
  ASSERT_EQ(r.events, 0);
  const double mag = r.shear_force.norm();
  EXPECT_NEAR(mag, 5e4, 5e4 * kRel);
  // The plane turns 30 deg about y: n = (sin30, 0, cos30); the stored force turns with it:
  // -x -> -(cos30, 0, -sin30). Zero shear increment: magnitude must be preserved exactly.
  ContactKinematics k = kin(1e-4, Vec3::Zero(), 1.0);
  k.normal_old = Vec3::UnitZ();
  k.normal = Vec3(std::sin(deg2rad(30.0)), 0.0, std::cos(deg2rad(30.0)));
  r = law.evaluate(k, h);
  EXPECT_NEAR(r.shear_force.norm(), mag, mag * kRel);
  EXPECT_NEAR(r.shear_force.dot(k.normal), 0.0, mag * kRel);
  const Vec3 expect = -mag * Vec3(std::cos(deg2rad(30.0)), 0.0, -std::sin(deg2rad(30.0)));
  EXPECT_NEAR((r.shear_force - expect).norm(), 0.0, mag * 1e-12);
  // A twist of 90 deg about the (new) normal turns the force to n x f.
  ContactKinematics k2 = kin(1e-4, Vec3::Zero(), 1.0);
  k2.normal_old = k2.normal = k.normal;
  k2.twist = deg2rad(90.0);
  r = law.evaluate(k2, h);
  EXPECT_NEAR((r.shear_force - k.normal.cross(expect)).norm(), 0.0, mag * 1e-12);
  // The accumulated shear displacement turned the same way (still 5e-4 m long).
  EXPECT_NEAR(to_vec(h.shear_displacement).norm(), 5e-4, 5e-4 * kRel);
}

TEST(LinearCoulomb, ForceFollowsSubContactArea) {
  const LinearCoulomb law(base());
  ContactHistory h;
  law.evaluate(kin(1e-4, Vec3(1e-4, 0, 0), 1.0), h);  // tau = -1e4 Pa
  // Area doubles: same tractions, twice the forces (1e5 Pa * 2 = 2e5 N, 1e4 Pa * 2 = 2e4 N).
  const ContactResult r = law.evaluate(kin(1e-4, Vec3::Zero(), 2.0), h);
  EXPECT_NEAR(r.normal_force, 2e5, 2e5 * kRel);
  EXPECT_NEAR(r.shear_force.x(), -2e4, 2e4 * kRel);
}

// Trapezoidal work done on the contact along a path of shear increments, and the dissipation sum.
struct PathWork {
  double work = 0.0, dissipated = 0.0, elastic = 0.0;
};
PathWork shear_path(const LinearCoulomb& law, ContactHistory& h, double un, double A, double step, int n) {
  PathWork w;
  double f_prev = -to_vec(h.shear).x() * A;  // force resisting the motion, seen by the loading device
  for (int i = 0; i < n; ++i) {
    const ContactResult r = law.evaluate(kin(un, Vec3(step, 0, 0), A), h);
    const double f = -r.shear_force.x();
    w.work += 0.5 * (f_prev + f) * step;
    w.dissipated += r.slip_dissipation;
    w.elastic = r.elastic_energy;
    f_prev = f;
  }
  return w;
}

TEST(LinearCoulomb, SlipCycleDissipationEqualsLoopArea) {
  const LinearCoulomb law(base());
  ContactHistory h;
  const double un = 1e-4, A = 1.0, ks = 1e8;
  // Fc = sigma tan30 A = 57735.03 N; yield displacement Fc/ks = 5.77e-4 m. Steps of 1e-5 m; the
  // loop corners fall inside a step, where the trapezoid rule misses at most a triangle of
  // (1e-5 m * ks * 1e-5 m)/2 = 5e-3 J per corner: tolerance 4 corners * 5e-3 J = 0.02 J.
  const double Fc = 1e5 * std::tan(deg2rad(30.0)) * A, U = 2e-3;
  const double ds = 1e-5;
  const int n = static_cast<int>(std::lround(U / ds));
  shear_path(law, h, un, A, ds, n);                             // 0 -> U (virgin loading)
  const PathWork back = shear_path(law, h, un, A, -ds, 2 * n);  // U -> -U
  const PathWork fwd = shear_path(law, h, un, A, ds, 2 * n);    // -U -> U: loop closed
  const double loop_area = back.work + fwd.work;
  // Closed form: parallelogram of height 2 Fc and horizontal sides 2U - 2 Fc/ks.
  const double closed_form = 2.0 * Fc * (2.0 * U - 2.0 * Fc / ks);
  EXPECT_NEAR(loop_area, closed_form, 0.02);
  // Friction dissipation over the cycle equals the loop area (same state at both ends).
  EXPECT_NEAR(back.dissipated + fwd.dissipated, loop_area, 0.02);
  EXPECT_NEAR(back.dissipated + fwd.dissipated, closed_form, 1e-6 * closed_form);
}

TEST(LinearCoulomb, ElasticEnergyIsReturnedOnUnloadingWithoutSlip) {
  const LinearCoulomb law(base());
  ContactHistory h;
  const double un = 1e-4, A = 3.0;
  // Shear to 4e-4 m (4e4 Pa < cap 5.77e4 Pa) in 40 steps, then back to 0. For a linear spring the
  // trapezoidal work is exact: W = ks A u^2 / 2 = 1e8 * 3 * 1.6e-7 / 2 = 24 J, up to round-off.
  const PathWork load = shear_path(law, h, un, A, 1e-5, 40);
  EXPECT_NEAR(load.work, 24.0, 24.0 * 1e-10);
  // Elastic energy = normal part 0.5 kn A un^2 = 15 J plus the shear part 24 J.
  EXPECT_NEAR(load.elastic, 15.0 + 24.0, 39.0 * 1e-10);
  EXPECT_EQ(load.dissipated, 0.0);
  const PathWork unload = shear_path(law, h, un, A, -1e-5, 40);
  EXPECT_NEAR(unload.work, -24.0, 24.0 * 1e-10);  // all of it given back
  EXPECT_NEAR(unload.elastic, 15.0, 15.0 * 1e-10);
  EXPECT_EQ(unload.dissipated, 0.0);
}

TEST(LinearCoulomb, EnergyBalanceOverAPathWithFailureDilationAndUnloading) {
  // Work done on the contact = elastic energy stored + dissipation, along a path with peak -> residual
  // failure, slip with dilation up to its limit, reversal with contraction and normal unloading.
  LinearCoulomb::Params p = base();
  p.cohesion = 1e4;
  p.friction_angle = deg2rad(35.0);
  p.residual_friction_angle = deg2rad(30.0);
  p.dilation_angle = deg2rad(5.0);
  p.dilation_limit = 1e-3;
  p.shear_stiffness = 1e9;  // elastic range 8e-5 m: most of the shear path slides
  const LinearCoulomb law(p);
  ContactHistory h;
  const double A = 1.5;
  double un = 0.0, fn_prev = 0.0, work = 0.0, dissipated = 0.0, bound = 0.0, elastic = 0.0;
  Vec3 fs_prev = Vec3::Zero();
  const auto step = [&](double dun, const Vec3& du) {
    un += dun;
    const ContactResult r = law.evaluate(kin(un, du, A), h);
    // Trapezoidal work of the force on B against the relative motion: normal F_n du_n, shear -F_s.du.
    work += 0.5 * (fn_prev + r.normal_force) * dun - 0.5 * (fs_prev + r.shear_force).dot(du);
    // Elastic steps are linear, where the trapezoid is exact. In a step that slips the law's rule
    // evaluates the force somewhere between its values at the ends of the step, and the trapezoid
    // differs from any such rule by at most |dF| |du| / 2: the tolerance.
    if (r.events & kSlipping)
      bound +=
          0.5 * (std::abs(r.normal_force - fn_prev) * std::abs(dun) + (r.shear_force - fs_prev).norm() * du.norm());
    dissipated += r.slip_dissipation;
    EXPECT_GE(r.slip_dissipation, -1e-12);
    elastic = r.elastic_energy;
    fn_prev = r.normal_force;
    fs_prev = r.shear_force;
  };
  for (int i = 0; i < 100; ++i) step(1e-6, Vec3::Zero());      // close to 1e-4 m
  for (int i = 0; i < 2000; ++i) step(0.0, Vec3(1e-6, 0, 0));  // peak, failure, dilation
  EXPECT_TRUE(h.state & kResidual);
  // Slip starts in step 81 (80 steps of k_s A du = 1.5e3 N reach 1.2e5 N < cap 1.5 * 80020.75 N), and
  // every slipping step below the limit dilates: shift = tan(5) * (1e-3 - 8e-5).
  EXPECT_NEAR(h.normal_shift, std::tan(deg2rad(5.0)) * (1e-3 - 8e-5), 1e-12);
  for (int i = 0; i < 1500; ++i) step(0.0, Vec3(-1e-6, 0, 0));  // reverse, contract
  for (int i = 0; i < 500; ++i) step(-5e-8, Vec3(0, 1e-6, 0));  // unload while shearing in y
  EXPECT_GT(dissipated, 10.0);  // plenty of slip: the balance below is not trivially 0 = 0
  // Measured: 518.116 J of work, balance error 2.8e-3 J against a bound of 0.16 J. (Without the
  // dilation term in the dissipation the error would be ~A sigma_n u_shift = 12 J.)
  EXPECT_NEAR(work, elastic + dissipated, bound + 1e-9);
  EXPECT_LT(bound, 1e-3 * dissipated);  // and the tolerance is tight relative to what is measured
}

TEST(LinearCoulomb, StrengthDropAtRestReleasesTheExcessElasticEnergy) {
  const LinearCoulomb law(base());
  ContactHistory h;
  // Slide at sigma = 1e5 Pa: tau = 1e5 tan30 = 57735 Pa (A = 1, ks = 1e8).
  law.evaluate(kin(1e-4, Vec3(1e-3, 0, 0), 1.0), h);
  const double t0 = 1e5 * std::tan(deg2rad(30.0));
  ASSERT_NEAR(to_vec(h.shear).norm(), t0, 1e-6);
  // Halve the normal stress without shear motion: the cap halves, tau drops to t0/2 at fixed
  // displacement, and the elastic shear energy lost is (t0^2 - (t0/2)^2) / (2 ks); no sliding work.
  const ContactResult r = law.evaluate(kin(5e-5, Vec3::Zero(), 1.0), h);
  EXPECT_NEAR(r.shear_force.norm(), t0 / 2, 1e-6);
  EXPECT_NEAR(r.slip_dissipation, 0.75 * t0 * t0 / (2 * 1e8), 1e-12);
}

TEST(LinearCoulomb, InitialStressIsReproduced) {
  const LinearCoulomb law(base());
  ContactHistory h;
  ContactKinematics k = kin(2e-5, Vec3::Zero(), 2.0);
  law.set_initial_stress(k, 3e5, Vec3(1e4, 2e4, 5.0), h);  // the z part is out of plane: dropped
  const ContactResult r = law.evaluate(k, h);
  EXPECT_NEAR(r.normal_force, 6e5, 6e5 * kRel);
  EXPECT_NEAR((r.shear_force - Vec3(2e4, 4e4, 0.0)).norm(), 0.0, 1e-9);
}

TEST(LinearCoulomb, InvalidParametersAreInputErrors) {
  LinearCoulomb::Params p = base();
  p.normal_stiffness = 0.0;
  EXPECT_THROW(LinearCoulomb{p}, InputError);
  p = base();
  p.friction_angle = deg2rad(90.0);
  EXPECT_THROW(LinearCoulomb{p}, InputError);
  p = base();
  p.residual_cohesion = 1.0;  // above the peak cohesion 0
  try {
    LinearCoulomb law(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "residual_cohesion");
  }
  p = base();
  p.shear_stiffness = std::nan("");
  EXPECT_THROW(LinearCoulomb{p}, InputError);
}

}  // namespace
}  // namespace talus::joints
