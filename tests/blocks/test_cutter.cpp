// The cutter: block counts derived independently, volume conservation, validity (exact check),
// degenerate planes, finite fractures, persistence, excavation and slope volumes, statistics of the
// stochastic generators, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "blocks/cutter.hpp"
#include "blocks/polygon.hpp"
#include "core/error.hpp"
#include "core/orientation.hpp"
#include "exact_check.hpp"

namespace talus::blocks {
namespace {

JointSetSettings joint_set(double dip, double dd, double spacing, Vec3 origin) {
  JointSetSettings j;
  j.dip = dip;
  j.dip_direction = dd;
  j.spacing = spacing;
  j.origin = origin;
  return j;
}

ModelSettings box_model(Vec3 max, Vec3 min = Vec3::Zero()) {
  ModelSettings s;
  s.domain.min = min;
  s.domain.max = max;
  // Counting tests need every cut: no sliver rule.
  s.cut.min_volume = 0.0;
  s.cut.max_aspect = std::numeric_limits<double>::infinity();
  return s;
}

double total_volume(const Model& m) {
  double v = 0.0;
  for (const Polyhedron& b : m.blocks) v += b.volume();
  return v;
}

void expect_all_valid(const Model& m) {
  for (std::size_t i = 0; i < m.blocks.size(); ++i) {
    ASSERT_EQ(m.blocks[i].validate(m.tolerance), "") << "block " << i;
    ASSERT_EQ(test::exact_check(m.blocks[i], m.tolerance), "") << "block " << i;
  }
}

TEST(Cut, OrthogonalSetsExactCount) {
  // Planes at 0.5 + k (x, y) and 0.5 + 2k (z) inside a 10 m cube: 10, 10 and 5 planes -> 11 x 11 x 6 blocks.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  s.joint_sets = {joint_set(90, 90, 1, Vec3::Constant(0.5)), joint_set(90, 0, 1, Vec3::Constant(0.5)),
                  joint_set(0, 0, 2, Vec3::Constant(0.5))};
  const Model m = cut(s, 1);
  EXPECT_EQ(m.blocks.size(), 11u * 11u * 6u);
  EXPECT_NEAR(total_volume(m), 1000.0, 1e-10 * 1000.0);
  expect_all_valid(m);
  for (const Polyhedron& b : m.blocks) EXPECT_EQ(b.faces().size(), 6u);
}

TEST(Cut, PlanesThroughDomainFacesAndVerticesDoNotCut) {
  // Origin 0: planes at 0, 1, ..., 10; those at 0 and 10 coincide with the domain faces -> 10 x 10 x 5.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  s.joint_sets = {joint_set(90, 90, 1, Vec3::Zero()), joint_set(90, 0, 1, Vec3::Zero()),
                  joint_set(0, 0, 2, Vec3::Zero())};
  const Model m = cut(s, 1);
  EXPECT_EQ(m.blocks.size(), 500u);
  expect_all_valid(m);
  // Every block vertex is shared by the grid: vertices of each block are exactly 8 grid points.
  for (const Polyhedron& b : m.blocks) EXPECT_EQ(b.vertices().size(), 8u);
}

