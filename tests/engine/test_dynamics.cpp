// Rigid-body dynamics of the World without contacts: free fall against the closed form, the mass
// properties of a block, and torque-free rotation of an asymmetric block (energy and angular momentum
// conservation, stable major/minor axes, unstable intermediate axis).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "engine/rotation.hpp"
#include "engine/world.hpp"

using namespace talus;
using namespace talus::engine;

namespace {

BodyDefinition box_body(const Vec3& size, const Vec3& centre, double density = 2600.0) {
  BodyDefinition d;
  d.shape = blocks::Polyhedron::box(centre - 0.5 * size, centre + 0.5 * size);
  d.density = density;
  return d;
}

/// Body-frame angular velocity [rad/s].
Vec3 body_omega(const World& w, BodyId i) { return w.orientation(i).conjugate() * w.angular_velocity(i); }

}  // namespace

TEST(Dynamics, MassPropertiesOfABox) {
  World w(Vec3::Zero());
  const Vec3 s(1.0, 2.0, 3.0);
  const BodyId b = w.add_body(box_body(s, Vec3(5, 6, 7), 2000.0));
  const double m = 2000.0 * 6.0;
  EXPECT_NEAR(w.mass(b), m, 1e-9 * m);
  EXPECT_NEAR((w.position(b) - Vec3(5, 6, 7)).norm(), 0.0, 1e-12);
  // I_xx = m (b^2 + c^2) / 12 etc. for a box with edges a, b, c; in world axes.
  const Mat3 I = w.inertia_world(b);
  EXPECT_NEAR(I(0, 0), m * (4 + 9) / 12.0, 1e-9 * m);
  EXPECT_NEAR(I(1, 1), m * (1 + 9) / 12.0, 1e-9 * m);
  EXPECT_NEAR(I(2, 2), m * (1 + 4) / 12.0, 1e-9 * m);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-9 * m);
  // The local shape is centred: its vertices are the box corners about the centroid.
  for (const Vec3& v : w.local_shape(b).vertices()) EXPECT_NEAR(v.norm(), 0.5 * s.norm(), 1e-12);
}

TEST(Dynamics, FreeFallMatchesClosedForm) {
  // Leapfrog with a half first kick reproduces constant acceleration exactly:
  // x_n = x_0 + v_0 t_n + g t_n^2 / 2. Only round-off separates the two (relative 1e-12 allowed over
  // 1000 steps of summation).
  const Vec3 g(0.3, -0.2, -9.81);
  World w(g);
  BodyDefinition d = box_body(Vec3(1, 1, 1), Vec3(0, 0, 100));
  d.velocity = Vec3(1.0, 2.0, 3.0);
  d.angular_velocity = Vec3(0.5, -0.3, 0.2);  // spin must not disturb the translation
  const BodyId b = w.add_body(d);
  const double dt = 1e-3;
  for (int n = 0; n < 1000; ++n) w.step(dt);
  const double t = w.time();
  EXPECT_NEAR(t, 1.0, 1e-12);
  const Vec3 expected = Vec3(0, 0, 100) + d.velocity * t + 0.5 * g * t * t;
  EXPECT_LT((w.position(b) - expected).norm(), 1e-12 * expected.norm());
  // The velocity lives at the half step t - dt/2.
  const Vec3 v_half = d.velocity + g * (t - 0.5 * dt);
  EXPECT_LT((w.velocity(b) - v_half).norm(), 1e-12 * v_half.norm());
  // Energy: gravity work equals the kinetic energy gained (the ledger's work uses the mean of the two
  // half-step velocities, which makes the identity exact up to round-off).
  const EnergyLedger& e = w.energy();
  EXPECT_LT(std::abs(e.balance_error()), 1e-10);
  EXPECT_NEAR(e.gravity, e.kinetic - e.kinetic_initial, 1e-9 * e.kinetic);
  // Kinetic energy = translation at the half-step velocity + the (torque-free, conserved) rotation.
  const double rotational = 0.5 * w.angular_velocity(b).dot(w.angular_momentum(b));
  EXPECT_NEAR(e.kinetic, 0.5 * w.mass(b) * v_half.squaredNorm() + rotational, 1e-10 * e.kinetic);
}

TEST(Dynamics, FixedBlockMovesWithPrescribedVelocity) {
  World w;
  BodyDefinition d = box_body(Vec3(1, 1, 1), Vec3::Zero());
  d.fixed = true;
  d.velocity = Vec3(0.1, 0, 0);
  d.angular_velocity = Vec3(0, 0, 0.2);
  const BodyId b = w.add_body(d);
  for (int n = 0; n < 500; ++n) w.step(2e-3);
  EXPECT_NEAR(w.position(b).x(), 0.1 * 1.0, 1e-12);
  EXPECT_NEAR(w.position(b).z(), 0.0, 1e-15);  // gravity does not act on a fixed block
  EXPECT_NEAR(w.rotation_angle(b), 0.2, 1e-9);
}

