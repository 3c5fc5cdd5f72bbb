// Tunnel mode: removable pyramids of a three-set problem and the maximum roof wedge, checked by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "core/orientation.hpp"
#include "keyblock/maximum_blocks.hpp"

using namespace talus;
using namespace talus::keyblock;

namespace {
JointPlane plane(double dip, double dd, double phi) {
  JointPlane p;
  p.normal = normal_from_dip(dip, dd);
  p.friction_angle = phi;
  return p;
}
TunnelGeometry rectangle(double w, double h, double trend) {
  TunnelGeometry t;
  t.trend = trend;
  t.plunge = 0;
  t.section = {{-w / 2, -h / 2}, {w / 2, -h / 2}, {w / 2, h / 2}, {-w / 2, h / 2}};
  return t;
}
}  // namespace

// Three sets of dip 60 and dip directions 0, 120, 240; tunnel horizontal along North, a = (0, 1, 0).
// By hand: n_i = (sin60 sin a_i, sin60 cos a_i, cos60). Three independent planes cut space into 8
// trihedral pyramids, all non-empty. Shi's tunnel theorem: a pyramid gives a removable perimeter block
// iff it contains neither a nor -a. The pyramid containing a has digits from the signs of n_i . a:
// n_1 . a = sin60 > 0 -> 0; n_2 . a = sin60 cos120 < 0 -> 1; n_3 . a = sin60 cos240 < 0 -> 1: "011";
// -a lies in "100". The other six are removable. "111" contains -z (n_i . (-z) = -cos60 < 0 for all i,
// strictly inside): the roof wedge, which falls. "000" contains +z: the floor wedge; under gravity it
// presses on all three faces and no face or edge of it points down, so it is stable.
TEST(KeyblockTunnel, RemovablePyramidsOfThreeSetsByHand) {
  const JointPlane p[3] = {plane(60, 0, 30), plane(60, 120, 30), plane(60, 240, 30)};
  const Analysis a = analyze_tunnel(p, rectangle(6, 5, 0), Loads{});
  ASSERT_EQ(a.surfaces.size(), 3u);
  const SurfacePyramids& per = a.surfaces[0];
  EXPECT_EQ(per.surface.name, "perimeter");
  std::set<std::string> removable;
  for (const Pyramid& py : per.pyramids) {
    EXPECT_FALSE(py.empty) << py.code;
    if (py.removable) removable.insert(py.code);
  }
  EXPECT_EQ(removable, (std::set<std::string>{"000", "001", "010", "101", "110", "111"}));
  for (const Pyramid& py : per.pyramids) {
    if (py.code == "111") {
      EXPECT_EQ(py.equilibrium.mode, Mode::Falling);
    }
    if (py.code == "000") {
      EXPECT_EQ(py.equilibrium.mode, Mode::Stable);
    }
    if (py.code == "011" || py.code == "100") {
      EXPECT_EQ(py.equilibrium.mode, Mode::NotRemovable);
    }
  }
  // End faces: the face ahead (rock at y > 0) releases exactly the pyramids whose every direction
  // points back, y < 0. The edges of "100": it contains -a strictly, so it qualifies; so must every
  // pyramid with all three edges at y < 0 — checked against the extreme rays directly.
  const SurfacePyramids& ahead = a.surfaces[1];
  for (const Pyramid& py : ahead.pyramids) {
    std::vector<Vec3> v = pyramid_normals(p, py.code);
    const std::vector<Vec3> rays = extreme_rays(v);
    const bool all_back =
        !rays.empty() && std::all_of(rays.begin(), rays.end(), [](const Vec3& r) { return r.y() < -1e-9; });
    EXPECT_EQ(py.removable, all_back) << py.code;
  }
  bool has100 = false;
  for (const Pyramid& py : ahead.pyramids)
    if (py.code == "100") has100 = py.removable;
  EXPECT_TRUE(has100);
}

