// Block theory core: cones, convex cells, pressure integrals, pyramids, modes and FS of single- and
// two-plane sliding against closed forms derived here. Tolerances: the library and the closed forms
// are both exact expressions in double precision, so they agree to rounding (~1e-15 relative); 1e-9
// relative leaves room for the half-space clipping (vertices within 1e-9 of the problem size).
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "core/orientation.hpp"
#include "keyblock/block_theory.hpp"
#include "keyblock/geometry.hpp"
#include "keyblock/maximum_blocks.hpp"
#include "support/keyblock_planes.hpp"

using namespace talus;
using namespace talus::keyblock;

using namespace talus::keyblock::testing;

TEST(KeyblockGeometry, InteriorDirectionOfOctantIsItsAxis) {
  // Cone x, y, z >= 0: the most interior unit direction is (1,1,1)/sqrt3 with margin 1/sqrt3 (the
  // min-norm point of the triangle of the three unit vectors is their mean).
  const Vec3 u[3] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
  double margin = 0;
  auto d = interior_direction(u, &margin);
  ASSERT_TRUE(d);
  EXPECT_NEAR((*d - Vec3(1, 1, 1).normalized()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(margin, 1.0 / std::sqrt(3.0), 1e-12);
  // Adding x + y + z <= 0 closes it: no interior, and the cone is {0}.
  const Vec3 closed[4] = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), -Vec3(1, 1, 1)};
  EXPECT_FALSE(interior_direction(closed));
  EXPECT_FALSE(cone_is_nonzero(closed));
  // z >= 0 and z <= 0: a plane, no interior but not {0}.
  const Vec3 slab[2] = {Vec3::UnitZ(), -Vec3::UnitZ()};
  EXPECT_FALSE(interior_direction(slab));
  EXPECT_TRUE(cone_is_nonzero(slab));
  EXPECT_EQ(extreme_rays(std::span<const Vec3>(u, 3)).size(), 3u);
}

