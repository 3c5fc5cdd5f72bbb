// Key-block figures as engineers read them, against closed forms derived here or published: the FS of
// supported blocks with passive and active bolts (Unwedge's convention), Hoek & Bray's saturated wedge
// (their short solution), Hoek & Bray's wedge inputs H1 and L, and the toppling check (b/h against tan psi,
// and the four regions of the sliding/toppling chart). Tolerance 1e-9 relative: exact expressions on both
// sides (see test_block_theory.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/orientation.hpp"
#include "keyblock/block_theory.hpp"
#include "keyblock/maximum_blocks.hpp"
#include "support/keyblock_planes.hpp"

using namespace talus;
using namespace talus::keyblock;

using namespace talus::keyblock::testing;

namespace {

/// The faces of `p` as a key-block BlockFace list: a face is a joint face on plane 0 when `joint(outward)`, else free.
template <class Joint>
std::vector<BlockFace> block_faces(const blocks::Polyhedron& p, Joint joint) {
  std::vector<BlockFace> faces;
  for (std::size_t f = 0; f < p.faces().size(); ++f) {
    BlockFace bf;
    for (int i : p.faces()[f].loop) bf.polygon.push_back(p.vertices()[i]);
    bf.outward = p.faces()[f].plane.normal;
    bf.role = joint(bf.outward) ? FaceRole::Joint : FaceRole::Free;
    bf.plane = bf.role == FaceRole::Joint ? 0 : -1;
    faces.push_back(bf);
  }
  return faces;
}

/// Hoek & Bray's planar slide of unit width: 70-degree face, 35-degree base (both dipping to 090), 10 m.
struct PlanarSlide {
  JointPlane p[1] = {plane(35.0, 90.0, 40.0)};
  SlopeGeometry g;
  Loads loads;
  double W = 0.0;
  PlanarSlide() {
    g.face_dip = 70.0;
    g.face_dip_direction = 90.0;
    g.height = 10.0;
    g.planes = {0};
    loads.unit_weight = 26000.0;
    W = 26000.0 * 0.5 * 100.0 * (1 / std::tan(d2r(35.0)) - 1 / std::tan(d2r(70.0)));
  }
};
}  // namespace

// A bolt of capacity T pushing into the base at theta = 30 degrees from its normal, tilted up the slope.
// Active (part of the active force): N = W cos psi + T cos theta, S = W sin psi - T sin theta, FS = N tan phi / S.
// Passive (Unwedge: adds to the resisting side): FS = ((W cos psi + T cos theta) tan phi + T sin theta) /
// (W sin psi).
TEST(KeyblockSupport, PassiveAndActiveBoltOnAPlanarSlide) {
  PlanarSlide s;
  const double psi = d2r(35.0), theta = d2r(30.0), tan_phi = std::tan(d2r(40.0)), T = 0.2 * s.W;
  const Vec3 down_slope = Vec3(std::cos(psi), 0, -std::sin(psi));  // dip direction 090
  const Vec3 d = std::cos(theta) * -s.p[0].normal - std::sin(theta) * down_slope;
  for (const bool passive : {false, true}) {
    Loads l = s.loads;
    l.bolts.push_back({d, T, "", passive});
    const Analysis a = analyze_slope(s.p, s.g, l);
    ASSERT_EQ(a.blocks.size(), 1u);
    const Equilibrium& e = a.blocks[0].loads.equilibrium;
    ASSERT_EQ(e.mode, Mode::SlidingOnePlane);
    const double N = s.W * std::cos(psi) + T * std::cos(theta);
    const double fs = passive ? (N * tan_phi + T * std::sin(theta)) / (s.W * std::sin(psi))
                              : N * tan_phi / (s.W * std::sin(psi) - T * std::sin(theta));
    EXPECT_NEAR(e.fs, fs, kRel * fs) << (passive ? "passive" : "active");
    EXPECT_NEAR(e.normal_reaction[0], N, kRel * N);
  }
}