// Number of cells of an arrangement of planes in general position inside a convex region:
// adding plane k splits as many cells as the pieces of (region ∩ plane k) cut by the earlier planes,
// which is 1 + (lines of earlier planes crossing it) + (earlier pairs meeting on it inside the region).
// So cells = 1 + P + L + T with P planes, L pairwise lines and T triple points meeting the region's interior.
std::size_t arrangement_cells(const std::vector<Plane>& planes, const Vec3& lo, const Vec3& hi) {
  auto inside = [&](const Vec3& x) { return ((x - lo).array() > 0).all() && ((hi - x).array() > 0).all(); };
  auto plane_hits_box = [&](const Plane& p) {
    double a = 1e300, b = -1e300;
    for (int c = 0; c < 8; ++c) {
      const Vec3 x(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y(), c & 4 ? hi.z() : lo.z());
      a = std::min(a, p.signed_distance(x));
      b = std::max(b, p.signed_distance(x));
    }
    return a < 0 && b > 0;
  };
  auto line_hits_box = [&](const Plane& p, const Plane& q) {
    const Vec3 dir = p.normal.cross(q.normal);
    if (dir.norm() < 1e-12) return false;
    Mat3 A;
    A.row(0) = p.normal;
    A.row(1) = q.normal;
    A.row(2) = dir;
    const Vec3 x0 = A.inverse() * Vec3(p.offset, q.offset, 0.0);
    double t0 = -1e300, t1 = 1e300;  // slab clipping of x0 + t dir
    for (int k = 0; k < 3; ++k) {
      if (std::abs(dir[k]) < 1e-15) {
        if (x0[k] <= lo[k] || x0[k] >= hi[k]) return false;
        continue;
      }
      double a = (lo[k] - x0[k]) / dir[k], b = (hi[k] - x0[k]) / dir[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
    }
    return t0 < t1;
  };
  std::size_t cells = 1;
  const std::size_t n = planes.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (plane_hits_box(planes[i])) ++cells;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (line_hits_box(planes[i], planes[j])) ++cells;
      for (std::size_t k = j + 1; k < n; ++k) {
        Mat3 A;
        A.row(0) = planes[i].normal;
        A.row(1) = planes[j].normal;
        A.row(2) = planes[k].normal;
        if (std::abs(A.determinant()) < 1e-12) continue;
        if (inside(A.inverse() * Vec3(planes[i].offset, planes[j].offset, planes[k].offset))) ++cells;
      }
    }
  }
  return cells;
}

TEST(Cut, ObliquePersistentSetsCountMatchesArrangementFormula) {
  const Vec3 hi(10, 8, 6);
  ModelSettings s = box_model(hi);
  s.joint_sets = {joint_set(35, 20, 1.7, Vec3(0.31, 0.17, 0.23)), joint_set(70, 140, 2.3, Vec3(0.13, 0.41, 0.07)),
                  joint_set(80, 260, 1.9, Vec3(0.29, 0.11, 0.37))};
  const Model m = cut(s, 1);
  std::vector<Plane> planes;
  for (const Fracture& f : m.fractures) planes.push_back(f.plane);
  // The generated planes are the set planes: offsets n.origin + k spacing.
  for (const Fracture& f : m.fractures) {
    const JointSetSettings& js = s.joint_sets[f.joint_set];
    const Vec3 n = normal_from_dip(js.dip, js.dip_direction);
    const double k = (f.plane.offset - n.dot(js.origin)) / js.spacing;
    EXPECT_NEAR(k, std::round(k), 1e-9);
    EXPECT_LT((f.plane.normal - n).norm(), 1e-15);
  }
  const std::size_t expected = arrangement_cells(planes, Vec3::Zero(), hi);
  EXPECT_GT(expected, 150u);
  EXPECT_EQ(m.blocks.size(), expected);
  EXPECT_NEAR(total_volume(m), hi.prod(), 1e-10 * hi.prod());
  expect_all_valid(m);
}

TEST(Cut, ManyPlanesThroughOneLine) {
  // 12 vertical planes through the vertical line x = y = 5: 24 wedges meeting on the line.
  ModelSettings s = box_model(Vec3(10, 10, 4));
  for (int k = 0; k < 12; ++k) {
    FractureSettings f;
    f.center = Vec3(5, 5, 2);
    f.dip = 90;
    f.dip_direction = 15.0 * k + 7.0;
    f.radius = std::numeric_limits<double>::infinity();
    s.fractures.push_back(f);
  }
  const Model m = cut(s, 1);
  EXPECT_EQ(m.blocks.size(), 24u);
  EXPECT_NEAR(total_volume(m), 400.0, 1e-10 * 400.0);
  expect_all_valid(m);
  // Vertices on the line are shared exactly: each wedge has the two line points (5,5,0), (5,5,4) within tol.
  for (const Polyhedron& b : m.blocks) {
    int on_line = 0;
    for (const Vec3& v : b.vertices()) on_line += (Vec3(v.x(), v.y(), 0) - Vec3(5, 5, 0)).norm() <= m.tolerance;
    EXPECT_EQ(on_line, 2);
  }
}