TEST(KeyblockGeometry, HalfSpaceTetrahedronVolumeAndTags) {
  // x, y, z >= 0 and x + y + z <= 1: volume 1/6, four faces with the four tags.
  const HalfSpace hs[4] = {
      {-Vec3::UnitX(), 0, 0}, {-Vec3::UnitY(), 0, 1}, {-Vec3::UnitZ(), 0, 2}, {Vec3(1, 1, 1), 1, 3}};
  auto cell = intersect_halfspaces(hs, 1e-12);
  ASSERT_TRUE(cell);
  EXPECT_NEAR(cell->shape.volume(), 1.0 / 6.0, 1e-14);
  ASSERT_EQ(cell->face_tag.size(), 4u);
  std::vector<int> tags = cell->face_tag;
  std::sort(tags.begin(), tags.end());
  EXPECT_EQ(tags, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(cell->shape.validate(1e-12), "");
  // Unbounded (drop the closing plane) and empty (contradictory) intersections are refused.
  EXPECT_FALSE(intersect_halfspaces(std::span<const HalfSpace>(hs, 3), 1e-12));
  const HalfSpace empty[2] = {{Vec3::UnitZ(), -1, 0}, {-Vec3::UnitZ(), -1, 1}};
  EXPECT_FALSE(intersect_halfspaces(empty, 1e-12));
}

TEST(KeyblockGeometry, HydrostaticPressureOnAVerticalSquare) {
  // Unit square in the plane x = 0, z in [0, 1], water table at z = 0.5:
  // integral of gamma (0.5 - z) over z in [0, 0.5] (unit width) = gamma * 0.125.
  const std::vector<Vec3> sq = {{0, 0, 0}, {0, 1, 0}, {0, 1, 1}, {0, 0, 1}};
  PressureField p;
  p.a = 9810.0 * 0.5;
  p.g = -9810.0 * Vec3::UnitZ();
  EXPECT_NEAR(integrate_pressure(sq, p), 9810.0 * 0.125, 1e-9);
  // Capped at gamma * 0.25: integral of min(0.25, 0.5 - z)^+ = 0.25*0.25 + 0.5*0.25*0.25 = 0.09375.
  p.cap = 9810.0 * 0.25;
  EXPECT_NEAR(integrate_pressure(sq, p), 9810.0 * 0.09375, 1e-9);
}

TEST(KeyblockPyramids, CodesAndBadInput) {
  EXPECT_EQ(all_codes(2), (std::vector<std::string>{"00", "01", "10", "11"}));
  const JointPlane p[2] = {plane(30, 0, 30), plane(40, 90, 30)};
  EXPECT_THROW(pyramid_normals(p, "0"), InputError);
  EXPECT_THROW(pyramid_normals(p, "02"), InputError);
  EXPECT_THROW(all_codes(13), InputError);
}

TEST(KeyblockSinglePlane, FrictionOnlyIsTanPhiOverTanPsi) {
  // A block on a plane of dip psi under its weight slides on it with FS = tan(phi) / tan(psi)
  // (the normal force is W cos psi, the driving force W sin psi).
  for (double psi : {20.0, 35.0, 50.0})
    for (double phi : {25.0, 40.0}) {
      const ContactFace f{normal_from_dip(psi, 123.0), std::tan(d2r(phi)), 0.0};
      const Equilibrium e = limit_equilibrium(std::span<const ContactFace>(&f, 1), Vec3(0, 0, -1000.0));
      EXPECT_EQ(e.mode, Mode::SlidingOnePlane);
      EXPECT_NEAR(e.fs, std::tan(d2r(phi)) / std::tan(d2r(psi)), kRel * e.fs);
      EXPECT_NEAR(e.normal_reaction[0], 1000.0 * std::cos(d2r(psi)), 1e-9);
      // Sliding direction is the dip direction of the plane, plunging at psi.
      EXPECT_NEAR((e.direction - line_from_trend_plunge(123.0, psi)).norm(), 0.0, 1e-12);
    }
  // The same through the pyramid analysis of one plane on a free face steeper than it.
  const JointPlane p[1] = {plane(30, 90, 35)};
  FreeSurface face{"face", {normal_from_dip(70, 90)}, false, Vec3::Zero(), Vec3::Zero()};
  const Pyramid py = analyze_pyramid(p, "0", face, Vec3(0, 0, -1));
  // One plane and one free plane never bound a finite block (their intersection line is common).
  EXPECT_FALSE(py.finite);
  EXPECT_EQ(py.equilibrium.mode, Mode::NotRemovable);
}

TEST(KeyblockSinglePlane, CohesionAndWaterPlanarSlide) {
  // Planar slide of width b: base plane (dip psi_p) through the toe, slope face psi_f, horizontal
  // upper face at height H, frictionless lateral releases. Cross-section triangle: toe (0, 0), crest
  // (H cot psi_f, H), back (H cot psi_p, H) in (distance into the slope, z): area H^2 (cot psi_p -
  // cot psi_f) / 2; base length H / sin psi_p. A uniform water pressure u on the base:
  // FS = (c A + (W cos psi - u A) tan phi) / (W sin psi).
  const double H = 12.0, psi_f = 65.0, psi_p = 32.0, b = 2.0, gamma = 26000.0, phi = 34.0, c = 20e3, u = 30e3;
  const JointPlane p[1] = {plane(psi_p, 200.0, phi, c)};
  SlopeGeometry g;
  g.face_dip = psi_f;
  g.face_dip_direction = 200.0;
  g.height = H;
  g.planes = {0};
  g.width = b;
  Loads loads;
  loads.unit_weight = gamma;
  loads.water.model = WaterModel::FacePressure;
  loads.water.face_pressure = {u};
  const Analysis a = analyze_slope(p, g, loads);
  ASSERT_EQ(a.blocks.size(), 1u);
  const KeyBlock& k = a.blocks[0];
  const double cot_f = 1 / std::tan(d2r(psi_f)), cot_p = 1 / std::tan(d2r(psi_p));
  const double W = gamma * b * 0.5 * H * H * (cot_p - cot_f), A = b * H / std::sin(d2r(psi_p));
  EXPECT_NEAR(k.loads.weight, W, kRel * W);
  EXPECT_NEAR(k.loads.joint_area[0], A, kRel * A);
  const double fs = (c * A + (W * std::cos(d2r(psi_p)) - u * A) * std::tan(d2r(phi))) / (W * std::sin(d2r(psi_p)));
  EXPECT_EQ(k.loads.equilibrium.mode, Mode::SlidingOnePlane);
  EXPECT_NEAR(k.loads.equilibrium.fs, fs, kRel * fs);
  EXPECT_EQ(k.code, "0");
}

TEST(KeyblockPlanarSlide, WaterFilledTensionCrackHoekBray) {
  // Hoek & Bray (1981) planar failure with a vertical tension crack in the horizontal upper face at
  // distance b behind the crest, water depth z_w in the crack, pressure on the base falling linearly
  // from gamma_w z_w at the crack to 0 at the toe. Per unit width:
  //   crack depth z = H - (H cot psi_f + b) tan psi_p,  A = (H - z) / sin psi_p,
  //   W = gamma H^2 / 2 [(1 - (z/H)^2) cot psi_p - cot psi_f],  U = gamma_w z_w A / 2,  V = gamma_w z_w^2 / 2,
  //   FS = (c A + (W cos psi_p - U - V sin psi_p) tan phi) / (W sin psi_p + V cos psi_p).
  const double H = 30.0, psi_f = 60.0, psi_p = 30.0, bcrack = 5.0, gamma = 25500.0, gw = 9810.0, phi = 30.0, c = 50e3;
  const JointPlane p[1] = {plane(psi_p, 90.0, phi, c)};
  SlopeGeometry g;
  g.face_dip = psi_f;
  g.face_dip_direction = 90.0;
  g.height = H;
  g.planes = {0};
  g.width = 1.0;
  g.tension_crack = true;
  g.crack_dip = 90.0;
  g.crack_dip_direction = 90.0;
  g.crack_distance = bcrack;
  const double cot_f = 1 / std::tan(d2r(psi_f)), cot_p = 1 / std::tan(d2r(psi_p));
  const double z = H - (H * cot_f + bcrack) * std::tan(d2r(psi_p));
  const double A = (H - z) / std::sin(d2r(psi_p));
  const double W = 0.5 * gamma * H * H * ((1 - (z / H) * (z / H)) * cot_p - cot_f);
  for (double zw : {0.0, 0.5 * z, z}) {
    Loads loads;
    loads.unit_weight = gamma;
    loads.water.model = WaterModel::TensionCrack;
    loads.water.unit_weight = gw;
    loads.water.crack_depth = zw;
    const Analysis a = analyze_slope(p, g, loads);
    ASSERT_EQ(a.blocks.size(), 1u);
    const BlockLoads& k = a.blocks[0].loads;
    const double U = 0.5 * gw * zw * A, V = 0.5 * gw * zw * zw;
    EXPECT_NEAR(k.weight, W, kRel * W);
    EXPECT_NEAR(k.joint_area[0], A, kRel * A);
    EXPECT_NEAR(k.water_force[0], U, kRel * (U + 1));
    EXPECT_NEAR(k.crack_water_force, V, kRel * (V + 1));
    const double fs = (c * A + (W * std::cos(d2r(psi_p)) - U - V * std::sin(d2r(psi_p))) * std::tan(d2r(phi))) /
        (W * std::sin(d2r(psi_p)) + V * std::cos(d2r(psi_p)));
    EXPECT_EQ(k.equilibrium.mode, Mode::SlidingOnePlane);
    EXPECT_NEAR(k.equilibrium.fs, fs, kRel * fs) << "z_w = " << zw;
  }
}

TEST(KeyblockWedge, SymmetricWedgeFactor) {
  // Symmetric wedge: planes of dip delta and dip directions 180 +- D, slope face dipping 180.
  // Hoek & Bray: FS = K tan(phi) / tan(psi_i) with the wedge factor K = sin(beta) / sin(xi / 2),
  // beta = 90 deg for a symmetric wedge, xi the included angle of the wedge measured perpendicular to
  // the line of intersection: xi = 180 deg - (angle between the upward normals). The line of
  // intersection trends 180 and plunges at the apparent dip: tan(psi_i) = tan(delta) cos(D).
  const double delta = 50.0, D = 35.0, phi = 32.0;
  const JointPlane p[2] = {plane(delta, 180.0 - D, phi), plane(delta, 180.0 + D, phi)};
  SlopeGeometry g;
  g.face_dip = 70.0;
  g.face_dip_direction = 180.0;
  g.height = 20.0;
  const Analysis a = analyze_slope(p, g, Loads{});
  ASSERT_EQ(a.blocks.size(), 1u);
  const Equilibrium& e = a.blocks[0].loads.equilibrium;
  const double cos_normals =
      std::cos(d2r(delta)) * std::cos(d2r(delta)) + std::sin(d2r(delta)) * std::sin(d2r(delta)) * std::cos(d2r(2 * D));
  const double xi = kPi - std::acos(cos_normals);
  const double psi_i = std::atan(std::tan(d2r(delta)) * std::cos(d2r(D)));
  const double K = 1.0 / std::sin(0.5 * xi);
  const double fs = K * std::tan(d2r(phi)) / std::tan(psi_i);
  EXPECT_EQ(e.mode, Mode::SlidingTwoPlanes);
  EXPECT_NEAR(e.fs, fs, kRel * fs);
  EXPECT_NEAR((e.direction - line_from_trend_plunge(180.0, rad2deg(psi_i))).norm(), 0.0, 1e-9);
  // The pyramid (infinite-plane) analysis gives the same FS: with friction only it depends on
  // directions alone.
  bool found = false;
  for (const Pyramid& py : a.surfaces[0].pyramids)
    if (py.code == a.blocks[0].code) {
      found = true;
      EXPECT_TRUE(py.removable);
      EXPECT_NEAR(py.equilibrium.fs, fs, kRel * fs);
    }
  EXPECT_TRUE(found);
  // Of the four codes of two planes exactly one (the block above both planes, "00") is removable.
  int removable = 0;
  for (const Pyramid& py : a.surfaces[0].pyramids) removable += py.removable;
  EXPECT_EQ(removable, 1);
  EXPECT_EQ(a.blocks[0].code, "00");
}

TEST(KeyblockWedge, AsymmetricWedgeHoekBrayFrictionChart) {
  // Hoek & Bray friction-only wedge: FS = A tan(phi_a) + B tan(phi_b) with
  //   A = (cos psi_a - cos psi_b cos theta) / (sin psi_5 sin^2 theta),
  //   B = (cos psi_b - cos psi_a cos theta) / (sin psi_5 sin^2 theta),
  // theta the angle between the normals (cos theta = cos psi_a cos psi_b + sin psi_a sin psi_b
  // cos(alpha_a - alpha_b)), psi_5 the plunge of the line of intersection, whose trend is
  // alpha_i = atan((tan psi_a cos alpha_a - tan psi_b cos alpha_b) / (tan psi_b sin alpha_b - tan psi_a sin alpha_a))
  // and plunge tan psi_5 = tan psi_a cos(alpha_a - alpha_i).
  const double pa = 45.0, aa = 105.0, pb = 70.0, ab = 235.0, phia = 30.0, phib = 38.0;
  const JointPlane p[2] = {plane(pa, aa, phia), plane(pb, ab, phib)};
  const double ta = std::tan(d2r(pa)), tb = std::tan(d2r(pb));
  double ai =
      std::atan((ta * std::cos(d2r(aa)) - tb * std::cos(d2r(ab))) / (tb * std::sin(d2r(ab)) - ta * std::sin(d2r(aa))));
  double psi5 = std::atan(ta * std::cos(d2r(aa) - ai));
  if (psi5 < 0) {  // the other end of the line
    ai += kPi;
    psi5 = -psi5;
  }
  SlopeGeometry g;
  g.face_dip = 75.0;
  g.face_dip_direction = rad2deg(ai);
  g.height = 15.0;
  g.upper_dip = 8.0;
  g.upper_dip_direction = rad2deg(ai) + 10.0;
  const Analysis a = analyze_slope(p, g, Loads{});
  ASSERT_EQ(a.blocks.size(), 1u);
  const double ct =
      std::cos(d2r(pa)) * std::cos(d2r(pb)) + std::sin(d2r(pa)) * std::sin(d2r(pb)) * std::cos(d2r(aa - ab));
  const double s2 = 1 - ct * ct;
  const double A = (std::cos(d2r(pa)) - std::cos(d2r(pb)) * ct) / (std::sin(psi5) * s2);
  const double B = (std::cos(d2r(pb)) - std::cos(d2r(pa)) * ct) / (std::sin(psi5) * s2);
  const double fs = A * std::tan(d2r(phia)) + B * std::tan(d2r(phib));
  const Equilibrium& e = a.blocks[0].loads.equilibrium;
  EXPECT_EQ(e.mode, Mode::SlidingTwoPlanes);
  EXPECT_NEAR(e.fs, fs, kRel * fs);
  EXPECT_NEAR(e.direction.z(), -std::sin(psi5), 1e-9);
}

namespace {
/// Vertex where three planes n_k . x = d_k meet (Cramer's rule), for the test's own wedge geometry.
Vec3 meet(const Vec3& n1, double d1, const Vec3& n2, double d2, const Vec3& n3, double d3) {
  const double det = n1.dot(n2.cross(n3));
  return (d1 * n2.cross(n3) + d2 * n3.cross(n1) + d3 * n1.cross(n2)) / det;
}
double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * (b - a).cross(c - a).norm(); }
}  // namespace

