// Quasi-static answers near the limit (docs/engine.md, "Quasi-static answers near the limit"): a block on
// an incline whose factor of safety FS = tan(phi) / tan(psi) is just above 1 must end near its elastic
// position when relaxed, and one just below 1 must still fail. Gravity switched on at once drives the
// block into the friction limit at speed during the transient; the elastic-first initialisation (the
// default of a relaxation) and the gravity ramp avoid that.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "core/error.hpp"

#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

constexpr double kPsi = 40.0;  // [deg]

/// Friction angle giving the block on the incline the factor of safety `fs` [deg].
double phi_for(double fs) { return rad2deg(std::atan(fs * std::tan(deg2rad(kPsi)))); }

struct Relaxed {
  double displacement = 0.0;  ///< of the block's centroid [m]
  double down_slope_speed = 0.0;
  RunReport report;
};

/// A 1 m cube on the incline (starting exactly touching: no pre-load, as blocks cut from one volume),
/// relaxed with `damping` (alpha 0.8) and `init`, at most `max_steps` steps.
Relaxed relax(double phi, DampingKind damping, Initialisation init, std::int64_t max_steps = 200000) {
  SlopeScene s = slope_scene(kPsi, phi, 1.0, 1.0, 0.0, 1e9, 1e9, 2600.0, false);
  MechanicsSettings m;
  m.damping = damping;
  m.initialisation = init;
  m.max_steps = max_steps;
  Relaxed r;
  r.report = run(s.world, m);
  r.displacement = s.world.displacement(s.block).norm();
  r.down_slope_speed = s.world.velocity(s.block).dot(s.down_slope);
  return r;
}

/// Elastic displacement of the same block: the same relaxation with a friction the block cannot reach.
double elastic_displacement(DampingKind damping) {
  return relax(89.0, damping, Initialisation::ElasticFirst).displacement;
}

}  // namespace

// FS 1.001 to 1.05 with the default initialisation (elastic first) and the default local damping: the block
// ends within 1.5 x its elastic displacement (measured 1.10-1.47). With combined damping, which leaves
// steady motion undamped, FS 1.003 to 1.05 end within 4 x (measured 1.16-2.96); at FS 1.001 the rocking
// that the corner sub-contacts' local slip excites ratchets the block down the slope (docs/engine.md,
// "Quasi-static answers near the limit"). With gravity at once the same block slides 14-33 times its elastic
// displacement at FS 1.003 (local) and away with combined damping.
TEST(QuasiStatic, BlockJustAboveTheLimitEndsAtItsElasticPosition) {
  struct Case {
    DampingKind damping;
    double bound;
    std::vector<double> fs;
  };
  for (const Case& c : {Case{DampingKind::Local, 1.5, {1.001, 1.003, 1.01, 1.05}},
                        Case{DampingKind::Combined, 4.0, {1.003, 1.01, 1.05}}}) {
    const double u_el = elastic_displacement(c.damping);
    ASSERT_GT(u_el, 1e-6);
    for (double fs : c.fs) {
      const Relaxed r = relax(phi_for(fs), c.damping, Initialisation::ElasticFirst);
      std::printf("%s FS %.3f: %.3g m = %.2f x elastic (%lld steps, elastic phase %lld)\n",
                  c.damping == DampingKind::Local ? "local   " : "combined", fs, r.displacement, r.displacement / u_el,
                  static_cast<long long>(r.report.steps), static_cast<long long>(r.report.elastic_steps));
      EXPECT_TRUE(r.report.converged) << "FS " << fs;
      EXPECT_TRUE(r.report.elastic_converged);
      EXPECT_LE(r.displacement, c.bound * u_el) << "FS " << fs;
    }
  }
}

// The same blocks relaxed as before (initialisation "none"): gravity at once sends the block into the
// friction limit during the transient. This is the behaviour the default replaces (the test documents it).
TEST(QuasiStatic, GravityAtOnceSlidesFarBeyondTheElasticPosition) {
  const double u_el = elastic_displacement(DampingKind::Local);
  const Relaxed r = relax(phi_for(1.003), DampingKind::Local, Initialisation::None);
  std::printf("none, FS 1.003: %.3g m = %.1f x elastic\n", r.displacement, r.displacement / u_el);
  EXPECT_GT(r.displacement, 5.0 * u_el);
}

// FS 0.95 to 0.999 still fail with either initialisation: the relaxation cannot reach equilibrium (the
// unbalanced force W sin psi (1 - FS) stays), it stops at the step limit with the block still moving
// down the slope, and the unbalanced-force ratio stays far above the limit.
TEST(QuasiStatic, BlockJustBelowTheLimitStillFails) {
  for (const Initialisation init : {Initialisation::ElasticFirst, Initialisation::GravityRamp})
    for (double fs : {0.95, 0.99, 0.999}) {
      const Relaxed r = relax(phi_for(fs), DampingKind::Local, init, 20000);
      EXPECT_FALSE(r.report.converged) << "FS " << fs;
      EXPECT_EQ(r.report.stop_reason, "step limit");
      EXPECT_GT(r.down_slope_speed, 0.0) << "FS " << fs;
      EXPECT_GT(r.report.ratio_max, 10.0 * MechanicsSettings{}.ratio_max) << "FS " << fs;
    }
}

// The gravity ramp (2,000 steps) on a block starting exactly touching: FS 1.01 and 1.05 end within 1.5 x
// the elastic displacement with local damping (measured 1.04-1.06); the run judges convergence only once
// the loads are at full value.
TEST(QuasiStatic, GravityRampKeepsTheBlockNearItsElasticPosition) {
  const double u_el = elastic_displacement(DampingKind::Local);
  for (double fs : {1.01, 1.05}) {
    const Relaxed r = relax(phi_for(fs), DampingKind::Local, Initialisation::GravityRamp);
    std::printf("ramp FS %.2f: %.2f x elastic, %lld steps\n", fs, r.displacement / u_el,
                static_cast<long long>(r.report.steps));
    EXPECT_TRUE(r.report.converged);
    EXPECT_GE(r.report.steps, MechanicsSettings{}.ramp_steps);
    EXPECT_LE(r.displacement, 1.5 * u_el) << "FS " << fs;
  }
}

// The elastic phase ends at equilibrium and the joints get their strength back: a relaxation that stops
// inside the elastic phase (step limit) leaves the contact model with its own laws, and the report says
// the phase did not end.
TEST(QuasiStatic, ElasticPhaseIsReportedAndTheLawsRestored) {
  SlopeScene s = slope_scene(kPsi, phi_for(0.9), 1.0, 1.0, 0.0, 1e9, 1e9, 2600.0, false);
  MechanicsSettings m;
  m.max_steps = 50;  // inside the elastic phase
  const RunReport early = run(s.world, m);
  EXPECT_EQ(early.initialisation, Initialisation::ElasticFirst);
  EXPECT_EQ(early.elastic_steps, -1);
  EXPECT_NEAR(s.contacts->settings().joint.cohesion, 0.0, 0.0);
  EXPECT_NEAR(s.contacts->settings().joint.friction_angle, phi_for(0.9), 1e-12);
  // A joint model other than Coulomb cannot be made elastic by its parameters: named error.
  ContactModelSettings bb = s.contacts->settings();
  bb.joint.model = "barton_bandis";
  try {
    (void)elastic_phase_settings(bb);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "mechanics.initialisation");
  }
}