TEST(Cut, NearlyParallelPlanesGiveNoSliver) {
  // Two planes through the same line 1e-9 rad apart: the second one is within the tolerance
  // (1e-9 x diagonal ~ 1.7e-8 m) of every vertex of the first cut, so it cuts nothing.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  FractureSettings f;
  f.center = Vec3(5, 5, 5);
  f.dip = 30;
  f.dip_direction = 0;
  f.radius = std::numeric_limits<double>::infinity();
  s.fractures = {f, f};
  s.fractures[1].dip = 30 + rad2deg(1e-9);
  s.cut = CutSettings{};  // default sliver rule
  const Model m = cut(s, 1);
  EXPECT_EQ(m.blocks.size(), 2u);
  EXPECT_EQ(m.stats.slivers_reported, 0);
  expect_all_valid(m);
  // 1e-6 rad apart: the second plane makes wedges up to ~5e-6 m thick, far above the tolerance but
  // slivers by aspect ratio: the cuts are skipped (merged) and counted.
  s.fractures[1].dip = 30 + rad2deg(1e-6);
  const Model m2 = cut(s, 1);
  EXPECT_EQ(m2.blocks.size(), 2u);
  EXPECT_EQ(m2.stats.slivers_merged, 2);
  EXPECT_EQ(m2.stats.slivers_reported, 0);
  expect_all_valid(m2);
  // With SliverAction::Report the wedges are kept and reported, never silently.
  s.cut.sliver_action = SliverAction::Report;
  const Model m3 = cut(s, 1);
  EXPECT_EQ(m3.blocks.size(), 4u);
  EXPECT_EQ(m3.stats.slivers_reported, 2);
  EXPECT_EQ(m3.stats.sliver_blocks.size(), 2u);
  expect_all_valid(m3);
}

TEST(Cut, CrossingsWithinTheToleranceOfEachOtherAreOneVertex) {
  // Fuzz finding 15 (docs/reliability.md): a plane through the bottom face dipping 0.0014 deg (it rises
  // 0.25 mm across the box) and planes of 45 and 15 deg through the same point; slivers reported, not
  // merged. The 15 deg plane crossed the edges that the 45 deg plane makes with the bottom face and with
  // the nearly parallel plane 1.47e-8 m apart, inside the model tolerance (1.65e-8 m): three blocks had
  // two vertices that validate() takes as one. Such crossings are now one vertex (blocks::split).
  ModelSettings s;
  s.domain.max = Vec3(10.53921568627451, 10.53921568627451, 7.179789425497825);
  s.cut.sliver_action = SliverAction::Report;
  const Vec3 c(3.9522058823529411, 0.65870098039215685, 0.0);
  const double inf = std::numeric_limits<double>::infinity();
  const auto plane = [&](Vec3 center, double dip, double dip_direction, double radius) {
    FractureSettings f;
    f.center = center;
    f.dip = dip;
    f.dip_direction = dip_direction;
    f.radius = radius;
    s.fractures.push_back(f);
  };
  plane(c, 0.0013733119707026778, 11.3050928377203, inf);
  plane(c + Vec3(0, 0, 0.44873683909361406), 45.000686655985348, 120, inf);
  plane(c, 15, 11.321572564888989, inf);
  plane(c, 1.7592126344701304, 15, 0.05);
  for (int k = 0; k < 4; ++k) plane(Vec3::Zero(), 0, 0, 0.05);
  const Model m = cut(s, 1);
  EXPECT_NEAR(m.tolerance, 1.65e-8, 0.01e-8);
  EXPECT_EQ(m.blocks.size(), 10u);
  expect_all_valid(m);
  double volume = 0.0;
  for (const Polyhedron& b : m.blocks) volume += b.volume();
  // Faces may be off their planes by up to the tolerance (docs/blocks.md): bound tolerance x the box's
  // surface (about 9e-6 m^3, 1.1e-8 of the box); measured -1.2e-12 relative, 10 blocks (11 before: a
  // 3.5e-14 m^3 sliver between the bottom face and the nearly parallel plane, left flat by the merged
  // crossing, is no cut; its volume stays with the block it was cut from).
  const Vec3 e = s.domain.max;
  std::printf("%zu blocks, volume %.3e relative to the box\n", m.blocks.size(), (volume - e.prod()) / e.prod());
  EXPECT_NEAR(volume, e.prod(), m.tolerance * 2.0 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()));
}