TEST(KeyblockWedge, SymmetricWedgeWithCohesionAndWater) {
  // The wedge is the tetrahedron toe O, crest point C (height H on the slope face's dip line), the end
  // E of the line of intersection on the upper face, and the vertices L, R where each plane meets the
  // slope face and the upper face. Volume and face areas from these vertices (Cramer's rule here, not
  // the library's clipping). Symmetric reactions (Hoek & Bray): N = W cos(psi_i) / (2 sin(xi/2)) on
  // each face; water table above the wedge: U = gamma_w (z_w - z_centroid) A on each face (the pressure
  // is linear over the face); FS = (2 (N - U) tan phi + c (A_1 + A_2)) / (W sin psi_i).
  // The water table is at the crest (z_w = H): every joint face is below it, so the pressure is linear
  // over each face, and the effective normal reactions stay positive (the block does not lift).
  const double delta = 40.0, D = 50.0, phi = 30.0, c = 15e3, H = 16.0, psi_f = 75.0, gamma = 26500.0, zw = H;
  const JointPlane p[2] = {plane(delta, 180.0 - D, phi, c), plane(delta, 180.0 + D, phi, c)};
  SlopeGeometry g;
  g.face_dip = psi_f;
  g.face_dip_direction = 180.0;
  g.height = H;
  Loads loads;
  loads.unit_weight = gamma;
  loads.water.model = WaterModel::WaterTable;
  loads.water.level = zw;
  const Analysis a = analyze_slope(p, g, loads);
  ASSERT_EQ(a.blocks.size(), 1u);
  const BlockLoads& k = a.blocks[0].loads;

  const Vec3 n1 = normal_from_dip(delta, 180.0 - D), n2 = normal_from_dip(delta, 180.0 + D);
  const Vec3 nf = normal_from_dip(psi_f, 180.0), nu = Vec3::UnitZ();
  const Vec3 O = Vec3::Zero();
  const Vec3 E = meet(n1, 0, n2, 0, nu, H);  // line of intersection meets the upper face
  const Vec3 L = meet(n1, 0, nf, 0, nu, H);  // plane 1, slope face, upper face
  const Vec3 R = meet(n2, 0, nf, 0, nu, H);
  const double V = std::abs((L - O).dot((R - O).cross(E - O))) / 6.0;
  const double A1 = triangle_area(O, L, E), A2 = triangle_area(O, R, E);
  const double W = gamma * V;
  const double gw = 9810.0;
  const double U1 = gw * (zw - (O + L + E).z() / 3.0) * A1, U2 = gw * (zw - (O + R + E).z() / 3.0) * A2;
  EXPECT_NEAR(k.weight, W, kRel * W);
  EXPECT_NEAR(k.joint_area[0], A1, kRel * A1);
  EXPECT_NEAR(k.joint_area[1], A2, kRel * A2);
  EXPECT_NEAR(k.water_force[0], U1, kRel * U1);
  const double cos_normals = n1.dot(n2);
  const double xi = kPi - std::acos(cos_normals);
  const double psi_i = std::atan(std::tan(d2r(delta)) * std::cos(d2r(D)));
  const double N = W * std::cos(psi_i) / (2 * std::sin(0.5 * xi));
  const double fs =
      ((N - U1) * std::tan(d2r(phi)) + (N - U2) * std::tan(d2r(phi)) + c * (A1 + A2)) / (W * std::sin(psi_i));
  EXPECT_EQ(k.equilibrium.mode, Mode::SlidingTwoPlanes);
  EXPECT_NEAR(k.equilibrium.normal_reaction[0], N - U1, kRel * N);
  EXPECT_NEAR(k.equilibrium.fs, fs, kRel * fs);
  // Without water and cohesion the same wedge has the wedge-factor FS.
  const Analysis dry = analyze_slope(std::span<const JointPlane>(p, 2), g, Loads{});
  const double fs_dry = std::tan(d2r(phi)) / (std::sin(0.5 * xi) * std::tan(psi_i));
  JointPlane q[2] = {p[0], p[1]};
  q[0].cohesion = q[1].cohesion = 0;
  EXPECT_NEAR(analyze_slope(q, g, Loads{}).blocks[0].loads.equilibrium.fs, fs_dry, kRel * fs_dry);
  EXPECT_GT(dry.blocks[0].loads.equilibrium.fs, fs_dry);  // cohesion adds strength
}

