#pragma once
// Small verification scenes shared by the engine tests and benchmarks.
#include <cmath>
#include <vector>

#include "engine/contacts.hpp"
#include "engine/run.hpp"
#include "engine/scene.hpp"
#include "engine/world.hpp"

namespace talus::engine::testing {

/// Undamped dynamic run for `time` seconds (no local damping): what the closed forms assume.
inline MechanicsSettings dynamic_run(double time) {
  MechanicsSettings m;
  m.mode = RunMode::Dynamic;
  m.time = time;
  m.damping = DampingKind::None;
  m.local_damping = 0.0;
  return m;
}

inline ContactModelSettings contact_settings(double kn, double ks, double phi_deg) {
  ContactModelSettings c;
  c.joint.normal_stiffness = kn;
  c.joint.shear_stiffness = ks;
  c.joint.friction_angle = phi_deg;
  return c;
}

/// A b x 1 x h block (b along the slope, h normal to it) resting on a fixed plate inclined at psi,
/// dipping towards +x. The block starts at rest with the overlap of static equilibrium.
struct SlopeScene {
  World world;
  ContactModel* contacts = nullptr;
  BodyId block = 1;
  Vec3 down_slope;    ///< unit vector down the slope
  Vec3 slope_normal;  ///< unit upward normal of the slope
  double mass = 0.0;
};

/// `zeta`: viscous contact damping (fraction of critical): it removes the rocking vibration that the
/// sudden application of gravity excites, which would otherwise ratchet an undamped block down the slope.
/// `seated` false: the block starts exactly touching (no overlap), as blocks cut from one volume do.
inline SlopeScene slope_scene(double psi_deg, double phi_deg, double b, double h, double zeta = 0.2, double kn = 1e9,
                              double ks = 1e9, double density = 2600.0, bool seated = true) {
  const double psi = deg2rad(psi_deg);
  const Mat3 R = Eigen::AngleAxisd(psi, Vec3::UnitY()).toRotationMatrix();
  SlopeScene s{World(Vec3(0, 0, -9.81)), nullptr, 1, R * Vec3::UnitX(), R * Vec3::UnitZ(), 0.0};
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-4, -1.5, -1), Vec3(4, 1.5, 0)).transformed(R, Vec3::Zero());
  base.fixed = true;
  base.density = density;
  base.name = "base";
  s.world.add_body(base);
  const double m = density * b * h;
  const double overlap = seated ? m * 9.81 * std::cos(psi) / (kn * b * 1.0) : 0.0;
  BodyDefinition blk;
  blk.shape = blocks::Polyhedron::box(Vec3(-2.0 - 0.5 * b, -0.5, -overlap), Vec3(-2.0 + 0.5 * b, 0.5, h - overlap))
                  .transformed(R, Vec3::Zero());
  blk.density = density;
  blk.name = "block";
  s.block = s.world.add_body(blk);
  s.mass = m;
  ContactModelSettings cs = contact_settings(kn, ks, phi_deg);
  cs.contact_damping = zeta;
  s.contacts = install_contacts(s.world, cs);
  return s;
}

/// A fixed unit cube [0, 1]^3 (body 0) and a free block of shape `top` (body 1) moving at `velocity`, no
/// gravity: the contact tests of a face, a strip, an edge or a corner against a face.
inline World block_on_unit_cube(const blocks::Polyhedron& top, const Vec3& velocity = Vec3::Zero()) {
  World w(Vec3::Zero());
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  base.fixed = true;
  w.add_body(base);
  BodyDefinition block;
  block.shape = top;
  block.velocity = velocity;
  w.add_body(block);
  return w;
}

/// Three 1 m cubes of density rho stacked on a fixed 2 x 2 x 1 m base, joints kn = ks, friction 30 deg.
struct ColumnScene {
  World world;
  ContactModel* contacts = nullptr;
};
/// Three 1 m cubes of density rho stacked on a fixed base, under gravity g, with the contact settings `contacts`.
inline ColumnScene column_scene(const ContactModelSettings& contacts, double rho, double g) {
  ColumnScene s{World(Vec3(0, 0, -g))};
  BodyDefinition base;
  base.shape = blocks::Polyhedron::box(Vec3(-1, -1, -1), Vec3(1, 1, 0));
  base.fixed = true;
  s.world.add_body(base);
  for (int k = 0; k < 3; ++k) {
    BodyDefinition d;
    d.shape = blocks::Polyhedron::box(Vec3(-0.5, -0.5, k), Vec3(0.5, 0.5, k + 1));
    d.density = rho;
    s.world.add_body(d);
  }
  s.contacts = install_contacts(s.world, contacts);
  return s;
}
inline ColumnScene column_scene(double kn, double rho, double g) {
  return column_scene(contact_settings(kn, kn, 30.0), rho, g);
}

}  // namespace talus::engine::testing