// A block hanging from a roof face (it falls) held by a passive bolt T straight up has FS = T / W, above and
// below 1; an active bolt below W leaves it falling with FS 0 (Goodman & Shi's reading), above W it lifts it.
TEST(KeyblockSupport, FallingBlockHeldByAPassiveBoltHasFsTOverW) {
  // A unit cube whose only contact is a vertical face on its west side: it falls.
  const JointPlane planes[1] = {plane(90.0, 270.0, 30.0)};
  const std::vector<BlockFace> faces =
      block_faces(blocks::Polyhedron::box(Vec3::Zero(), Vec3::Ones()), [](const Vec3& n) { return n.x() < -0.5; });
  for (const double ratio : {0.4, 1.3}) {
    Loads l;
    l.unit_weight = 25000.0;
    l.bolts.push_back({Vec3::UnitZ(), ratio * 25000.0, "", true});
    const BlockLoads b = evaluate_block(faces, 1.0, planes, l);
    EXPECT_EQ(b.equilibrium.mode, Mode::Falling);
    EXPECT_NEAR(b.equilibrium.fs, ratio, kRel);
    l.bolts.back().passive = false;
    const BlockLoads active = evaluate_block(faces, 1.0, planes, l);
    EXPECT_EQ(active.equilibrium.mode, ratio < 1 ? Mode::Falling : Mode::Lifting);
    EXPECT_EQ(active.equilibrium.fs, 0.0);
  }
}

namespace {

/// Angle between two lines (directions of either sense) as Hoek & Bray read it on the stereonet: sin.
double sin_between(const Vec3& a, const Vec3& b) { return a.normalized().cross(b.normalized()).norm(); }

}  // namespace

// Hoek & Bray's worked wedge (Rock Slope Engineering, 1981, ch. 8: planes a 45/105 and b 70/235, face
// 65/185, upper face 12/195, gamma 25 kN/m^3, c_a 24 kPa, c_b 48 kPa, phi_a 20, phi_b 30), fully saturated:
// the short solution
//   FS = 3 / (gamma H) (c_a X + c_b Y) + (A - gamma_w X / (2 gamma)) tan phi_a + (B - gamma_w Y / (2 gamma)) tan phi_b
//   X = sin th24 / (sin th45 cos th2.na), Y = sin th13 / (sin th35 cos th1.nb),
//   A = (cos psi_a - cos psi_b cos th_na.nb) / (sin psi_5 sin^2 th_na.nb), B likewise with a and b swapped,
// lines 1, 2: planes a, b with the slope face; 3, 4: with the upper face; 5: a with b; H the height of the
// wedge (between the ends of line 5). The saturated model's pressure (zero on the traces, gamma_w H / 2 at
// the middle of line 5) gives the same FS, and each face's water force gamma_w H A / 6.
TEST(KeyblockWater, SaturatedWedgeIsHoekAndBraysShortSolution) {
  const JointPlane p[2] = {plane(45.0, 105.0, 20.0, 24e3), plane(70.0, 235.0, 30.0, 48e3)};
  SlopeGeometry g;
  g.face_dip = 65.0;
  g.face_dip_direction = 185.0;
  g.upper_dip = 12.0;
  g.upper_dip_direction = 195.0;
  g.height = 40.0;
  Loads loads;
  loads.unit_weight = 25e3;
  loads.water.model = WaterModel::SaturatedWedge;
  loads.water.unit_weight = 9.81e3;
  const Analysis a = analyze_slope(p, g, loads);
  ASSERT_EQ(a.blocks.size(), 1u);
  const KeyBlock& k = a.blocks[0];
  // The wedge's height: its highest vertex on both planes (the upper end of line 5) above the toe (origin).
  double H = 0.0;
  for (const BlockFace& f : k.faces)
    for (const Vec3& v : f.polygon)
      if (std::abs(p[0].normal.dot(v)) < 1e-9 * 40 && std::abs(p[1].normal.dot(v)) < 1e-9 * 40) H = std::max(H, v.z());
  ASSERT_GT(H, 1.0);
  const Vec3 na = p[0].normal, nb = p[1].normal, nf = normal_from_dip(65.0, 185.0), nu = normal_from_dip(12.0, 195.0);
  const Vec3 l1 = na.cross(nf), l2 = nb.cross(nf), l3 = na.cross(nu), l4 = nb.cross(nu), l5 = na.cross(nb);
  const double X = sin_between(l2, l4) / (sin_between(l4, l5) * std::abs(l2.normalized().dot(na)));
  const double Y = sin_between(l1, l3) / (sin_between(l3, l5) * std::abs(l1.normalized().dot(nb)));
  const double cos_ab = na.dot(nb), sin5 = std::abs(l5.normalized().z());
  const double A = (std::cos(d2r(45.0)) - std::cos(d2r(70.0)) * cos_ab) / (sin5 * (1 - cos_ab * cos_ab));
  const double B = (std::cos(d2r(70.0)) - std::cos(d2r(45.0)) * cos_ab) / (sin5 * (1 - cos_ab * cos_ab));
  const double gamma = 25e3, gw = 9.81e3;
  const double fs = 3.0 / (gamma * H) * (24e3 * X + 48e3 * Y) + (A - gw * X / (2 * gamma)) * std::tan(d2r(20.0)) +
      (B - gw * Y / (2 * gamma)) * std::tan(d2r(30.0));
  std::printf("saturated wedge: H %.3f m, X %.3f Y %.3f A %.3f B %.3f, FS %.4f (Talus %.4f)\n", H, X, Y, A, B, fs,
              k.loads.equilibrium.fs);
  EXPECT_EQ(k.loads.equilibrium.mode, Mode::SlidingTwoPlanes);
  EXPECT_NEAR(k.loads.equilibrium.fs, fs, kRel * fs);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(k.loads.water_force[i], gw * H * k.loads.joint_area[i] / 6.0, kRel * k.loads.water_force[i]);
  // A planar slide has no line of intersection: named error.
  PlanarSlide s;
  s.loads.water.model = WaterModel::SaturatedWedge;
  try {
    (void)analyze_slope(s.p, s.g, s.loads);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "keyblock.water.model");
  }
}

