// JointLaw: building laws from [joint] settings, dispatch, point-contact area, plane rotation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

#include "core/error.hpp"
#include "joints/joint_law.hpp"
#include "joints/point_contact.hpp"
#include "kinematics.hpp"

namespace talus::joints {
namespace {

using test::kin;

TEST(JointLaw, BuildsTheSelectedModelWithAnglesInRadians) {
  JointSettings s;
  s.normal_stiffness = 1e9;
  s.shear_stiffness = 1e8;
  s.friction_angle = 35.0;  // deg
  const JointLaw law = make_joint_law(s);
  ASSERT_TRUE(std::holds_alternative<LinearCoulomb>(law));
  ContactHistory h;
  // sigma = 1e9 * 1e-4 = 1e5 Pa; a large shear step slips at 1e5 tan 35 = 70020.75 Pa.
  const ContactResult r = evaluate(law, kin(1e-4, Vec3(1e-2, 0, 0)), h);
  EXPECT_NEAR(r.shear_force.norm(), 1e5 * std::tan(deg2rad(35.0)), 1e-6);
  // The residual friction angle defaults to the peak one: no failure event for a cohesionless joint.
  EXPECT_EQ(r.events, kSlipping);
  s.model = "barton_bandis";
  EXPECT_TRUE(std::holds_alternative<BartonBandis>(make_joint_law(s)));
  s.model = "continuously_yielding";
  EXPECT_TRUE(std::holds_alternative<ContinuouslyYielding>(make_joint_law(s)));
  EXPECT_TRUE(std::holds_alternative<BondedBridge>(make_bridge_law(s)));
  EXPECT_TRUE(std::holds_alternative<ContinuouslyYielding>(std::get<BondedBridge>(make_bridge_law(s)).joint()));
  s.sphere_model = "hertz_mindlin";
  EXPECT_TRUE(std::holds_alternative<HertzMindlin>(make_sphere_law(s)));
  EXPECT_FALSE(uses_area(make_sphere_law(s)));
  EXPECT_TRUE(uses_area(make_bridge_law(s)));
}

TEST(JointLaw, BadSettingsNameTheJointKey) {
  const auto key_of = [](const JointSettings& s) -> std::string {
    try {
      make_bridge_law(s);
    } catch (const InputError& e) {
      return e.key();
    }
    return "";
  };
  JointSettings s;
  s.friction_angle = 95.0;
  EXPECT_EQ(key_of(s), "joint.friction_angle");
  s = JointSettings{};
  s.cohesion = 1e5;
  s.residual_cohesion = 2e5;
  EXPECT_EQ(key_of(s), "joint.residual_cohesion");
  s = JointSettings{};
  s.model = "mohr";
  EXPECT_EQ(key_of(s), "joint.model");
  s = JointSettings{};
  s.bridge_friction_angle = -1.0;
  EXPECT_EQ(key_of(s), "joint.bridge_friction_angle");
  s = JointSettings{};
  s.model = "barton_bandis";
  s.jcs = 0.0;
  EXPECT_EQ(key_of(s), "joint.jcs");
  // The message keeps the explanation once, without the inner key prefix.
  try {
    s.jcs = 0.0;
    make_joint_law(s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "key 'joint.jcs': JCS must be a finite number > 0 [Pa]");
  }
}

TEST(JointLaw, VariantDispatchEqualsTheDirectCall) {
  JointSettings s;
  s.cohesion = 1e4;
  s.dilation_angle = 5.0;
  for (const char* model : {"coulomb", "barton_bandis", "continuously_yielding"}) {
    s.model = model;
    const JointLaw law = make_joint_law(s);
    const RockJointLaw rock = make_rock_joint_law(s);
    ContactHistory h1, h2;
    for (int i = 0; i < 50; ++i) {
      const ContactKinematics k = kin(1e-5 * (1 + 0.01 * i), Vec3(1e-5, 3e-6 * (i % 3), 0), 0.5);
      const ContactResult a = evaluate(law, k, h1);
      const ContactResult b = evaluate(rock, k, h2);
      EXPECT_EQ(a.normal_force, b.normal_force) << model;
      EXPECT_EQ(a.shear_force, b.shear_force) << model;
      EXPECT_EQ(a.slip_dissipation, b.slip_dissipation) << model;
    }
    EXPECT_EQ(std::memcmp(&h1, &h2, sizeof(ContactHistory)), 0) << model;
  }
}

TEST(JointLaw, ReturnDissipationSplitsSlipAndDrop) {
  // Sliding at a constant cap: a = cap + ks du -> cap * du (1e3 Pa * 1e-3 m = 1 J/m^2).
  EXPECT_NEAR(return_dissipation(1e3 + 1e9 * 1e-3, 1e3, 1e3, 1e-3, 1e9), 1.0, 1e-12);
  // A drop at rest (du = 0) from 2e3 to 1e3 Pa: (4e6 - 1e6) / (2 * 1e9) = 1.5e-3 J/m^2.
  EXPECT_NEAR(return_dissipation(2e3, 1e3, 1e3, 0.0, 1e9), 1.5e-3, 1e-15);
  // Failure: elastic to the peak 3e3, drop to 1e3, slide 1e-6 m: 1e3 * 1e-6 + (9e6 - 1e6) / 2e9.
  EXPECT_NEAR(return_dissipation(3e3 + 1e9 * 1e-6, 1e3, 3e3, 5e-6, 1e9), 1e-3 + 4e-3, 1e-15);
}

TEST(JointLaw, InitialStressThroughTheVariant) {
  JointSettings s;
  const JointLaw law = make_joint_law(s);
  ContactHistory h;
  const ContactKinematics k = kin(0.0, Vec3::Zero(), 2.0);
  ASSERT_TRUE(set_initial_stress(law, k, 1e6, Vec3(0, 1e5, 0), h));
  const ContactResult r = evaluate(law, k, h);
  EXPECT_NEAR(r.normal_force, 2e6, 2e6 * 1e-12);
  EXPECT_NEAR(r.shear_force.y(), 2e5, 2e5 * 1e-12);
  EXPECT_FALSE(set_initial_stress(make_sphere_law(s), k, 1e6, Vec3::Zero(), h));
}

TEST(JointLaw, JointStressFromAnInSituStressTensor) {
  // Principal stresses 1, 2, 3 MPa of compression along x, y, z (tension-positive tensor).
  const Mat3 S = Vec3(-1e6, -2e6, -3e6).asDiagonal();
  // Horizontal plane: sigma_n = 3 MPa, no shear.
  JointStress js = joint_stress_from_tensor(S, Vec3::UnitZ());
  EXPECT_NEAR(js.sigma_n, 3e6, 1e-6);
  EXPECT_NEAR(js.tau.norm(), 0.0, 1e-6);
  // Plane at 45 deg between x and z: Mohr's circle of sigma_1 = 3, sigma_3 = 1 MPa gives
  // sigma_n = (3 + 1)/2 = 2 MPa and |tau| = (3 - 1)/2 = 1 MPa; the traction on B = -S n has shear part
  // -(S n - (n.S n) n) = (-1, 0, 1) MPa / sqrt(2).
  const Vec3 n = Vec3(1, 0, 1).normalized();
  js = joint_stress_from_tensor(S, n);
  EXPECT_NEAR(js.sigma_n, 2e6, 1e-6);
  EXPECT_NEAR((js.tau - Vec3(-1e6, 0, 1e6) / std::sqrt(2.0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR(js.tau.dot(n), 0.0, 1e-6);
}

TEST(PointContact, EquivalentAreaFromTheSmallerBlock) {
  // V = 8 m^3 and 1 m^3: A_c = 4 and 1 m^2; f = 0.1 -> 0.1 m^2.
  EXPECT_NEAR(point_contact_area(8.0, 1.0, 0.1), 0.1, 1e-15);
  // A wall given as volume 0 (or infinity) is ignored: 0.1 * 8^(2/3) = 0.4 m^2.
  EXPECT_NEAR(point_contact_area(0.0, 8.0, 0.1), 0.4, 1e-15);
  EXPECT_NEAR(point_contact_area(8.0, std::numeric_limits<double>::infinity(), 0.1), 0.4, 1e-15);
  EXPECT_THROW(point_contact_area(1.0, 1.0, 0.0), InputError);
  EXPECT_THROW(point_contact_area(0.0, -1.0, 0.1), InputError);
  // A corner of a 1 m^3, 2600 kg block resting on a face: kn = 1e10 Pa/m -> k = 1e9 N/m and the
  // penetration at rest is m g / k = 2600 * 9.81 / 1e9 = 2.55e-5 m.
  const LinearCoulomb law{coulomb_params(JointSettings{})};
  ContactHistory h;
  const double A = point_contact_area(1.0, 0.0, 0.1);
  const ContactResult r = law.evaluate(kin(2600 * 9.81 / 1e9, Vec3::Zero(), A), h);
  EXPECT_NEAR(r.normal_force, 2600 * 9.81, 1e-8);
}

TEST(PlaneRotation, RotationPreservesLengthAndHandlesAFlippedNormal) {
  const Vec3 v(3.0, 4.0, 0.0);
  // 90 deg turn of the plane about x: z -> -y; v = (3,4,0) -> (3,0,4).
  const Vec3 r = rotate_with_plane(v, Vec3::UnitZ(), -Vec3::UnitY(), 0.0);
  EXPECT_NEAR((r - Vec3(3.0, 0.0, 4.0)).norm(), 0.0, 1e-14);
  // Flipped normal: no unique rotation; the in-plane vector is kept (projected, same length).
  const Vec3 f = rotate_with_plane(v, Vec3::UnitZ(), -Vec3::UnitZ(), 0.0);
  EXPECT_NEAR((f - v).norm(), 0.0, 1e-14);
  // Twist only: 180 deg about z reverses the vector.
  EXPECT_NEAR((rotate_with_plane(v, Vec3::UnitZ(), Vec3::UnitZ(), kPi) + v).norm(), 0.0, 1e-14);
  static_assert(std::is_trivially_copyable_v<ContactHistory>);
}

TEST(PlaneRotation, SmallTwistsMatchTheTrigonometricRotation) {
  // Below 1e-3 rad the twist uses Taylor polynomials of cos and sin: the result must equal the exact
  // rotation (cos t) v + (sin t) n x v to round-off (4 ulp of |v|), on both sides of the switch.
  const Vec3 v(3.0, 4.0, 0.0), n = Vec3::UnitZ();
  for (double t : {1e-12, -3e-7, 2.5e-5, -4e-4, 9.99e-4, 1.001e-3, -2e-3}) {
    const Vec3 exact = std::cos(t) * v + std::sin(t) * n.cross(v);
    EXPECT_LE((rotate_with_plane(v, n, n, t) - exact).norm(), 4 * std::numeric_limits<double>::epsilon() * v.norm())
        << t;
  }
}

}  // namespace
}  // namespace talus::joints