namespace {

struct SpinRun {
  double energy_error = 0.0;        ///< max |T - T0| / T0 over the run
  double momentum_error = 0.0;      ///< max |L - L0| / |L0|
  double min_axis_component = 0.0;  ///< min over time of omega_body[axis] / omega_body0[axis]
};

/// Torque-free spin of a 1 x 2 x 3 m box about principal axis `axis` (0 = largest moment... as sorted by
/// the World: ascending moments) with a small perturbation on the other two axes.
SpinRun spin(int axis, double dt, double duration) {
  World w(Vec3::Zero());
  const BodyId b = w.add_body(box_body(Vec3(1, 2, 3), Vec3::Zero(), 1000.0));
  // Principal moments are ascending; initial body rate: 1 rad/s about `axis`, 1e-3 rad/s about the others.
  Vec3 wb = Vec3::Constant(1e-3);
  wb[axis] = 1.0;
  w.set_angular_velocity(b, w.orientation(b) * wb);
  const Vec3 I = w.principal_inertia(b);
  auto energy = [&] {
    const Vec3 o = body_omega(w, b);
    return 0.5 * (I.array() * o.array() * o.array()).sum();
  };
  const double T0 = energy();
  const Vec3 L0 = w.angular_momentum(b);
  SpinRun r;
  r.min_axis_component = 1.0;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int n = 0; n < steps; ++n) {
    w.step(dt);
    r.energy_error = std::max(r.energy_error, std::abs(energy() - T0) / T0);
    // The conserved quantity is the world angular momentum recomputed from the state: I_world * omega.
    const Vec3 L = w.inertia_world(b) * w.angular_velocity(b);
    r.momentum_error = std::max(r.momentum_error, (L - L0).norm() / L0.norm());
    r.min_axis_component = std::min(r.min_axis_component, body_omega(w, b)[axis] / wb[axis]);
  }
  return r;
}

}  // namespace

TEST(Dynamics, TorqueFreeSpinConservesEnergyAndMomentum) {
  // Intermediate axis: the Dzhanibekov flip. With I = (m/12)(13, 10, 5) for a 1x2x3 box (ascending:
  // 5, 10, 13) the linearised growth rate about the middle axis is
  // lambda = w sqrt((I2 - I1)(I3 - I2) / (I1 I3)) = sqrt(5*3/65) = 0.48 /s, so a 1e-3 perturbation grows
  // to O(1) in ln(1000)/0.48 = 14 s; 60 s contains several flips.
  const SpinRun mid = spin(1, 2e-3, 60.0);
  std::printf("intermediate axis: energy error %.3g, momentum error %.3g, min rate ratio %.4f\n", mid.energy_error,
              mid.momentum_error, mid.min_axis_component);
  // The splitting is symplectic: its energy error is bounded (no drift) and O(dt^2); measured 4.9e-8 at
  // w dt = 2e-3. 1e-6 leaves a factor 20 while failing for any first-order scheme (error ~ w dt = 2e-3)
  // or a drifting one over 30000 steps.
  EXPECT_LT(mid.energy_error, 1e-6);
  // World angular momentum: each sub-rotation conserves it exactly, so only round-off of 30000 steps
  // (measured 4e-15).
  EXPECT_LT(mid.momentum_error, 1e-12);
  // The rate about the intermediate axis reverses (flip): it goes from +1 to nearly -1.
  EXPECT_LT(mid.min_axis_component, -0.9);

  // Smallest and largest moments: stable; the perturbation stays small (rate about the axis stays > 0.99).
  for (int axis : {0, 2}) {
    const SpinRun stable = spin(axis, 2e-3, 60.0);
    EXPECT_LT(stable.energy_error, 1e-6) << "axis " << axis;
    EXPECT_LT(stable.momentum_error, 1e-12) << "axis " << axis;
    EXPECT_GT(stable.min_axis_component, 0.99) << "axis " << axis;
  }
}

TEST(Dynamics, SpinEnergyErrorIsSecondOrder) {
  // Halving dt must divide the energy error by about 4 (second-order splitting); accept 3..5.
  const double e1 = spin(1, 4e-3, 20.0).energy_error;
  const double e2 = spin(1, 2e-3, 20.0).energy_error;
  std::printf("energy error dt=4e-3: %.3g, dt=2e-3: %.3g, ratio %.2f\n", e1, e2, e1 / e2);
  EXPECT_GT(e1 / e2, 3.0);
  EXPECT_LT(e1 / e2, 5.0);
}

TEST(Dynamics, RejectsDegenerateBlocks) {
  World w;
  BodyDefinition flat = box_body(Vec3(1, 1, 0), Vec3::Zero());
  EXPECT_THROW(w.add_body(flat), InputError);
  BodyDefinition bad = box_body(Vec3(1, 1, 1), Vec3::Zero(), -1.0);
  EXPECT_THROW(w.add_body(bad), InputError);
  EXPECT_EQ(w.body_count(), 0);
  EXPECT_THROW(w.step(0.0), NumericalError);
}