TEST(Cut, SingleDiscInsideBox) {
  // Documented rule: a disc cuts every block it meets fully through along its plane; the cut faces
  // record fracture_fraction = (area of the face inside the disc) / (face area).
  ModelSettings s = box_model(Vec3(10, 10, 10));
  FractureSettings d;
  d.center = Vec3(5, 5, 5);
  d.radius = 2.0;
  s.fractures = {d};
  const Model m = cut(s, 1);
  ASSERT_EQ(m.blocks.size(), 2u);
  expect_all_valid(m);
  int fracture_faces = 0;
  for (const Polyhedron& b : m.blocks)
    for (const Face& f : b.faces())
      if (f.origin == FaceOrigin::Fracture) {
        ++fracture_faces;
        EXPECT_EQ(f.fracture, 0);
        EXPECT_NEAR(f.fracture_fraction, kPi * 4.0 / 100.0, 1e-12);  // pi r^2 / (10 m x 10 m)
      }
  EXPECT_EQ(fracture_faces, 2);
}

TEST(Cut, DiscCutsOnlyBlocksItMeetsWithPartialFractions) {
  // A joint x = 6 first, then a horizontal disc (5,5,5) r = 2 crossing it: both blocks are cut; the
  // left faces (6 x 10 m) hold the disc minus the segment beyond x = 6, the right faces (4 x 10) the
  // segment r^2 acos(d/r) - d sqrt(r^2 - d^2), d = 1. A second disc in the right block only cuts it.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  FractureSettings j;
  j.center = Vec3(6, 0, 0);
  j.dip = 90;
  j.dip_direction = 90;
  j.radius = std::numeric_limits<double>::infinity();
  FractureSettings d;
  d.center = Vec3(5, 5, 5);
  d.radius = 2.0;
  FractureSettings d2;
  d2.center = Vec3(8, 5, 2);
  d2.radius = 1.0;
  s.fractures = {j, d, d2};
  const Model m = cut(s, 1);
  ASSERT_EQ(m.blocks.size(), 5u);  // left: 2, right: 3 (z = 5 and z = 2 in the right block)
  expect_all_valid(m);
  const double seg = 4.0 * std::acos(0.5) - std::sqrt(3.0);
  int checked = 0;
  for (const Polyhedron& b : m.blocks)
    for (int f = 0; f < int(b.faces().size()); ++f) {
      const Face& face = b.faces()[f];
      if (face.fracture == 1) {
        const bool left = b.face_centroid(f).x() < 6;
        EXPECT_NEAR(face.fracture_fraction, left ? (4 * kPi - seg) / 60.0 : seg / 40.0, 1e-12);
        ++checked;
      } else if (face.fracture == 2) {
        EXPECT_NEAR(face.fracture_fraction, kPi / 40.0, 1e-12);
        ++checked;
      }
    }
  EXPECT_EQ(checked, 6);
}

TEST(Cut, PersistencePatchesGiveTheFractureFraction) {
  // Persistence 0.36 with 1 m cells aligned with a 10 x 10 m face: each cell holds a 0.6 x 0.6 m patch
  // fully inside it, so every joint face is open over exactly 36 % of its area.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  JointSetSettings js = joint_set(0, 0, 2.5, Vec3(0, 0, 1.25));
  js.persistence = 0.36;
  js.patch_size = 1.0;
  s.joint_sets = {js};
  const Model m = cut(s, 7);
  ASSERT_EQ(m.blocks.size(), 5u);  // planes at z = 1.25, 3.75, 6.25, 8.75
  int faces = 0;
  for (const Polyhedron& b : m.blocks)
    for (const Face& f : b.faces())
      if (f.origin == FaceOrigin::Fracture) {
        EXPECT_NEAR(f.fracture_fraction, 0.36, 1e-12);
        ++faces;
      }
  EXPECT_EQ(faces, 8);
  // Cut by a vertical set too: faces now cover partial cells; the area-weighted mean stays 0.36
  // because the vertical planes x = 5 fall on cell boundaries.
  s.joint_sets.push_back(joint_set(90, 90, 5, Vec3::Zero()));
  const Model m2 = cut(s, 7);
  double open = 0, area = 0;
  for (const Polyhedron& b : m2.blocks)
    for (int f = 0; f < int(b.faces().size()); ++f)
      if (b.faces()[f].origin == FaceOrigin::Fracture && m2.fractures[b.faces()[f].fracture].joint_set == 0) {
        open += b.faces()[f].fracture_fraction * b.face_area(f);
        area += b.face_area(f);
      }
  EXPECT_NEAR(area, 8 * 100.0, 1e-9);
  EXPECT_NEAR(open / area, 0.36, 1e-12);
}