TEST(KeyblockModes, FallingLiftingAndStable) {
  // A block under a roof (inward normal -z, i.e. hanging from it) with weight down: it falls free.
  const ContactFace roof{-Vec3::UnitZ(), 1.0, 0.0};
  EXPECT_EQ(limit_equilibrium(std::span<const ContactFace>(&roof, 1), Vec3(0, 0, -1)).mode, Mode::Falling);
  EXPECT_EQ(limit_equilibrium(std::span<const ContactFace>(&roof, 1), Vec3(0, 0, -1)).fs, 0.0);
  // A floor block pushed up by water more than its weight lifts off.
  const ContactFace floor{Vec3::UnitZ(), 1.0, 0.0};
  EXPECT_EQ(limit_equilibrium(std::span<const ContactFace>(&floor, 1), Vec3(0, 0, 1)).mode, Mode::Lifting);
  // On a horizontal floor the weight presses straight in: stable, FS infinite.
  const Equilibrium st = limit_equilibrium(std::span<const ContactFace>(&floor, 1), Vec3(0, 0, -1));
  EXPECT_EQ(st.mode, Mode::Stable);
  EXPECT_TRUE(std::isinf(st.fs));
}

TEST(KeyblockSlope, BadInput) {
  const JointPlane p[3] = {plane(50, 150, 30), plane(50, 210, 30), plane(20, 180, 30)};
  SlopeGeometry g;
  g.face_dip = 70;
  g.face_dip_direction = 180;
  g.planes = {0, 1, 2};
  EXPECT_THROW(analyze_slope(p, g, Loads{}), InputError);
  g.planes = {0, 5};
  EXPECT_THROW(analyze_slope(p, g, Loads{}), InputError);
  g.planes = {0, 0};
  EXPECT_THROW(analyze_slope(p, g, Loads{}), InputError);
  g.planes = {0, 1};
  g.upper_dip = 75;  // steeper than the face, same direction: the upper face would be below the toe
  g.upper_dip_direction = 180;
  EXPECT_THROW(analyze_slope(p, g, Loads{}), InputError);
  g.upper_dip = 0;
  g.height = 0;
  EXPECT_THROW(analyze_slope(p, g, Loads{}), InputError);
}

