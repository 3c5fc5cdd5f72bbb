// The mechanics sections of a case file (io/read_mechanics.cpp): the verification case reads into the
// settings it states, the scene it builds is the intended one, and bad values are rejected with the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "engine/scene.hpp"
#include "io/case.hpp"

using namespace talus;

namespace {

const std::string kCase = std::string(TALUS_SOURCE_DIR) + "/cases/verification/inclined_block.toml";

/// The InputError message of loading the case with `override`, or "" if it loads.
std::string error_of(const std::string& override) {
  try {
    io::load_case(kCase, {override});
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MechanicsCase, InclinedBlockReadsAsWritten) {
  const io::Case c = io::load_case(kCase);
  EXPECT_EQ(c.mechanics.mode, engine::RunMode::Dynamic);
  EXPECT_DOUBLE_EQ(c.mechanics.time, 1.0);
  EXPECT_EQ(c.mechanics.damping, engine::DampingKind::None);
  EXPECT_DOUBLE_EQ(c.mechanics.local_damping, 0.0);  // dynamic default
  EXPECT_DOUBLE_EQ(c.mechanics.contact_damping, 0.2);
  EXPECT_DOUBLE_EQ(c.joint.friction_angle, 20.0);
  EXPECT_DOUBLE_EQ(c.joint.normal_stiffness, 1e9);
  ASSERT_EQ(c.mechanics.blocks.size(), 2u);
  EXPECT_TRUE(c.mechanics.blocks[0].fixed);
  EXPECT_FALSE(c.mechanics.blocks[1].fixed);
  // The plate's top face passes through the origin with the upward normal R_y(30) z, and the cube sits on
  // it with its bottom face 2.2e-5 m into the plate (the static overlap).
  const engine::World w = engine::build_world(c.mechanics.blocks, c.rock, c.mechanics.gravity);
  const Vec3 n = Eigen::AngleAxisd(deg2rad(30.0), Vec3::UnitY()) * Vec3::UnitZ();
  double plate_top = -1e9, cube_bottom = 1e9;
  const blocks::Polyhedron plate = w.world_shape(0), cube = w.world_shape(1);
  for (const Vec3& v : plate.vertices()) plate_top = std::max(plate_top, n.dot(v));
  for (const Vec3& v : cube.vertices()) cube_bottom = std::min(cube_bottom, n.dot(v));
  EXPECT_NEAR(plate_top, 0.0, 1e-6);
  EXPECT_NEAR(cube_bottom, -2.2e-5, 1e-6);
  EXPECT_NEAR(w.mass(1), 2600.0, 1e-6);
}

TEST(MechanicsCase, BadValuesNameTheirKey) {
  EXPECT_NE(error_of("joint.friction_angle=90").find("joint.friction_angle"), std::string::npos);
  EXPECT_NE(error_of("joint.normal_stiffness=0").find("joint.normal_stiffness"), std::string::npos);
  EXPECT_NE(error_of("joint.cohesion=-1").find("joint.cohesion"), std::string::npos);
  EXPECT_NE(error_of("rock.density=0").find("rock.density"), std::string::npos);
  EXPECT_NE(error_of("mechanics.mode=static").find("mechanics.mode"), std::string::npos);
  EXPECT_NE(error_of("mechanics.local_damping=1").find("mechanics.local_damping"), std::string::npos);
  EXPECT_NE(error_of("mechanics.dt=-1").find("mechanics.dt"), std::string::npos);
  EXPECT_NE(error_of("mechanics.max_steps=0").find("mechanics.max_steps"), std::string::npos);
  EXPECT_NE(error_of("mechanics.normal_margin_tolerance=-1e-7").find("mechanics.normal_margin_tolerance"),
            std::string::npos);
  EXPECT_NE(error_of("mechanics.normal_margin_tolerance=0.5").find("mechanics.normal_margin_tolerance"),
            std::string::npos);
  EXPECT_NE(error_of("mechanics.density_scaling=true").find("density_scaling"), std::string::npos);  // dynamic
  EXPECT_NE(error_of("block[1].size=[1.0, 0.0, 1.0]").find("size"), std::string::npos);
  EXPECT_NE(error_of("block[1].shape=cylinder").find("shape"), std::string::npos);
  EXPECT_NE(error_of("block[1].colour=red").find("colour"), std::string::npos);  // unknown key
  // A polyhedron whose vertices are coplanar has no volume.
  EXPECT_NE(error_of("block[1].shape=polyhedron").find("vertices"), std::string::npos);  // missing
  const std::string flat =
      error_of("block[1]={shape=\"polyhedron\", position=[0,0,5], vertices=[[0,0,0],[1,0,0],[0,1,0],[1,1,0]]}");
  EXPECT_NE(flat.find("vertices"), std::string::npos) << flat;
  // Sanity: the case itself loads.
  EXPECT_EQ(error_of("mechanics.time=2.0"), "");
  EXPECT_EQ(error_of("mechanics.normal_margin_tolerance=1e-6"), "");
}

TEST(MechanicsCase, SimdLanesIsZeroOneFourOrEight) {
  EXPECT_EQ(io::load_case(kCase).mechanics.simd_lanes, 0);
  for (int lanes : {0, 1, 4, 8})
    EXPECT_EQ(io::load_case(kCase, {"mechanics.simd_lanes=" + std::to_string(lanes)}).mechanics.simd_lanes, lanes);
  for (const char* bad : {"2", "16", "-1", "4.5", "\"avx\""}) {
    const std::string e = error_of(std::string("mechanics.simd_lanes=") + bad);
    EXPECT_NE(e.find("mechanics.simd_lanes"), std::string::npos) << bad << ": " << e;
  }
  EXPECT_NE(
      error_of("mechanics.simd_lanes=2").find("expected 0 (the widest the CPU runs), 1 (the scalar path), 4 or 8"),
      std::string::npos);
}

TEST(MechanicsCase, PrismAndPolyhedronShapes) {
  // A right triangular prism (legs 1 m, height 2 m): volume 1 m^3; a tetrahedron hull: volume 1/6 m^3.
  engine::BlockSettings prism;
  prism.shape = engine::BlockShape::Prism;
  prism.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  prism.height = 2.0;
  prism.position = Vec3(3, 4, 5);
  const blocks::Polyhedron p = engine::block_shape(prism, 0);
  EXPECT_NEAR(p.mass_properties().volume, 1.0, 1e-12);
  EXPECT_NEAR((p.mass_properties().centroid - Vec3(3, 4, 5)).norm(), 0.0, 1e-12);
  engine::BlockSettings tet;
  tet.shape = engine::BlockShape::Polyhedron;
  tet.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.1, 0.1, 0.1)};  // one inside
  tet.rotation = Vec3(10, 20, 30);
  const blocks::Polyhedron t = engine::block_shape(tet, 1);
  EXPECT_NEAR(t.mass_properties().volume, 1.0 / 6.0, 1e-12);
  EXPECT_EQ(t.vertices().size(), 4u);
  // A non-convex prism base is refused rather than silently replaced by its hull.
  prism.vertices = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0.2, 0), Vec3(1, 2, 0)};
  EXPECT_THROW(engine::block_shape(prism, 2), InputError);
}