TEST(Cut, VolumeConservedOnRandomDfn) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ModelSettings s = box_model(Vec3(20, 15, 10));
    s.cut = CutSettings{};
    s.joint_sets = {joint_set(60, 30, 3.0, Vec3::Zero())};
    s.joint_sets[0].fisher_k = 50;
    DfnSettings dfn;
    dfn.p32 = 0.3;
    dfn.radius_min = 1.0;
    dfn.radius_max = 8.0;
    dfn.exponent = 2.5;
    s.dfn = {dfn};
    const Model m = cut(s, seed);
    EXPECT_GT(m.blocks.size(), 20u);
    EXPECT_NEAR(total_volume(m), 3000.0, 1e-10 * 3000.0) << seed;
    EXPECT_NEAR(m.stats.volume_total, 3000.0, 1e-10 * 3000.0);
    expect_all_valid(m);
  }
}

TEST(Cut, ReproducibleFromSeed) {
  ModelSettings s = box_model(Vec3(20, 20, 20));
  DfnSettings dfn;
  dfn.p32 = 0.2;
  s.dfn = {dfn};
  const Model a = cut(s, 42), b = cut(s, 42), c = cut(s, 43);
  ASSERT_EQ(a.fractures.size(), b.fractures.size());
  for (std::size_t i = 0; i < a.fractures.size(); ++i) EXPECT_EQ(a.fractures[i].center, b.fractures[i].center);
  EXPECT_EQ(a.blocks.size(), b.blocks.size());
  EXPECT_TRUE(a.fractures.size() != c.fractures.size() || a.fractures[0].center != c.fractures[0].center);
}

TEST(Cut, TunnelVolumeAndSurfaceAgainstClosedForms) {
  // Circular tunnel along y (trend 0, plunge 0) of radius 3 as 16 sides through a 20 x 10 x 20 box:
  // excavated volume = (N/2) r^2 sin(2 pi / N) x 10 m; excavation surface = N 2 r sin(pi / N) x 10 m.
  ModelSettings s = box_model(Vec3(20, 10, 20));
  s.domain.type = "tunnel";
  TunnelSettings t;
  t.center = Vec3(10, 5, 10);
  t.radius = 3.0;
  t.sides = 16;
  s.domain.tunnel = t;
  s.joint_sets = {joint_set(50, 70, 2.0, Vec3(0.3, 0.2, 0.1))};
  const Model m = cut(s, 1);
  const double area = 8.0 * 9.0 * std::sin(2 * kPi / 16);
  EXPECT_NEAR(m.stats.excavated_volume, area * 10.0, 1e-10 * area * 10.0);
  EXPECT_NEAR(total_volume(m), 4000.0 - area * 10.0, 1e-10 * 4000.0);
  double surface = 0.0;
  for (const Polyhedron& b : m.blocks)
    for (int f = 0; f < int(b.faces().size()); ++f)
      if (b.faces()[f].origin == FaceOrigin::Excavation) surface += b.face_area(f);
  EXPECT_NEAR(surface, 16 * 6.0 * std::sin(kPi / 16) * 10.0, 1e-9 * surface);
  expect_all_valid(m);
  // No block centroid inside the tunnel.
  for (const Polyhedron& b : m.blocks) {
    const Vec3 c = b.mass_properties().centroid;
    EXPECT_GT(std::hypot(c.x() - 10, c.z() - 10), 3.0 * std::cos(kPi / 16) - 1e-9);
  }
}

