// Key-block analysis against the DEM: the maximum wedge of a slope, computed by keyblock/, is released
// in engine::World on two fixed joint-plane slabs. It slides iff its key-block FS < 1, and the
// strength-reduction factor of safety of the DEM (tan(phi) reduced until the wedge slides) agrees with
// the key-block FS within 3 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/orientation.hpp"
#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/world.hpp"
#include "keyblock/maximum_blocks.hpp"

using namespace talus;

namespace {

constexpr double kDip = 50.0, kHeight = 2.0;

/// Symmetric wedge: planes of dip 50 towards 120 and 240 (line of intersection trend 180, plunge
/// atan(tan 50 cos 60) = 30.8 deg), slope face dip 70 towards 180, horizontal upper face, 2 m high.
keyblock::Analysis wedge_analysis(double phi) {
  keyblock::JointPlane p[2];
  p[0].normal = normal_from_dip(kDip, 120.0);
  p[1].normal = normal_from_dip(kDip, 240.0);
  p[0].friction_angle = p[1].friction_angle = phi;
  keyblock::SlopeGeometry g;
  g.face_dip = 70.0;
  g.face_dip_direction = 180.0;
  g.height = kHeight;
  keyblock::Loads loads;
  loads.unit_weight = 2600.0 * 9.81;
  return keyblock::analyze_slope(p, g, loads);
}

/// Displacement of the wedge along its key-block sliding direction after `time` seconds of dynamic
/// relaxation with joint friction angle `phi` [deg] [m].
double dem_slide(double phi, double time) {
  const keyblock::Analysis a = wedge_analysis(phi);
  EXPECT_EQ(a.blocks.size(), 1u);
  const keyblock::KeyBlock& k = a.blocks.at(0);
  const Vec3 s = k.loads.equilibrium.direction;
  engine::World w(Vec3(0, 0, -9.81));
  // A fixed slab under each joint plane, 2 m thick, 16 m square about the toe, under the whole wedge.
  for (const keyblock::JointPlane& jp : a.planes) {
    const Vec3 n = jp.normal, e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    engine::BodyDefinition b;
    b.shape =
        blocks::Polyhedron::from_halfspaces({{n, 0.0}, {-n, 2.0}, {e1, 8.0}, {-e1, 8.0}, {e2, 8.0}, {-e2, 8.0}}, 1e-9);
    b.fixed = true;
    w.add_body(b);
  }
  engine::BodyDefinition wd;
  wd.shape = k.pieces.at(0).shape;
  wd.density = 2600.0;
  wd.name = "wedge";
  const BodyId id = w.add_body(wd);
  engine::ContactModelSettings cs;
  cs.joint.normal_stiffness = 1e9;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = phi;
  cs.contact_damping = 0.2;  // damps the release transient (the wedge starts exactly touching)
  cs.detection.narrow.interaction_range = 1e-3;
  cs.detection.broad.interaction_range = 1e-3;
  engine::install_contacts(w, cs);
  engine::MechanicsSettings ms;
  ms.mode = engine::RunMode::Dynamic;
  ms.time = time;
  ms.damping = engine::DampingKind::None;
  ms.local_damping = 0.0;
  engine::run(w, ms);
  return w.displacement(id).dot(s);
}

/// Friction angle that gives the symmetric wedge the key-block FS `fs` (FS is proportional to tan phi).
double phi_for(double fs) {
  const double fs1 = wedge_analysis(45.0).blocks.at(0).loads.equilibrium.fs;  // tan 45 = 1
  return rad2deg(std::atan(fs / fs1));
}

// A sliding wedge moves S (1 - FS) / m t^2 / 2 ~ 0.5 g sin(30.8) (1 - FS) t^2 = 0.05 m for FS = 0.9 and
// t = 0.45 s; a stable one only shears elastically, m g / (ks A) ~ 1e-5 m. A 2 mm threshold separates them.
constexpr double kTime = 0.45, kSlid = 2e-3;

TEST(KeyblockDem, WedgeSlidesIffKeyBlockFsBelowOne) {
  for (double fs : {0.9, 0.97, 1.03, 1.1}) {
    const double phi = phi_for(fs);
    EXPECT_NEAR(wedge_analysis(phi).blocks.at(0).loads.equilibrium.fs, fs, 1e-9);
    const double u = dem_slide(phi, kTime);
    std::printf("key-block FS %.3f (phi %.3f deg): DEM displacement %.3g m\n", fs, phi, u);
    EXPECT_EQ(u > kSlid, fs < 1.0) << "FS " << fs << ": DEM displacement " << u << " m";
  }
}

// Strength reduction: with phi for a key-block FS of 1.4, the DEM factor of safety is the reduction
// factor F of tan(phi) at which the wedge starts to slide, found by bisection to 0.5 % (each trial is a
// dynamic run; sliding = displacement above 2 mm in 0.45 s, which resolves FS_F < 1 - 0.04: the
// acceleration g sin(psi_i) (1 - FS_F) then gives > 2 mm). Within 3 % of the key-block FS.
TEST(KeyblockDem, StrengthReductionFactorMatchesKeyBlockFs) {
  const double fs = 1.4, tan_phi = std::tan(deg2rad(phi_for(fs)));
  double lo = 1.0, hi = 2.0;  // stays at F = 1 (FS 1.4), slides at F = 2 (FS 0.7)
  ASSERT_LE(dem_slide(rad2deg(std::atan(tan_phi / lo)), kTime), kSlid);
  ASSERT_GT(dem_slide(rad2deg(std::atan(tan_phi / hi)), kTime), kSlid);
  while (hi - lo > 0.005 * lo) {
    const double f = 0.5 * (lo + hi);
    (dem_slide(rad2deg(std::atan(tan_phi / f)), kTime) > kSlid ? hi : lo) = f;
  }
  const double srf = 0.5 * (lo + hi);
  std::printf("DEM strength-reduction FS %.4f, key-block FS %.4f (%.2f %%)\n", srf, fs, 100 * (srf - fs) / fs);
  EXPECT_NEAR(srf, fs, 0.03 * fs) << "DEM strength-reduction FS " << srf << ", key-block FS " << fs;
}

}  // namespace