// Maximum roof wedge of "111" in a w x h rectangle, by hand. On a horizontal plane a depth t below the
// apex the three planes (dip 60) trace lines at horizontal distance t cot60 = t / sqrt3 = r from the
// apex's plumb point: an equilateral triangle of inradius r, side 2 sqrt3 r = 2t, area sqrt3 t^2, with
// one edge along E-W at y = r and the opposite vertex at y = -2r. Its extent across the tunnel (x) is
// the side 2t. Unwedge's maximum wedge: the projection along the axis circumscribes the section, so its
// edges pass through the roof corners: 2t = w. Only the roof is seen from the apex, so the wedge is the
// tetrahedron of height t = w/2 over that triangle: V = sqrt3 t^3 / 3 = sqrt3 w^3 / 24.
TEST(KeyblockTunnel, MaximumRoofWedgeByHand) {
  const JointPlane p[3] = {plane(60, 0, 30), plane(60, 120, 30), plane(60, 240, 30)};
  const double w = 6.0, gamma = 27000.0;
  Loads loads;
  loads.unit_weight = gamma;
  const Analysis a = analyze_tunnel(p, rectangle(w, 5.0, 0), loads);
  const KeyBlock* roof = nullptr;
  for (const KeyBlock& b : a.blocks)
    if (b.code == "111" && b.free_surface == "roof") roof = &b;
  ASSERT_NE(roof, nullptr);
  const double t = w / 2, V = std::sqrt(3.0) * t * t * t / 3.0;
  EXPECT_NEAR(roof->volume, V, 1e-9 * V);
  EXPECT_NEAR(roof->loads.weight, gamma * V, 1e-9 * gamma * V);
  EXPECT_EQ(roof->loads.equilibrium.mode, Mode::Falling);
  EXPECT_EQ(roof->loads.equilibrium.fs, 0.0);
  // Each joint face is a triangle (apex and one edge of the base): area = (1/2) side * slant height,
  // slant height = r / cos60 = 2r.
  const double r = t / std::sqrt(3.0), face = 0.5 * 2 * t * 2 * r;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(roof->loads.joint_area[i], face, 1e-9 * face);

  // A bolt pattern holding the roof, vertical bolts of total capacity T: active (tensioned anchors, part of
  // the active force) 1.5 W make it stable (Goodman & Shi); passive (grouted, Unwedge's resisting side) the
  // wedge still falls, with FS = T / W, also below W (0.6 W: FS 0.6, the margin an active bolt hides).
  Loads bolted = loads;
  bolted.bolts.push_back({Vec3::UnitZ(), 1.5 * gamma * V, "roof", false});
  const Analysis b = analyze_tunnel(p, rectangle(w, 5.0, 0), bolted);
  for (const double ratio : {0.6, 1.5}) {
    Loads passive = loads;
    passive.bolts.push_back({Vec3::UnitZ(), ratio * gamma * V, "roof", true});
    const Analysis c = analyze_tunnel(p, rectangle(w, 5.0, 0), passive);
    for (const KeyBlock& k : c.blocks)
      if (k.code == roof->code && k.free_surface == "roof") {
        EXPECT_EQ(k.loads.equilibrium.mode, Mode::Falling);
        EXPECT_NEAR(k.loads.equilibrium.fs, ratio, 1e-9);
      }
  }
  for (const KeyBlock& k : b.blocks) {
    if (k.code == "111") {
      EXPECT_EQ(k.loads.equilibrium.mode, Mode::Stable);
    }
    if (k.free_surface == "floor") {  // bolts only on the roof
      EXPECT_NEAR(k.loads.active.z(), -k.loads.weight, 1e-9 * k.loads.weight);
    }
  }
  // Every perimeter block lies outside the tunnel: its pieces are on the rock side of the section.
  for (const KeyBlock& k : a.blocks)
    for (const ConvexCell& c : k.pieces)
      for (const Vec3& v : c.shape.vertices()) {
        if (k.free_surface.rfind("end_", 0) == 0) continue;
        const bool inside = std::abs(v.x()) < w / 2 - 1e-6 && std::abs(v.z()) < 2.5 - 1e-6;
        EXPECT_FALSE(inside) << k.free_surface << " " << k.code;
      }
}

