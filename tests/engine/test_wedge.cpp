// Wedge on two joint planes against the Hoek & Bray two-plane factor of safety (friction only).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/orientation.hpp"
#include "support/engine_scenes.hpp"

using namespace talus;
using namespace talus::engine;
using namespace talus::engine::testing;

namespace {

struct WedgeResult {
  double fs = 0.0;            ///< Hoek-Bray factor of safety for the friction angle used
  double expected_accel = 0;  ///< (S - (N_A + N_B) tan phi) / m along the line if FS < 1 [m/s^2]
  double displacement = 0.0;  ///< down the line of intersection after the run [m]
  /// Mean acceleration down the line over the second half of the run, (v(t) - v(t/2)) / (t/2) [m/s^2]:
  /// it excludes the first milliseconds, when the wedge (released exactly touching) has not yet built
  /// the contact forces and accelerates at g sin(plunge).
  double accel = 0.0;
};

/// Planes A (dip 50, dip direction 120) and B (dip 50, 240) meet in a line of trend 180 and plunge
/// atan(tan 50 cos 60) = 30.8 deg. The wedge above both (1 m high across the line, 2 m along it) rests on
/// two fixed base blocks. Equilibrium across the line (no motion normal to either plane):
///   N_A n_A + N_B n_B - S d + W = 0,
/// with n the upward plane normals, d the unit line direction (down-plunge) and S the resisting force
/// along the line. Solving this 3x3 system gives N_A, N_B, S; FS = (N_A + N_B) tan phi / S
/// (Hoek & Bray, Rock Slope Engineering, wedge analysis with friction only). `fs_target` picks phi.
WedgeResult wedge(double fs_target, double time) {
  const Vec3 nA = normal_from_dip(50.0, 120.0), nB = normal_from_dip(50.0, 240.0);
  Vec3 d = nA.cross(nB).normalized();
  if (d.z() > 0) d = -d;
  Vec3 top = d.cross(Vec3::UnitX()).normalized();
  if (top.z() < 0) top = -top;
  std::vector<blocks::Plane> wedge_planes = {{-nA, 0.0}, {-nB, 0.0}, {top, 1.0}, {d, 1.0}, {-d, 1.0}};
  World w(Vec3(0, 0, -9.81));
  auto base = [&](const Vec3& n) {
    const Vec3 u = n.cross(d).normalized();
    BodyDefinition b;
    b.shape =
        blocks::Polyhedron::from_halfspaces({{n, 0.0}, {-n, 2.0}, {d, 4.0}, {-d, 4.0}, {u, 4.0}, {-u, 4.0}}, 1e-9);
    b.fixed = true;
    return b;
  };
  w.add_body(base(nA));
  w.add_body(base(nB));
  BodyDefinition wd;
  wd.shape = blocks::Polyhedron::from_halfspaces(wedge_planes, 1e-9);
  wd.density = 2600.0;
  wd.name = "wedge";
  const BodyId id = w.add_body(wd);
  const double m = w.mass(id);
  Mat3 M;
  M.col(0) = nA;
  M.col(1) = nB;
  M.col(2) = -d;
  const Vec3 W = m * w.gravity();
  const Vec3 x = M.colPivHouseholderQr().solve(-W);
  const double NA = x[0], NB = x[1], S = x[2];
  EXPECT_GT(NA, 0);
  EXPECT_GT(NB, 0);
  EXPECT_NEAR(S, W.dot(d), 1e-9 * S);  // the normals are perpendicular to d: S is the down-line weight
  const double tan_phi = fs_target * S / (NA + NB);
  WedgeResult r;
  r.fs = (NA + NB) * tan_phi / S;
  r.expected_accel = (S - (NA + NB) * tan_phi) / m;
  ContactModelSettings cs = contact_settings(1e9, 1e9, rad2deg(std::atan(tan_phi)));
  cs.contact_damping = 0.2;
  cs.detection.narrow.interaction_range = 1e-3;  // the wedge starts exactly touching both planes
  cs.detection.broad.interaction_range = 1e-3;
  install_contacts(w, cs);
  MechanicsSettings ms;
  ms.mode = RunMode::Dynamic;
  ms.time = time;
  ms.damping = DampingKind::None;
  ms.local_damping = 0.0;
  ms.time = 0.5 * time;
  run(w, ms);
  const double v_half = w.velocity(id).dot(d), t_half = w.time();
  run(w, ms);
  r.accel = (w.velocity(id).dot(d) - v_half) / (w.time() - t_half);
  r.displacement = w.displacement(id).dot(d);
  return r;
}

}  // namespace

TEST(Wedge, SlidesWhenTheTwoPlaneFactorOfSafetyIsBelowOne) {
  // FS = 0.8: slides along the line with a = S (1 - FS) / m = 1.00 m/s^2. Over the second half of the
  // run every sub-contact slips at the Coulomb limit (the normal-force transient of the release is
  // damped out by then, zeta = 0.2); 0.5 % covers what is left of it.
  const WedgeResult r = wedge(0.8, 0.6);
  std::printf("wedge FS %.3f: a = %.5f m/s^2, expected %.5f m/s^2\n", r.fs, r.accel, r.expected_accel);
  EXPECT_NEAR(r.accel, r.expected_accel, 0.005 * r.expected_accel);
}

TEST(Wedge, StaysWhenTheTwoPlaneFactorOfSafetyIsAboveOne) {
  // FS = 1.25: only elastic shear, m g / (ks A) ~ 1e-5 m; bound 1 mm.
  const WedgeResult r = wedge(1.25, 0.6);
  std::printf("wedge FS %.3f: %.3g m\n", r.fs, r.displacement);
  EXPECT_LT(std::abs(r.displacement), 1e-3);
}