TEST(KeyblockWedge, BasalPlaneWedgeIsTheTetrahedronOfItsFourPlanes) {
  // Basal variant: wedge planes J1 (dip 80 to 130) and J2 (dip 80 to 230) meet on a line through the
  // crest C that plunges atan(tan80 cos50) = 74.7 deg to 180, steeper than the 70-deg face, so from the
  // crest it runs behind the face down to the basal plane B (dip 30 to 180, through the toe) at P. The block is the
  // tetrahedron C, P, Q1 = J1 ∩ B ∩ F, Q2 = J2 ∩ B ∩ F (vertices here by Cramer's rule). Under its
  // weight it slides on B alone: the down-dip direction s of B leaves J1 and J2 (n_J . s > 0), so
  // FS = tan(phi_B) / tan(30).
  const double H = 12.0, phiB = 33.0;
  const JointPlane p[3] = {plane(80, 130, 40), plane(80, 230, 40), plane(30, 180, phiB)};
  SlopeGeometry g;
  g.face_dip = 70.0;
  g.face_dip_direction = 180.0;
  g.height = H;
  g.planes = {0, 1};
  g.basal_plane = 2;
  const Analysis a = analyze_slope(p, g, Loads{});
  // Other removable codes give other blocks (between the same planes on other sides); this is "000".
  const KeyBlock* found = nullptr;
  for (const KeyBlock& b : a.blocks)
    if (b.code == "000") found = &b;
  ASSERT_NE(found, nullptr);
  const KeyBlock& k = *found;
  const Vec3 n1 = p[0].normal, n2 = p[1].normal, nb = p[2].normal, nf = normal_from_dip(70, 180);
  const Vec3 C(0, H / std::tan(d2r(70)), H);
  const Vec3 P = meet(n1, n1.dot(C), n2, n2.dot(C), nb, 0);
  const Vec3 Q1 = meet(n1, n1.dot(C), nb, 0, nf, 0), Q2 = meet(n2, n2.dot(C), nb, 0, nf, 0);
  ASSERT_LT(nf.dot(P), 0);  // P is behind the face: the block is this tetrahedron
  ASSERT_LT(std::max(Q1.z(), Q2.z()), H);
  const double V = std::abs((P - C).dot((Q1 - C).cross(Q2 - C))) / 6.0;
  EXPECT_NEAR(k.volume, V, kRel * V);
  EXPECT_NEAR(k.loads.joint_area[2], triangle_area(P, Q1, Q2), kRel * V);
  EXPECT_NEAR(k.loads.joint_area[0], triangle_area(C, P, Q1), kRel * V);
  EXPECT_EQ(k.loads.equilibrium.mode, Mode::SlidingOnePlane);
  EXPECT_EQ(k.loads.equilibrium.sliding_faces, (std::vector<int>{2}));
  const double fs = std::tan(d2r(phiB)) / std::tan(d2r(30));
  EXPECT_NEAR(k.loads.equilibrium.fs, fs, kRel * fs);
}