TEST(Cut, HorseshoeAndRectangleTunnelVolumes) {
  // Horseshoe: floor 2 m below the arch centre, r = 2.5, 12 arch sides: area = 2 r h + (N/2) r^2 sin(pi/N).
  // Along y the volume is area x 10 m; along an oblique axis a (trend 20, plunge 10) leaving the box
  // through the faces y = 0 and y = 10 only, Cavalieri's principle gives area x 10 / |a_y|.
  ModelSettings s = box_model(Vec3(20, 10, 20));
  s.domain.type = "tunnel";
  TunnelSettings t;
  t.shape = TunnelShape::Horseshoe;
  t.center = Vec3(10, 5, 10);
  t.radius = 2.5;
  t.height = 2.0;
  t.sides = 12;
  s.domain.tunnel = t;
  const Model m = cut(s, 1);
  const double area = 2 * 2.5 * 2.0 + 6.0 * 6.25 * std::sin(kPi / 12);
  EXPECT_NEAR(m.stats.excavated_volume, area * 10.0, 1e-10 * area * 10.0);
  EXPECT_NEAR(total_volume(m) + m.stats.excavated_volume, 4000.0, 1e-10 * 4000.0);
  expect_all_valid(m);
  t.trend = 20;
  t.plunge = 10;
  s.domain.tunnel = t;
  const Model o = cut(s, 1);
  const double ay = std::cos(deg2rad(10.0)) * std::cos(deg2rad(20.0));
  EXPECT_NEAR(o.stats.excavated_volume, area * 10.0 / ay, 1e-10 * area * 10.0 / ay);
  EXPECT_NEAR(total_volume(o) + o.stats.excavated_volume, 4000.0, 1e-10 * 4000.0);
  expect_all_valid(o);
  t.trend = 0;
  t.plunge = 0;
  t.shape = TunnelShape::Rectangle;
  t.width = 4.0;
  t.height = 3.0;
  s.domain.tunnel = t;
  const Model r = cut(s, 1);
  EXPECT_NEAR(r.stats.excavated_volume, 120.0, 1e-10 * 120.0);
  expect_all_valid(r);
}

TEST(Cut, SlopeVolumeAgainstClosedForm) {
  // Box 100 x 10 x 50, face dip 45 towards east through (50, 0, 0): x + z <= 50; upper face z = 40.
  // Rock cross-section: int_0^40 (50 - z) dz = 1200 m^2 -> 12000 m^3. With a toe floor at z = 10:
  // 100 x 10 + int_10^40 (50 - z) dz = 1000 + 750 = 1750 m^2 -> 17500 m^3.
  ModelSettings s = box_model(Vec3(100, 10, 50));
  s.domain.type = "slope";
  s.domain.face_dip = 45;
  s.domain.face_dip_direction = 90;
  s.domain.face_point = Vec3(50, 0, 0);
  s.domain.upper_point = Vec3(0, 0, 40);
  const Model m = cut(s, 1);
  EXPECT_NEAR(total_volume(m), 12000.0, 1e-10 * 12000.0);
  EXPECT_NEAR(m.stats.intact_volume, 12000.0, 1e-10 * 12000.0);
  s.domain.toe_elevation = 10.0;
  s.joint_sets = {joint_set(90, 90, 7.0, Vec3(1, 0, 0))};
  const Model t = cut(s, 1);
  EXPECT_NEAR(t.stats.intact_volume, 17500.0, 1e-10 * 17500.0);
  EXPECT_NEAR(total_volume(t), 17500.0, 1e-10 * 17500.0);
  expect_all_valid(t);
  // No rock in the air wedge: x + z > 50 and z > 10 at no block centroid.
  for (const Polyhedron& b : t.blocks) {
    const Vec3 c = b.mass_properties().centroid;
    EXPECT_FALSE(c.x() + c.z() > 50 + 1e-9 && c.z() > 10 + 1e-9);
  }
}

TEST(Cut, NonConvexPrismIsDecomposedIntoConvexBlocks) {
  // L-shaped section in the x-z plane (area 100 - 36 = 64 m^2) swept 5 m along y.
  ModelSettings s = box_model(Vec3::Ones());
  s.domain.type = "prism";
  s.domain.section = {Vec3(0, 0, 0), Vec3(10, 0, 0), Vec3(10, 0, 4), Vec3(4, 0, 4), Vec3(4, 0, 10), Vec3(0, 0, 10)};
  s.domain.extrusion = Vec3(0, 5, 0);
  const Model m = cut(s, 1);
  EXPECT_GE(m.blocks.size(), 2u);
  EXPECT_NEAR(total_volume(m), 320.0, 1e-10 * 320.0);
  expect_all_valid(m);
  double construction = 0.0;
  for (const Polyhedron& b : m.blocks)
    for (int f = 0; f < int(b.faces().size()); ++f)
      if (b.faces()[f].origin == FaceOrigin::Construction) {
        construction += b.face_area(f);
        EXPECT_EQ(b.faces()[f].fracture_fraction, 0.0);
      }
  EXPECT_GT(construction, 0.0);  // the two parts are bonded along a construction face pair
}

