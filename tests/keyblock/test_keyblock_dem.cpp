// Key-block analysis against the DEM: the maximum wedge of a slope, computed by keyblock/, is released
// in engine::World on two fixed joint-plane slabs. It slides iff its key-block FS < 1, and the
// strength-reduction factor of safety of the DEM (tan(phi) reduced until the wedge slides) agrees with
// the key-block FS within 3 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <utility>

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

/// The maximum wedge for friction `phi` released on two fixed slabs (one under each joint plane) in a World
/// with contacts kn = ks = 1e9 Pa/m and viscous contact damping `zeta`; returns the wedge's body id.
BodyId wedge_world(engine::World& w, const keyblock::KeyBlock& k, const keyblock::Analysis& a, double phi, double zeta,
                   double kn_over_ks = 1.0);

/// Displacement of the wedge along its key-block sliding direction after `time` seconds of dynamic
/// relaxation with joint friction angle `phi` [deg] [m].
double dem_slide(double phi, double time) {
  const keyblock::Analysis a = wedge_analysis(phi);
  EXPECT_EQ(a.blocks.size(), 1u);
  const keyblock::KeyBlock& k = a.blocks.at(0);
  const Vec3 s = k.loads.equilibrium.direction;
  engine::World w(Vec3(0, 0, -9.81));
  const BodyId id = wedge_world(w, k, a, phi, 0.2);  // contact damping: the wedge starts exactly touching
  engine::MechanicsSettings ms;
  ms.mode = engine::RunMode::Dynamic;
  ms.time = time;
  ms.damping = engine::DampingKind::None;
  ms.local_damping = 0.0;
  engine::run(w, ms);
  return w.displacement(id).dot(s);
}

BodyId wedge_world(engine::World& w, const keyblock::KeyBlock& k, const keyblock::Analysis& a, double phi, double zeta,
                   double kn_over_ks) {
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
  cs.joint.normal_stiffness = 1e9 * kn_over_ks;
  cs.joint.shear_stiffness = 1e9;
  cs.joint.friction_angle = phi;
  cs.contact_damping = zeta;
  cs.detection.narrow.interaction_range = 1e-3;
  cs.detection.broad.interaction_range = 1e-3;
  engine::install_contacts(w, cs);
  return id;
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

/// The wedge relaxed (the default: elastic first, local damping) with friction `phi`: its displacement [m],
/// its speed along the key-block sliding direction [m/s] and the run's report.
struct Relaxed {
  double displacement = 0.0, speed = 0.0;
  engine::RunReport report;
};
Relaxed dem_relax(double phi, std::int64_t max_steps,
                  engine::Initialisation init = engine::Initialisation::ElasticFirst, double kn_over_ks = 1.0) {
  const keyblock::Analysis a = wedge_analysis(phi);
  const keyblock::KeyBlock& k = a.blocks.at(0);
  engine::World w(Vec3(0, 0, -9.81));
  const BodyId id = wedge_world(w, k, a, phi, 0.0, kn_over_ks);
  engine::MechanicsSettings ms;
  ms.max_steps = max_steps;
  ms.initialisation = init;
  Relaxed r;
  r.report = engine::run(w, ms);
  r.displacement = w.displacement(id).norm();
  r.speed = w.velocity(id).dot(k.loads.equilibrium.direction);
  return r;
}

// Near the limit, relaxed as stability work does (elastic first, local damping), the wedge stays: at key-block
// FS 1.001 to 1.05 the relaxation converges with the wedge within 20, 12, 8 and 4 times its elastic displacement
// (the relaxation with a friction it cannot reach; measured 16.4, 9.2, 5.8, 3.2 with kn = ks). The multiple is
// larger than on an incline because the elastic solution carries shear across the line of intersection that
// limit equilibrium does not: at the strength switch it redistributes by slip towards the limit-equilibrium
// normal forces, more the closer FS is to 1 (with gravity at once the same runs give 14.4, 8.4, 5.4, 2.9; with
// kn = 10 ks, 15.0, 7.9, 4.4, 1.8). At FS 0.95 to 0.999 it still fails: the relaxation stops at its step limit
// with the wedge moving along the line of intersection.
TEST(KeyblockDem, NearTheLimitWedgeEndsAtItsElasticPosition) {
  const double u_el = dem_relax(80.0, 200000).displacement;
  ASSERT_GT(u_el, 1e-7);
  for (const auto& [fs, bound] : {std::pair{1.001, 20.0}, {1.003, 12.0}, {1.01, 8.0}, {1.05, 4.0}}) {
    const Relaxed r = dem_relax(phi_for(fs), 200000);
    std::printf("wedge FS %.3f: %.3g m = %.2f x elastic, %lld steps\n", fs, r.displacement, r.displacement / u_el,
                static_cast<long long>(r.report.steps));
    EXPECT_TRUE(r.report.converged) << "FS " << fs;
    EXPECT_LE(r.displacement, bound * u_el) << "FS " << fs;
  }
  for (double fs : {0.95, 0.99, 0.999}) {
    const Relaxed r = dem_relax(phi_for(fs), 20000);
    EXPECT_FALSE(r.report.converged) << "FS " << fs;
    EXPECT_GT(r.speed, 0.0) << "FS " << fs;
  }
}

}  // namespace