TEST(KeyblockWedge, TraceLengthLimitScalesTheWedge) {
  // Without a crack the wedge is homothetic about the toe in the slope height: a limit L on its longest
  // upper-face trace l scales every length by L / l and the volume by (L / l)^3.
  const JointPlane p[2] = {plane(50, 145, 30), plane(50, 215, 30)};
  SlopeGeometry g;
  g.face_dip = 70.0;
  g.face_dip_direction = 180.0;
  g.height = 20.0;
  const Analysis full = analyze_slope(p, g, Loads{});
  ASSERT_EQ(full.blocks.size(), 1u);
  double l = 0.0;
  for (const BlockFace& f : full.blocks[0].faces)
    if (f.role == FaceRole::Free && f.outward.z() > 1 - 1e-12)
      for (std::size_t i = 0; i < f.polygon.size(); ++i)
        l = std::max(l, (f.polygon[i] - f.polygon[(i + 1) % f.polygon.size()]).norm());
  ASSERT_GT(l, 0.0);
  g.max_trace_length = 0.5 * l;
  const Analysis cut = analyze_slope(p, g, Loads{});
  ASSERT_EQ(cut.blocks.size(), 1u);
  EXPECT_NEAR(cut.blocks[0].volume, full.blocks[0].volume / 8.0, kRel * full.blocks[0].volume);
  // A limit longer than the trace changes nothing.
  g.max_trace_length = 2 * l;
  EXPECT_NEAR(analyze_slope(p, g, Loads{}).blocks[0].volume, full.blocks[0].volume, kRel * full.blocks[0].volume);
}