TEST(Generate, FisherScatterMeanCosine) {
  // Fisher: E[cos theta] = coth(k) - 1/k; sd of cos theta <= 1/k here; 4 standard errors.
  ModelSettings s = box_model(Vec3(100, 100, 100));
  JointSetSettings js = joint_set(30, 120, 0.05, Vec3::Zero());
  js.fisher_k = 20;
  s.joint_sets = {js};
  const std::vector<Fracture> f = generate_fractures(s, 5);
  ASSERT_GT(f.size(), 2000u);
  const Vec3 m = normal_from_dip(30, 120);
  double sum = 0, sum2 = 0;
  for (const Fracture& x : f) {
    const double c = x.plane.normal.dot(m);
    sum += c;
    sum2 += c * c;
  }
  const double n = double(f.size()), mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0 / std::tanh(20.0) - 1.0 / 20.0, 4 * sd / std::sqrt(n));
}

TEST(Generate, SpacingDistributionsHaveTheRequestedMean) {
  for (SpacingDistribution dist : {SpacingDistribution::Exponential, SpacingDistribution::Lognormal}) {
    ModelSettings s = box_model(Vec3(1, 1, 2000));
    JointSetSettings js = joint_set(0, 0, 0.5, Vec3(0, 0, 1000));
    js.spacing_distribution = dist;
    s.joint_sets = {js};
    const std::vector<Fracture> f = generate_fractures(s, 11);
    const double n = double(f.size()) - 1;
    const double mean_gap = (f.back().plane.offset - f.front().plane.offset) / n;
    // Gap sd = mean (exponential) or mean / 2 (lognormal default): 4 standard errors of the mean.
    EXPECT_NEAR(mean_gap, 0.5, 4 * 0.5 / std::sqrt(n)) << int(dist);
    for (std::size_t i = 1; i < f.size(); ++i) EXPECT_GT(f[i].plane.offset, f[i - 1].plane.offset);
  }
}

TEST(Generate, DfnIntensityMatchesP32) {
  // Total disc area / region volume estimates P32; with N discs its relative sd is about
  // sqrt((1 + CV^2(area)) / N): 4 of them.
  ModelSettings s = box_model(Vec3(100, 100, 100));
  DfnSettings d;
  d.p32 = 0.05;
  d.radius_distribution = RadiusDistribution::Lognormal;
  d.radius_mean = 3.0;
  d.radius_sd = 1.0;
  s.dfn = {d};
  const std::vector<Fracture> f = generate_fractures(s, 3);
  double area = 0, area2 = 0;
  for (const Fracture& x : f) {
    EXPECT_EQ(x.shape, FractureShape::Disc);
    EXPECT_TRUE(((x.center.array() >= 0) && (x.center.array() <= 100)).all());
    const double a = kPi * x.radius * x.radius;
    area += a;
    area2 += a * a;
  }
  const double n = double(f.size()), mean = area / n, cv2 = area2 / n / (mean * mean) - 1;
  EXPECT_NEAR(area / 1e6, 0.05, 4 * 0.05 * std::sqrt((1 + cv2) / n));
}

TEST(Cut, BadInputThrowsInputError) {
  ModelSettings s = box_model(Vec3(10, 10, 10));
  s.domain.max = Vec3(10, 0, 10);
  EXPECT_THROW(cut(s, 1), InputError);
  s = box_model(Vec3(10, 10, 10));
  s.joint_sets = {joint_set(10, 10, 0.0, Vec3::Zero())};
  try {
    cut(s, 1);
    FAIL() << "zero spacing accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "joint_set[0].spacing");
  }
  s.joint_sets[0].spacing = 1.0;
  s.joint_sets[0].persistence = 0.0;
  EXPECT_THROW(cut(s, 1), InputError);
  s = box_model(Vec3(10, 10, 10));
  s.domain.type = "sphere";
  EXPECT_THROW(cut(s, 1), InputError);
  s = box_model(Vec3(10, 10, 10));
  s.domain.type = "prism";
  s.domain.section = {Vec3(0, 0, 0), Vec3(1, 0, 1), Vec3(1, 0, 0), Vec3(0, 0, 1)};  // bow tie
  EXPECT_THROW(cut(s, 1), InputError);
}

}  // namespace
}  // namespace talus::blocks

