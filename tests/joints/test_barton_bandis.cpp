// Barton-Bandis joint: closure hyperbola, JRC-JCS strength and the shear path, against hand values.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "joints/barton_bandis.hpp"
#include "kinematics.hpp"

namespace talus::joints {
namespace {

constexpr double kRel = 1e-12;  // closed forms a few operations deep: round-off only

using test::kin;

BartonBandis::Params base() {
  BartonBandis::Params p;
  p.initial_normal_stiffness = 1e10;  // K_ni [Pa/m]
  p.max_closure = 1e-3;               // V_m [m]
  p.shear_stiffness = 1e9;            // [Pa/m]
  p.jrc = 10.0;
  p.jcs = 100e6;  // [Pa]
  p.residual_friction_angle = deg2rad(30.0);
  p.max_friction_angle = deg2rad(70.0);
  p.residual_jrc = 10.0;
  return p;
}

TEST(BartonBandis, ClosureCurveMatchesTheHyperbola) {
  const BartonBandis law(base());
  // sigma = K_ni dv / (1 - dv/V_m):
  //   dv = 1e-4: 1e10 * 1e-4 / 0.9 = 1.1111e6 Pa;  dv = 5e-4: 1e6 / 0.5 = 1e7 Pa;
  //   dv = 9e-4: 9e6 / 0.1 = 9e7 Pa;              dv = 0.98 V_m: 9.8e6 / 0.02 = 4.9e8 Pa.
  const double dv[] = {1e-4, 5e-4, 9e-4, 9.8e-4};
  const double sigma[] = {1e6 / 0.9, 1e7, 9e7, 4.9e8};
  for (int i = 0; i < 4; ++i) {
    ContactHistory h;
    const ContactResult r = law.evaluate(kin(dv[i], Vec3::Zero(), 2.0), h);
    EXPECT_NEAR(r.normal_force, 2.0 * sigma[i], 2.0 * sigma[i] * 1e-11) << "dv = " << dv[i];
    EXPECT_NEAR(law.closure(sigma[i]), dv[i], dv[i] * 1e-12);  // the inverse
  }
  // Initial slope K_ni: secant at dv = 1e-9 m is K_ni / (1 - 1e-6), i.e. K_ni within 1e-6.
  EXPECT_NEAR(law.normal_stress(1e-9) / 1e-9, 1e10, 1e10 * 1.01e-6);
  // Tangent K_ni / (1 - x)^2: at x = 0.5 four times K_ni; at x = 0.9, 100 K_ni.
  EXPECT_NEAR(law.normal_tangent(5e-4), 4e10, 4e10 * kRel);
  EXPECT_NEAR(law.normal_tangent(9e-4), 1e12, 1e12 * 1e-11);
}

TEST(BartonBandis, AsymptoteAtMaximumClosureIsContinuedByTheTangent) {
  const BartonBandis law(base());
  // Towards V_m the stress grows like 1/(1 - x): sigma (1 - x) = K_ni dv stays finite.
  for (double x : {0.9, 0.95, 0.98, 0.99}) {
    const double s = law.normal_stress(x * 1e-3);
    EXPECT_NEAR(s * (1.0 - x), 1e10 * x * 1e-3, 1e7 * x * 1e-9) << "x = " << x;
  }
  // Beyond x_c = 0.99 the tangent continues: sigma_c = 1e10 * 9.9e-4 / 0.01 = 9.9e8 Pa,
  // k_c = 1e10 / 1e-4 = 1e14 Pa/m. At dv = 0.995 V_m: 9.9e8 + 1e14 * 5e-6 = 1.49e9 Pa; and at
  // dv = 2 V_m (the hyperbola has no value there) 9.9e8 + 1e14 * 1.01e-3 = 1.0199e11 Pa: finite.
  EXPECT_NEAR(law.normal_stress(9.95e-4), 1.49e9, 1.49e9 * 1e-9);
  EXPECT_NEAR(law.normal_stress(2e-3), 1.0199e11, 1.0199e11 * 1e-9);
  EXPECT_NEAR(law.normal_tangent(2e-3), 1e14, 1e14 * 1e-9);
  EXPECT_NEAR(law.closure(1.49e9), 9.95e-4, 1e-15);
}

TEST(BartonBandis, NormalEnergyIsTheIntegralOfTheCurve) {
  const BartonBandis law(base());
  // Simpson's rule with 20000 intervals on [0, dv]; its error (h^4 f''''/180) is < 1e-9 relative here.
  for (double dv : {2e-4, 8e-4, 9.95e-4}) {
    const int n = 20000;
    const double hstep = dv / n;
    double sum = law.normal_stress(0.0) + law.normal_stress(dv);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * law.normal_stress(i * hstep);
    const double simpson = sum * hstep / 3.0;
    EXPECT_NEAR(law.normal_energy(dv), simpson, simpson * 1e-8) << "dv = " << dv;
  }
}

TEST(BartonBandis, NormalUnloadingRetracesTheCurve) {
  const BartonBandis law(base());
  ContactHistory h;
  const ContactResult up = law.evaluate(kin(5e-4, Vec3::Zero()), h);
  law.evaluate(kin(8e-4, Vec3::Zero()), h);
  const ContactResult down = law.evaluate(kin(5e-4, Vec3::Zero()), h);
  EXPECT_EQ(up.normal_force, down.normal_force);
  EXPECT_EQ(up.elastic_energy, down.elastic_energy);
  // Opening: no tensile strength.
  const ContactResult open = law.evaluate(kin(-1e-6, Vec3::Zero()), h);
  EXPECT_EQ(open.events, kSeparated);
  EXPECT_EQ(open.normal_force, 0.0);
}

TEST(BartonBandis, JrcJcsPeakStrength) {
  const BartonBandis law(base());
  // sigma = 1 MPa: phi_r + JRC log10(JCS/sigma) = 30 + 10 log10(100) = 50 deg -> tau = 1e6 tan 50.
  EXPECT_NEAR(law.shear_strength(1e6, 10.0), 1e6 * std::tan(deg2rad(50.0)), 1e-6);
  // sigma = 10 kPa: 30 + 10 * 4 = 70 deg, exactly the cap.
  EXPECT_NEAR(law.shear_strength(1e4, 10.0), 1e4 * std::tan(deg2rad(70.0)), 1e-8);
  // sigma = 1 kPa: 30 + 10 * 5 = 80 deg -> capped at 70 deg.
  EXPECT_NEAR(law.shear_strength(1e3, 10.0), 1e3 * std::tan(deg2rad(70.0)), 1e-9);
  // sigma = 200 MPa > JCS: the log term would be negative; clamped to 0 -> phi_r.
  EXPECT_NEAR(law.shear_strength(2e8, 10.0), 2e8 * std::tan(deg2rad(30.0)), 1e-4);
  // JRC = 5 at 1 MPa: 30 + 5 * 2 = 40 deg.
  EXPECT_NEAR(law.shear_strength(1e6, 5.0), 1e6 * std::tan(deg2rad(40.0)), 1e-6);
}

TEST(BartonBandis, ShearPathLoadsToPeakThenResidual) {
  BartonBandis::Params p = base();
  p.residual_jrc = 5.0;
  const BartonBandis law(p);
  ContactHistory h;
  const double dv = law.closure(1e6);                 // sigma_n = 1 MPa
  const double peak = 1e6 * std::tan(deg2rad(50.0));  // 1.19175e6 Pa
  const double res = 1e6 * std::tan(deg2rad(40.0));   // 8.39100e5 Pa
  // Steps of 1e-4 m at k_s = 1e9 Pa/m add 1e5 Pa: 11 elastic steps (1.1e6 < peak).
  ContactResult r;
  for (int i = 1; i <= 11; ++i) {
    r = law.evaluate(kin(dv, Vec3(1e-4, 0, 0)), h);
    ASSERT_EQ(r.events, 0) << "step " << i;
    EXPECT_NEAR(r.shear_force.x(), -1e5 * i, 1e5 * i * kRel);
  }
  EXPECT_NEAR(r.normal_force, 1e6, 1e6 * 1e-12);
  // Step 12: trial 1.2e6 > peak -> failure, drop to the residual (JRC 10 -> 5).
  r = law.evaluate(kin(dv, Vec3(1e-4, 0, 0)), h);
  EXPECT_EQ(r.events, kSlipping | kShearFailure);
  EXPECT_NEAR(r.shear_force.x(), -res, res * 1e-12);
  EXPECT_NEAR(r.slip_dissipation, (res * (1.2e6 - peak) + 0.5 * (peak * peak - res * res)) / 1e9, 1e-9);
  // Unload 2e-4 m: elastic, 2e5 Pa less. Reload past: residual again, no new failure.
  r = law.evaluate(kin(dv, Vec3(-2e-4, 0, 0)), h);
  EXPECT_NEAR(r.shear_force.x(), -(res - 2e5), res * 1e-12);
  EXPECT_EQ(r.events, 0);
  r = law.evaluate(kin(dv, Vec3(1e-3, 0, 0)), h);
  EXPECT_EQ(r.events, kSlipping);
  EXPECT_NEAR(r.shear_force.x(), -res, res * 1e-12);
}

TEST(BartonBandis, EnergyBalanceOverClosureSlipAndOpening) {
  // Work done on the contact = elastic energy + dissipation along: closure to 0.9 V_m, shear through
  // the peak into residual sliding, shear reversal, unloading back to a small closure.
  BartonBandis::Params p = base();
  p.residual_jrc = 6.0;
  const BartonBandis law(p);
  ContactHistory h;
  const double A = 2.0;
  double un = 0.0, fn_prev = 0.0, work = 0.0, dissipated = 0.0, bound = 0.0, elastic = 0.0;
  Vec3 fs_prev = Vec3::Zero();
  const auto step = [&](double dun, const Vec3& du) {
    un += dun;
    const ContactResult r = law.evaluate(kin(un, du, A), h);
    work += 0.5 * (fn_prev + r.normal_force) * dun - 0.5 * (fs_prev + r.shear_force).dot(du);
    // Trapezoid vs the exact integral of a monotone force over a step: at most |dF| |du| / 2
    // (normal steps: the curve is monotone; shear: only slipping steps are nonlinear).
    bound += 0.5 * std::abs(r.normal_force - fn_prev) * std::abs(dun);
    if (r.events & kSlipping) bound += 0.5 * (r.shear_force - fs_prev).norm() * du.norm();
    dissipated += r.slip_dissipation;
    elastic = r.elastic_energy;
    fn_prev = r.normal_force;
    fs_prev = r.shear_force;
  };
  // Closure to dv = 5e-4 m (sigma = 1e7 Pa, peak angle 40 deg: tau_p = 8.39e6 Pa, reached after
  // 8.4e-3 m of shear at k_s = 1e9 Pa/m), then 2e-2 m of shear each way.
  for (int i = 0; i < 5000; ++i) step(1e-7, Vec3::Zero());
  for (int i = 0; i < 2000; ++i) step(0.0, Vec3(1e-5, 0, 0));  // peak, failure, residual slip
  EXPECT_TRUE(h.state & kPeakReached);
  for (int i = 0; i < 2000; ++i) step(0.0, Vec3(-1e-5, 0, 0));  // reverse: slip the other way
  for (int i = 0; i < 4000; ++i) step(-1e-7, Vec3::Zero());     // unload to dv = 1e-4 m
  EXPECT_GT(dissipated, 1e5);
  EXPECT_LT(bound, 1e-3 * (elastic + dissipated));
  // Measured: 3.18685e5 J of work, balance error 9 J (3e-5), almost all from the failure step where
  // the strength drops by 1.1e6 Pa inside one 1e-5 m step (|dF| |du| / 2 = 11 J); bound 13 J.
  EXPECT_NEAR(work, elastic + dissipated, bound);
}

TEST(BartonBandis, PeakShearDisplacementOfBartonAndBandis) {
  // delta_peak = (L/500) (JRC/L)^0.33: L = 1, JRC = 1 -> 1/500 = 2e-3 m; L = 10, JRC = 10 -> 2e-2 m;
  // L = 1, JRC = 8: 8^0.33 = 2^0.99 -> 2e-3 * 2^0.99.
  EXPECT_NEAR(barton_peak_shear_displacement(1.0, 1.0), 2e-3, 1e-15);
  EXPECT_NEAR(barton_peak_shear_displacement(10.0, 10.0), 2e-2, 1e-15);
  EXPECT_NEAR(barton_peak_shear_displacement(1.0, 8.0), 2e-3 * std::pow(2.0, 0.99), 1e-15);
  EXPECT_THROW(barton_peak_shear_displacement(0.0, 5.0), InputError);
}

TEST(BartonBandis, InitialStressAndInvalidParameters) {
  const BartonBandis law(base());
  ContactHistory h;
  const ContactKinematics k = kin(1e-5, Vec3::Zero(), 3.0);
  law.set_initial_stress(k, 2e7, Vec3(1e6, 0, 0), h);
  const ContactResult r = law.evaluate(k, h);
  EXPECT_NEAR(r.normal_force, 6e7, 6e7 * 1e-12);
  EXPECT_NEAR(r.shear_force.x(), 3e6, 3e6 * 1e-12);
  BartonBandis::Params p = base();
  p.max_closure = 0.0;
  EXPECT_THROW(BartonBandis{p}, InputError);
  p = base();
  p.jrc = 25.0;
  EXPECT_THROW(BartonBandis{p}, InputError);
  p = base();
  p.residual_jrc = 12.0;
  EXPECT_THROW(BartonBandis{p}, InputError);
}

}  // namespace
}  // namespace talus::joints