// Hoek & Bray's inputs: H1 (the crest's height above the toe where plane 1 meets it) and L (the tension
// crack's distance from the crest along plane 1's trace on the upper face). The wedge built from them has
// its vertex on plane 1, the slope face and the upper face at height H1, and its vertex on plane 1, the
// upper face and the crack at distance L from it.
TEST(KeyblockWedge, HoekBrayInputsH1AndLPlaceTheCrestAndTheCrack) {
  const JointPlane p[2] = {plane(45.0, 105.0, 20.0), plane(70.0, 235.0, 30.0)};
  SlopeGeometry g;
  g.face_dip = 65.0;
  g.face_dip_direction = 185.0;
  g.upper_dip = 12.0;
  g.upper_dip_direction = 195.0;
  g.plane1_height = 30.0;
  g.tension_crack = true;
  g.crack_dip = 70.0;
  g.crack_dip_direction = 165.0;
  g.crack_distance_plane1 = 6.0;
  const Analysis a = analyze_slope(p, g, Loads{});
  ASSERT_EQ(a.blocks.size(), 1u);
  const Vec3 nf = normal_from_dip(65.0, 185.0), nu = normal_from_dip(12.0, 195.0), nc = normal_from_dip(70.0, 165.0);
  const SlopeGeometry converted = with_hoek_bray_inputs(p, g);
  // The crest line passes through the crest point of the converted height; the crack through its trace point.
  std::vector<Vec3> vertices;
  for (const BlockFace& f : a.blocks[0].faces)
    for (const Vec3& v : f.polygon) vertices.push_back(v);
  const auto on = [](const Vec3& n, double d, const Vec3& v) { return std::abs(n.dot(v) - d) < 1e-7; };
  const double du =
      nu.dot(Vec3(0, 0, converted.height) -
             converted.height / std::tan(d2r(65.0)) * Vec3(std::sin(d2r(185.0)), std::cos(d2r(185.0)), 0));
  Vec3 c1 = Vec3::Constant(NAN), t1 = Vec3::Constant(NAN);
  for (const Vec3& v : vertices) {
    if (on(p[0].normal, 0, v) && on(nf, 0, v) && on(nu, du, v)) c1 = v;
  }
  ASSERT_TRUE(c1.allFinite());
  EXPECT_NEAR(c1.z(), 30.0, 1e-9 * 30.0);
  double best = 1e30;
  for (const Vec3& v : vertices)
    if (on(p[0].normal, 0, v) && on(nu, du, v) && (v - c1).norm() > 1e-6) {
      // the crack vertex: on plane 1 and the upper face, other than C1, nearest the crest
      if ((v - c1).norm() < best) best = (v - c1).norm(), t1 = v;
    }
  ASSERT_TRUE(t1.allFinite());
  EXPECT_NEAR((t1 - c1).norm(), 6.0, 1e-9 * 6.0);
  EXPECT_GT(std::abs(nc.dot(t1 - c1)), 0.0);  // the crack does not pass through the crest
  EXPECT_FALSE(converted.plane1_height.has_value());
}