TEST(KeyblockSinglePlane, SeismicForceAndBoltOnAPlanarSlide) {
  // Planar slide (no water, c = 0) under its weight W, a horizontal seismic force k W out of the slope
  // (along the base's dip direction) and a bolt force T pressing the block onto the base (along the
  // base's downward normal). Resolving normal and parallel to the base (Hoek & Bray):
  //   N = W cos psi - k W sin psi + T,  S = W sin psi + k W cos psi,  FS = N tan(phi) / S.
  const double H = 10.0, psi_f = 70.0, psi_p = 35.0, phi = 40.0, k = 0.12, gamma = 26000.0;
  const JointPlane p[1] = {plane(psi_p, 90.0, phi)};
  SlopeGeometry g;
  g.face_dip = psi_f;
  g.face_dip_direction = 90.0;
  g.height = H;
  g.planes = {0};
  Loads loads;
  loads.unit_weight = gamma;
  loads.seismic_coefficient = k;
  loads.seismic_direction = Vec3::UnitX();  // horizontal, towards 090
  const double W = gamma * 0.5 * H * H * (1 / std::tan(d2r(psi_p)) - 1 / std::tan(d2r(psi_f)));
  const double T = 0.3 * W;
  loads.bolts.push_back({-p[0].normal, T, "", false});  // active: part of the active force
  const Analysis a = analyze_slope(p, g, loads);
  ASSERT_EQ(a.blocks.size(), 1u);
  const double psi = d2r(psi_p);
  const double N = W * std::cos(psi) - k * W * std::sin(psi) + T, S = W * std::sin(psi) + k * W * std::cos(psi);
  const Equilibrium& e = a.blocks[0].loads.equilibrium;
  EXPECT_EQ(e.mode, Mode::SlidingOnePlane);
  EXPECT_NEAR(e.normal_reaction[0], N, kRel * N);
  EXPECT_NEAR(e.driving, S, kRel * S);
  EXPECT_NEAR(e.fs, N * std::tan(d2r(phi)) / S, kRel * e.fs);
}