namespace talus::blocks {
namespace {

TEST(Cut, PolygonFractureFractionAndFaceIds) {
  // A horizontal triangle (0,0)-(4,0)-(0,4) at z = 5 in a 10 m cube, after a joint x = 2: left faces
  // (2 x 10 m) hold the part x < 2 of the triangle (8 - 2 = 6 m^2: the triangle minus the small one
  // beyond x = 2 with legs 2), right faces (8 x 10) hold 2 m^2.
  ModelSettings s = box_model(Vec3(10, 10, 10));
  s.joint_sets = {joint_set(90, 90, 100.0, Vec3(2, 0, 0))};
  FractureSettings f;
  f.polygon = {Vec3(0, 0, 5), Vec3(4, 0, 5), Vec3(0, 4, 5)};
  s.fractures = {f};
  const Model m = cut(s, 1);
  ASSERT_EQ(m.blocks.size(), 4u);
  expect_all_valid(m);
  int seen = 0;
  for (const Polyhedron& b : m.blocks)
    for (int k = 0; k < int(b.faces().size()); ++k) {
      const Face& face = b.faces()[k];
      if (face.origin != FaceOrigin::Fracture) continue;
      ASSERT_GE(face.fracture, 0);
      ASSERT_LT(face.fracture, int(m.fractures.size()));
      const Fracture& fr = m.fractures[face.fracture];
      if (fr.joint_set == 0) {
        EXPECT_EQ(face.fracture_fraction, 1.0);
        continue;
      }
      EXPECT_EQ(fr.shape, FractureShape::Polygon);
      const bool left = b.face_centroid(k).x() < 2;
      EXPECT_NEAR(face.fracture_fraction, left ? 6.0 / 20.0 : 2.0 / 80.0, 1e-12);
      ++seen;
    }
  EXPECT_EQ(seen, 4);
}

}  // namespace
}  // namespace talus::blocks

namespace talus::blocks {
namespace {

TEST(Cut, TunnelMissingTheDomainIsAnInputError) {
  ModelSettings s = box_model(Vec3(10, 10, 10));
  s.domain.type = "tunnel";
  TunnelSettings t;
  t.center = Vec3(50, 5, 50);
  s.domain.tunnel = t;
  EXPECT_THROW(cut(s, 1), InputError);
}

}  // namespace
}  // namespace talus::blocks

namespace talus::blocks {
namespace {

// Excavation cuts cannot be skipped; the slivers they make are merged into a neighbour whose union
// with them is convex. Scene: horseshoe tunnel in a jointed, DFN-cut box.
TEST(Cut, ExcavationSliversAreMergedOrReported) {
  ModelSettings s = box_model(Vec3(24, 10, 24));
  s.cut = CutSettings{};
  s.domain.type = "tunnel";
  TunnelSettings t;
  t.shape = TunnelShape::Horseshoe;
  t.center = Vec3(12, 5, 12);
  t.radius = 3.0;
  t.height = 2.5;
  s.domain.tunnel = t;
  JointSetSettings js = joint_set(70, 120, 2.0, Vec3::Zero());
  js.persistence = 0.8;
  js.fisher_k = 40;
  s.joint_sets = {js};
  DfnSettings d;
  d.p32 = 0.05;
  d.radius_min = 1.0;
  d.radius_max = 8.0;
  s.dfn = {d};
  s.cut.sliver_action = SliverAction::Report;
  const Model reported = cut(s, 7);
  s.cut.sliver_action = SliverAction::Uncut;
  const Model merged = cut(s, 7);
  EXPECT_GT(reported.stats.slivers_reported, 0);
  EXPECT_GT(merged.stats.slivers_merged, 0);
  EXPECT_LT(merged.stats.slivers_reported, reported.stats.slivers_reported);
  const double area = 2 * 3.0 * 2.5 + 8.0 * 9.0 * std::sin(kPi / 16);
  for (const Model* m : {&reported, &merged}) {
    EXPECT_NEAR(m->stats.excavated_volume, area * 10.0, 1e-10 * area * 10.0);
    EXPECT_NEAR(total_volume(*m), 5760.0 - area * 10.0, 1e-10 * 5760.0);
    expect_all_valid(*m);
    // Never silently kept: every block below the thresholds (recomputed here) is in sliver_blocks.
    std::vector<int> slivers;
    for (std::size_t i = 0; i < m->blocks.size(); ++i) {
      const Polyhedron& b = m->blocks[i];
      if (b.volume() < 1e-9 * m->stats.intact_volume || b.aspect_ratio() > 1e3) slivers.push_back(int(i));
    }
    EXPECT_EQ(slivers, m->stats.sliver_blocks);
  }
}

}  // namespace
}  // namespace talus::blocks
