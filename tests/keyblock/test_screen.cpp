// Finite-block screen on a hand-built cut model: a 10 m cube split by one fracture of dip 30 towards
// East through its centre; the East face (x = 10) is a free slope face, the top is the ground surface.
#include <gtest/gtest.h>

#include <cmath>

#include "core/orientation.hpp"
#include "keyblock/geometry.hpp"
#include "keyblock/screen.hpp"

using namespace talus;
using namespace talus::keyblock;

namespace {

constexpr double kPsi = 30.0, kPhi = 35.0;

/// Block of the cube [0,10]^3 on one side of the fracture (above = true: the side its upward normal
/// points to), with faces tagged as the cutter would tag them.
blocks::Polyhedron half(bool above) {
  const Vec3 n = normal_from_dip(kPsi, 90.0), c(5, 5, 5);
  std::vector<HalfSpace> hs = {{-Vec3::UnitX(), 0, -1}, {Vec3::UnitX(), 10, -1}, {-Vec3::UnitY(), 0, -1},
                               {Vec3::UnitY(), 10, -1}, {-Vec3::UnitZ(), 0, -1}, {Vec3::UnitZ(), 10, -1}};
  hs.push_back(above ? HalfSpace{-n, -n.dot(c), 0} : HalfSpace{n, n.dot(c), 0});
  auto cell = intersect_halfspaces(hs, 1e-9);
  EXPECT_TRUE(cell);
  blocks::Polyhedron p = cell->shape;
  for (std::size_t f = 0; f < p.faces().size(); ++f) {
    blocks::Face& face = p.faces()[f];
    face.origin = cell->face_tag[f] == 0 ? blocks::FaceOrigin::Fracture : blocks::FaceOrigin::Domain;
    face.fracture = cell->face_tag[f] == 0 ? 0 : -1;
  }
  return p;
}

blocks::Model model(bool with_lower) {
  blocks::Model m;
  m.blocks.push_back(half(true));
  if (with_lower) m.blocks.push_back(half(false));
  blocks::Fracture f;
  f.id = 0;
  f.joint_set = 0;
  f.plane.normal = normal_from_dip(kPsi, 90.0);
  f.plane.offset = f.plane.normal.dot(Vec3(5, 5, 5));
  m.fractures.push_back(f);
  m.tolerance = 1e-9;
  return m;
}

ScreenSettings free_east_and_top() {
  ScreenSettings s;
  s.free_normals = {Vec3::UnitX(), Vec3::UnitZ()};
  return s;
}

}  // namespace

// The upper block rests on the fracture and is held on the West, North and South by the model
// boundary (kinematic contacts with no strength). It slides down-dip (East) on the fracture alone:
// FS = tan(phi) / tan(psi) = 1.2127 < 1.5 -> dynamic check. With cohesion c on the fracture area
// A = 100 / cos(psi) and the weight of V = 10 * 10 * 5 = 500 m^3 (the fracture passes through the cube
// centre, so the mean height of the block is 5 m): FS = (W cos psi tan phi + c A) / (W sin psi).
// The lower block is keyed: it cannot move without entering the fracture, the floor or the West face.
TEST(KeyblockScreen, UpperBlockSlidesLowerBlockIsKeyed) {
  const double gamma = 26000.0;
  JointPlane set;
  set.friction_angle = kPhi;
  Loads loads;
  loads.unit_weight = gamma;
  const blocks::Model m = model(true);
  const Screen s = screen_blocks(m, std::span<const JointPlane>(&set, 1), JointPlane{}, loads, free_east_and_top());
  ASSERT_EQ(s.exposed.size(), 2u);
  const ScreenedBlock& up = s.exposed[0];
  const ScreenedBlock& low = s.exposed[1];
  EXPECT_TRUE(up.removable);
  EXPECT_EQ(up.equilibrium.mode, Mode::SlidingOnePlane);
  const double fs = std::tan(kPhi * kPi / 180) / std::tan(kPsi * kPi / 180);
  EXPECT_NEAR(up.equilibrium.fs, fs, 1e-9 * fs);
  EXPECT_NEAR(up.volume, 500.0, 1e-9);
  EXPECT_TRUE(up.needs_dynamic_check);
  EXPECT_FALSE(low.removable);
  EXPECT_EQ(low.equilibrium.mode, Mode::NotRemovable);
  EXPECT_FALSE(low.needs_dynamic_check);
  EXPECT_EQ(s.dynamic_check, (std::vector<int>{0}));

  set.cohesion = 40e3;
  const Screen sc = screen_blocks(m, std::span<const JointPlane>(&set, 1), JointPlane{}, loads, free_east_and_top());
  const double W = gamma * 500.0, A = 100.0 / std::cos(kPsi * kPi / 180), psi = kPsi * kPi / 180;
  const double fsc = (W * std::cos(psi) * std::tan(kPhi * kPi / 180) + 40e3 * A) / (W * std::sin(psi));
  EXPECT_NEAR(sc.exposed[0].equilibrium.fs, fsc, 1e-9 * fsc);
  EXPECT_EQ(sc.dynamic_check.empty(), fsc >= 1.5);
}

// Remove the lower block: the fracture face of the upper block has no neighbour any more, so it is a
// free face, and the block falls.
TEST(KeyblockScreen, BlockWithoutNeighbourBelowFalls) {
  JointPlane set;
  set.friction_angle = kPhi;
  const Screen s =
      screen_blocks(model(false), std::span<const JointPlane>(&set, 1), JointPlane{}, Loads{}, free_east_and_top());
  ASSERT_EQ(s.exposed.size(), 1u);
  EXPECT_EQ(s.exposed[0].equilibrium.mode, Mode::Falling);
  EXPECT_EQ(s.exposed[0].equilibrium.fs, 0.0);
  EXPECT_TRUE(s.exposed[0].needs_dynamic_check);
}

// No free surface declared and no excavation: nothing is exposed.
TEST(KeyblockScreen, NothingExposedWithoutFreeSurface) {
  JointPlane set;
  const Screen s =
      screen_blocks(model(true), std::span<const JointPlane>(&set, 1), JointPlane{}, Loads{}, ScreenSettings{});
  EXPECT_TRUE(s.exposed.empty());
  EXPECT_TRUE(s.dynamic_check.empty());
}