TEST(MechanicsCase, ContactSectionReadsAndRejectsBadWords) {
  // Absent [contact]: the struct defaults (common plane, cell grid, no skin).
  const io::Case d = io::load_case(kCase);
  EXPECT_EQ(d.contact.narrow.method, contact::Method::CommonPlane);
  EXPECT_EQ(d.contact.broad.kind, contact::BroadPhaseKind::CellGrid);
  const io::Case c =
      io::load_case(kCase,
                    {"contact.method=gjk", "contact.fallback=none", "contact.broad_phase=brute_force",
                     "contact.interaction_range=0.01", "contact.skin=0.05", "contact.face_angle_tolerance=2.0"});
  EXPECT_EQ(c.contact.narrow.method, contact::Method::Gjk);
  EXPECT_EQ(c.contact.narrow.fallback, contact::FallbackPolicy::None);
  EXPECT_EQ(c.contact.broad.kind, contact::BroadPhaseKind::BruteForce);
  // interaction_range is one key for both phases.
  EXPECT_DOUBLE_EQ(c.contact.narrow.interaction_range, 0.01);
  EXPECT_DOUBLE_EQ(c.contact.broad.interaction_range, 0.01);
  EXPECT_DOUBLE_EQ(c.contact.broad.skin, 0.05);
  EXPECT_DOUBLE_EQ(c.contact.narrow.face_angle_tolerance, 2.0);
  const std::string bad = error_of("contact.method=magic");
  EXPECT_NE(bad.find("contact.method"), std::string::npos) << bad;
  EXPECT_NE(bad.find("common_plane"), std::string::npos) << bad;  // lists the allowed words
  EXPECT_NE(error_of("contact.broad_phase=octree").find("contact.broad_phase"), std::string::npos);
  EXPECT_NE(error_of("contact.skin=-1").find("contact.skin"), std::string::npos);
  EXPECT_NE(error_of("contact.face_angle_tolerance=11").find("contact.face_angle_tolerance"), std::string::npos);
  EXPECT_NE(error_of("contact.colour=red").find("contact.colour"), std::string::npos);  // unknown key
}

TEST(MechanicsCase, InitialStressIsASymmetricTensor) {
  EXPECT_FALSE(io::load_case(kCase).mechanics.initial_stress.has_value());
  const io::Case c = io::load_case(kCase, {"mechanics.initial_stress=[[-2e6,0.3e6,0],[0.3e6,-1e6,0],[0,0,-3e6]]"});
  ASSERT_TRUE(c.mechanics.initial_stress.has_value());
  EXPECT_DOUBLE_EQ((*c.mechanics.initial_stress)(0, 1), 0.3e6);
  EXPECT_DOUBLE_EQ((*c.mechanics.initial_stress)(2, 2), -3e6);
  const std::string asym = error_of("mechanics.initial_stress=[[-2e6,0.3e6,0],[0,-1e6,0],[0,0,-3e6]]");
  EXPECT_NE(asym.find("mechanics.initial_stress"), std::string::npos) << asym;
  EXPECT_NE(asym.find("symmetric"), std::string::npos) << asym;
  EXPECT_NE(error_of("mechanics.initial_stress=[[1,0,0],[0,1,0]]").find("mechanics.initial_stress"), std::string::npos);
}