TEST(KeyblockTunnel, EndWedgeFitsTheSection) {
  // The wedge on the face ahead is a tetrahedron whose trace on the face must fit in the section; its
  // largest size touches the section boundary: every trace vertex lies inside the section, and at
  // least one lies on its boundary (the bisection stops within 1e-13 relative).
  const JointPlane p[3] = {plane(60, 0, 30), plane(60, 120, 30), plane(60, 240, 30)};
  const double w = 6.0, h = 5.0;
  const Analysis a = analyze_tunnel(p, rectangle(w, h, 0), Loads{});
  int ends = 0;
  for (const KeyBlock& k : a.blocks) {
    if (k.free_surface != "end_ahead") continue;
    ++ends;
    double on_boundary = 1e9;
    for (const BlockFace& f : k.faces) {
      if (f.role != FaceRole::Free) continue;
      for (const Vec3& v : f.polygon) {
        EXPECT_NEAR(v.y(), 0.0, 1e-9);
        EXPECT_LE(std::abs(v.x()), w / 2 + 1e-6);
        EXPECT_LE(std::abs(v.z()), h / 2 + 1e-6);
        on_boundary = std::min({on_boundary, w / 2 - std::abs(v.x()), h / 2 - std::abs(v.z())});
      }
    }
    EXPECT_LT(on_boundary, 1e-6);
    EXPECT_GT(k.volume, 0.0);
  }
  EXPECT_GT(ends, 0);
}

TEST(KeyblockTunnel, BadInput) {
  const JointPlane p[3] = {plane(60, 0, 30), plane(60, 120, 30), plane(60, 240, 30)};
  TunnelGeometry t = rectangle(6, 5, 0);
  t.section = {{0, 0}, {1, 0}};
  EXPECT_THROW(analyze_tunnel(p, t, Loads{}), InputError);
  t.section = {{0, 0}, {2, 0}, {1, 0.2}, {2, 2}, {0, 2}};  // not convex at vertex 2
  EXPECT_NE(section_problem(t.section).find("not convex"), std::string::npos);
  t.section = {{0, 0}, {1, 1}, {2, 2}};
  EXPECT_NE(section_problem(t.section).find("no area"), std::string::npos);
  EXPECT_THROW(analyze_tunnel(std::span<const JointPlane>(p, 2), rectangle(6, 5, 0), Loads{}), InputError);
  // Either orientation of a convex section is accepted.
  TunnelGeometry cw = rectangle(6, 5, 0);
  std::reverse(cw.section.begin(), cw.section.end());
  EXPECT_EQ(section_problem(cw.section), "");
  EXPECT_EQ(analyze_tunnel(p, cw, Loads{}).blocks.size(), analyze_tunnel(p, rectangle(6, 5, 0), Loads{}).blocks.size());
}

// In a circular section (a 48-gon) every removable perimeter pyramid of three generic sets gives a
// wedge (the projection of a pointed pyramid that contains neither axis direction is a 2D cone of less
// than 180 deg, which always circumscribes a circle from outside it), and every wedge lies in the rock:
// no vertex of any piece is strictly inside the section.
TEST(KeyblockTunnel, CircularSectionGivesAWedgeForEveryRemovablePyramid) {
  const JointPlane p[3] = {plane(70, 20, 30), plane(45, 145, 30), plane(80, 260, 30)};
  TunnelGeometry t;
  t.trend = 35;
  t.plunge = 5;
  const int n = 48;
  const double R = 4.0;
  for (int k = 0; k < n; ++k) t.section.emplace_back(R * std::cos(2 * kPi * k / n), R * std::sin(2 * kPi * k / n));
  const Analysis a = analyze_tunnel(p, t, Loads{});
  int removable = 0, perimeter_blocks = 0;
  for (const Pyramid& py : a.surfaces[0].pyramids) removable += py.removable;
  const double apothem = R * std::cos(kPi / n);
  const Vec3 axis = line_from_trend_plunge(t.trend, t.plunge);
  for (const KeyBlock& k : a.blocks) {
    if (k.free_surface.rfind("end_", 0) == 0) continue;
    ++perimeter_blocks;
    EXPECT_GT(k.volume, 0.0);
    for (const ConvexCell& c : k.pieces)
      for (const Vec3& v : c.shape.vertices()) {
        const double dist = (v - v.dot(axis) * axis).norm();  // distance from the axis
        EXPECT_GE(dist, apothem - 1e-6) << k.free_surface << " " << k.code;
      }
  }
  EXPECT_EQ(removable, 6);
  EXPECT_EQ(perimeter_blocks, removable);
}
