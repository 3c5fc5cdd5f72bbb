// Damping kinds of the equation of motion (engine/world.cpp): the combined damping force of one step by
// hand, a free fall and a slide that combined damping leaves at their closed forms (local damping does
// not), and the static column relaxed with combined damping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

/// A free 1 m cube (2600 kg) with no contacts and no gravity.
World free_cube(const Vec3& velocity, const Vec3& omega) {
  World w(Vec3::Zero());
  BodyDefinition d;
  d.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
  d.density = 2600.0;
  d.velocity = velocity;
  d.angular_velocity = omega;
  w.add_body(d);
  return w;
}

}  // namespace

TEST(CombinedDamping, OneStepForceByHand) {
  // F = (3, -4, 5) N, v = (1, 1, -1) m/s, alpha = 0.5. Combined: F_d = -alpha |F| (sign v - sign F) / 2
  //   x: sign v = sign F            -> 0
  //   y: sign v = +1, sign F = -1   -> -0.5 * 4 * 2 / 2 = -2   (adds to the decelerating force)
  //   z: sign v = -1, sign F = +1   -> +0.5 * 5 * 2 / 2 = +2.5
  // Local: F_d = -alpha |F| sign v = (-1.5, -2, +2.5). The first kick is a half step: v += (dt/2)(F+F_d)/m.
  // Torque the same way: T = (-2, 6, 1) N m, omega = (0.1, 0.1, 0.1) rad/s: combined T_d = (-1, 0, 0).
  const Vec3 F(3, -4, 5), v(1, 1, -1), T(-2, 6, 1), w0(0.1, 0.1, 0.1);
  const double dt = 1e-3, alpha = 0.5;
  for (const DampingKind kind : {DampingKind::Combined, DampingKind::Local}) {
    World w = free_cube(v, w0);
    w.set_applied_force(0, F);
    w.set_applied_torque(0, T);
    w.set_damping(kind, alpha);
    const double m = w.mass(0);
    const Vec3 L0 = w.angular_momentum(0);
    w.step(dt);
    const Vec3 Fd = kind == DampingKind::Combined ? Vec3(0, -2, 2.5) : Vec3(-1.5, -2, 2.5);
    const Vec3 Td = kind == DampingKind::Combined ? Vec3(-1, 0, 0) : Vec3(-1, -3, -0.5);
    const Vec3 v_expected = v + 0.5 * dt * (F + Fd) / m;
    const Vec3 L_expected = L0 + 0.5 * dt * (T + Td);
    // Round-off only: the update is one multiply-add per component.
    EXPECT_LT((w.velocity(0) - v_expected).norm(), 1e-14) << int(kind);
    EXPECT_LT((w.angular_momentum(0) - L_expected).norm(), 1e-14) << int(kind);
    // Damping only removes energy.
    EXPECT_GT(w.energy().damping, 0.0);
  }
}

TEST(CombinedDamping, FreeFallIsUndampedLocalDampingSlowsIt) {
  // A free fall for 1 s: force and velocity have the same sign throughout, so combined damping is zero and
  // the leapfrog scheme (half first kick) reproduces z = -g t^2 / 2 exactly, up to round-off. Local
  // damping alpha = 0.8 opposes the motion with 0.8 m g: the block falls with (1 - alpha) g, except in
  // the first half kick (v = 0, no damping), which adds -alpha g dt t / 2 (3.9 mm) to the closed form.
  const double g = 9.81, t = 1.0, alpha = 0.8;
  for (const DampingKind kind : {DampingKind::Combined, DampingKind::Local}) {
    World w(Vec3(0, 0, -g));
    BodyDefinition d;
    d.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
    w.add_body(d);
    MechanicsSettings m = dynamic_run(t);
    m.damping = kind;
    m.local_damping = alpha;
    m.dt = 1e-3;
    const RunReport rep = run(w, m);
    ASSERT_TRUE(rep.time_reached);
    const double expected =
        kind == DampingKind::Combined ? -0.5 * g * t * t : -0.5 * (1 - alpha) * g * t * t - 0.5 * alpha * g * m.dt * t;
    std::printf("free fall, %s damping: %.9f m, closed form %.9f m\n",
                kind == DampingKind::Combined ? "combined" : "local", w.displacement(0).z(), expected);
    EXPECT_NEAR(w.displacement(0).z(), expected, 1e-9 * std::abs(expected));
  }
}

TEST(CombinedDamping, SlideKeepsTheClosedFormAcceleration) {
  // The sliding block of InclinedPlane.SlidesWithTheClosedFormAcceleration (psi = 30, phi = 20 deg:
  // a = g (sin psi - cos psi tan phi), 0.9067 m in 1 s) with damping alpha = 0.8. Along the slope the
  // unbalanced force and the velocity keep one sign, so combined damping leaves the slide within the
  // same 0.5 % of the closed form; it acts only on the normal and rocking vibrations. Local damping
  // opposes the slide with 0.8 |F|: the block slides 0.2 x as far (bound: less than 30 % of the closed form).
  const double psi = 30.0, phi = 20.0;
  const double a = 9.81 * (std::sin(deg2rad(psi)) - std::cos(deg2rad(psi)) * std::tan(deg2rad(phi)));
  for (const DampingKind kind : {DampingKind::Combined, DampingKind::Local}) {
    SlopeScene s = slope_scene(psi, phi, 1.0, 1.0);
    MechanicsSettings m = dynamic_run(1.0);
    m.damping = kind;
    m.local_damping = 0.8;
    const RunReport rep = run(s.world, m);
    ASSERT_TRUE(rep.time_reached);
    const double t = s.world.time();
    const double expected = 0.5 * a * t * t;
    const double got = s.world.displacement(s.block).dot(s.down_slope);
    std::printf("slide, %s damping: %.6f m, closed form %.6f m\n", kind == DampingKind::Combined ? "combined" : "local",
                got, expected);
    if (kind == DampingKind::Combined) EXPECT_NEAR(got, expected, 0.005 * expected);
    else EXPECT_LT(got, 0.3 * expected);
  }
}

TEST(CombinedDamping, RelaxesTheColumnToTheWeightAbove) {
  // Column.JointStressIsTheWeightAboveAndClosureIsSigmaOverKn with combined damping: the same joint
  // stresses (number of blocks above) x rho g a within the same 0.1 %.
  const double kn = 1e9, rho = 2600.0, g = 9.81;
  ColumnScene col = column_scene(kn, rho, g);
  World& w = col.world;
  ContactModel* c = col.contacts;
  MechanicsSettings m;
  m.damping = DampingKind::Combined;
  m.ratio_max = 1e-7;
  m.ratio_mean = 1e-8;
  const RunReport rep = run(w, m);
  ASSERT_TRUE(rep.converged) << rep.stop_reason;
  std::printf("column (combined damping) relaxed in %lld steps\n", static_cast<long long>(rep.steps));
  const SubContactArrays& sc = c->sub_contacts();
  for (int joint = 0; joint < 3; ++joint) {
    double force = 0.0, area = 0.0;
    for (std::size_t s = 0; s < sc.size(); ++s)
      if (sc.a[s] == joint && sc.b[s] == joint + 1) force += sc.normal_force[s], area += sc.area[s];
    const double sigma_expected = (3 - joint) * rho * g * 1.0;
    ASSERT_NEAR(area, 1.0, 1e-9) << "joint " << joint;
    EXPECT_NEAR(force / area, sigma_expected, 1e-3 * sigma_expected) << "joint " << joint;
  }
}