namespace {

/// A b x 1 x h block (b along the dip, h normal to it) on a plane of dip psi (towards 090) with friction phi:
/// its base is a contact, the other faces free.
BlockLoads block_on_plane(double ratio, double psi_deg, double phi_deg) {
  const double psi = d2r(psi_deg), b = ratio, h = 1.0;
  const Mat3 R = Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix();  // dips towards +x
  const blocks::Polyhedron box =
      blocks::Polyhedron::box(Vec3(-b / 2, -0.5, 0), Vec3(b / 2, 0.5, h)).transformed(R, Vec3::Zero());
  const JointPlane planes[1] = {plane(psi_deg, 90.0, phi_deg)};
  const std::vector<BlockFace> faces =
      block_faces(box, [&](const Vec3& n) { return n.dot(-planes[0].normal) > 1 - 1e-12; });
  Loads l;
  l.unit_weight = 26000.0;
  return evaluate_block(faces, b * h, planes, l);
}

}  // namespace

// The twenty cases of the DEM test SlidingToppling.TwentyCasesFollowTheCriteria (tests/engine/test_toppling.cpp):
// at rest (psi < phi) a block topples iff b/h < tan psi, FS_t = (b/h) / tan psi; sliding (psi > phi) it topples
// iff b/h < tan phi (the friction at its base turns its reaction), FS_t = (b/h) / tan phi. The modes name the
// four regions: sliding_one_plane with FS >= 1 (stable), with FS < 1 (sliding), toppling, sliding_and_toppling.
TEST(KeyblockToppling, TwentyCasesFollowTheCriteria) {
  int count[4] = {0, 0, 0, 0};
  const auto check = [&](double psi, double phi, double factor) {
    const bool slides = psi > phi;
    const double tan_limit = std::tan(d2r(slides ? phi : psi));
    const double ratio = factor * tan_limit;
    const BlockLoads b = block_on_plane(ratio, psi, phi);
    const Equilibrium& e = b.equilibrium;
    const bool topples = factor < 1;
    EXPECT_NEAR(e.fs_toppling, ratio / tan_limit, kRel) << "psi " << psi << " phi " << phi << " b/h " << ratio;
    EXPECT_EQ(e.toppling, topples);
    const Mode expected = slides ? (topples ? Mode::SlidingToppling : Mode::SlidingOnePlane)
                                 : (topples ? Mode::Toppling : Mode::SlidingOnePlane);
    EXPECT_STREQ(mode_name(e.mode), mode_name(expected)) << "psi " << psi << " phi " << phi << " b/h " << ratio;
    if (!topples) {
      EXPECT_EQ(e.fs >= 1.0, !slides);
    }
    ++count[(slides ? 1 : 0) + (topples ? 2 : 0)];
  };
  for (double psi : {20.0, 30.0, 40.0})
    for (double dphi : {-10.0, 10.0})
      for (double r : {0.6, 1.6}) check(psi, psi + dphi, r);
  for (double psi : {25.0, 35.0})
    for (double dphi : {-7.0, 7.0})
      for (double r : {0.7, 1.4}) check(psi, psi + dphi, r);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(count[k], 5) << "region " << k;
  // The band tan phi < b/h < tan psi of a sliding block: it slides without toppling (as the DEM shows).
  const BlockLoads band = block_on_plane(0.6, 35.0, 25.0);
  EXPECT_EQ(band.equilibrium.mode, Mode::SlidingOnePlane);
  EXPECT_FALSE(band.equilibrium.toppling);
}
